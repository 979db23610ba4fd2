# HTTP tier: stateless planning replicas behind the vertiplan-http Service.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: vertiplan-http
  namespace: vertiplan
  labels:
    app.kubernetes.io/name: vertiplan
    app.kubernetes.io/component: http
spec:
  replicas: 2
  revisionHistoryLimit: 5
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  selector:
    matchLabels:
      app.kubernetes.io/name: vertiplan
      app.kubernetes.io/component: http
  template:
    metadata:
      labels:
        app.kubernetes.io/name: vertiplan
        app.kubernetes.io/component: http
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # > drain_timeout_s (20) + preStop sleep (5): SIGTERM drains the queue,
      # then the kubelet's SIGKILL never cuts a drain short.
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
          args: ["serve", "--config", "/etc/vertiplan/vertiplan.json"]
          env:
            - name: CYCLONEDDS_URI
              value: file:///etc/vertiplan/cyclonedds.xml
            - name: VERTIPLAN_DDS_ENABLED
              value: "false"
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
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
              # Let endpoints drop the pod before SIGTERM stops intake.
              exec:
                command: ["sleep", "5"]
          # One core per solver worker (workers: 2 in vertiplan.json).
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
            - name: state
              mountPath: /var/lib/vertiplan
      volumes:
        - name: config
          configMap:
            name: vertiplan-config
            items:
              - key: vertiplan.json
                path: vertiplan.json
              - key: cyclonedds.xml
                path: cyclonedds.xml
        - name: state
          emptyDir: {}
