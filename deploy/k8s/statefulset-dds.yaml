# DDS tier: one shard per pod. Each pod serves the DDS partitions vp/<site>
# of the sites the vertiplan-dds-shards map gives its pod name (and HTTP
# too), so a site's requests and warm-start cache live on one replica.
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: vertiplan-dds
  namespace: vertiplan
  labels:
    app.kubernetes.io/name: vertiplan-dds
    app.kubernetes.io/component: dds
spec:
  serviceName: vertiplan-dds-peers
  replicas: 3
  # Shards are independent: start and stop them together.
  podManagementPolicy: Parallel
  selector:
    matchLabels:
      app.kubernetes.io/name: vertiplan-dds
      app.kubernetes.io/component: dds
  template:
    metadata:
      labels:
        app.kubernetes.io/name: vertiplan-dds
        app.kubernetes.io/component: dds
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 40
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: vertiplan
          image: vertiplan:0.1.0
          imagePullPolicy: IfNotPresent
          # The shard's sites come from the map entry named after the pod.
          command: ["/bin/sh", "-c"]
          args:
            - >-
              VERTIPLAN_DDS_SITES="$(cat /etc/vertiplan-shards/${POD_NAME})"
              && export VERTIPLAN_DDS_SITES
              && exec /usr/local/bin/vertiplan serve
              --config /etc/vertiplan/vertiplan-dds.json
          env:
            - name: POD_NAME
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
            - name: VERTIPLAN_DDS_ENABLED
              value: "true"
            - name: VERTIPLAN_DDS_INSTANCE_ID
              value: "$(POD_NAME)"
            - name: CYCLONEDDS_URI
              value: file:///etc/vertiplan/cyclonedds.xml
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
            # Cyclone DDS domain 0 unicast ports: 7410 + 2i discovery and
            # 7411 + 2i data for participant index i < MaxAutoParticipantIndex.
            - name: dds-disc-0
              containerPort: 7410
              protocol: UDP
            - name: dds-data-0
              containerPort: 7411
              protocol: UDP
            - name: dds-disc-1
              containerPort: 7412
              protocol: UDP
            - name: dds-data-1
              containerPort: 7413
              protocol: UDP
          startupProbe:
            httpGet:
              path: /health/live
              port: http
            periodSeconds: 1
            failureThreshold: 30
          livenessProbe:
            httpGet:
              path: /health/live
              port: http
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          readinessProbe:
            httpGet:
              path: /health/ready
              port: http
            periodSeconds: 2
            timeoutSeconds: 2
            failureThreshold: 1
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          resources:
            requests:
              cpu: "2"
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 1Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /etc/vertiplan
              readOnly: true
            - name: shards
              mountPath: /etc/vertiplan-shards
              readOnly: true
            - name: state
              mountPath: /var/lib/vertiplan
      volumes:
        - name: config
          configMap:
            name: vertiplan-config
            items:
              - key: vertiplan-dds.json
                path: vertiplan-dds.json
              - key: cyclonedds.xml
                path: cyclonedds.xml
        - name: shards
          configMap:
            name: vertiplan-dds-shards
  volumeClaimTemplates:
    - metadata:
        name: state
      spec:
        accessModes: ["ReadWriteOnce"]
        resources:
          requests:
            storage: 1Gi
