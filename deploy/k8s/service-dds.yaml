# Headless Service: gives every shard pod a stable DNS name
# (vertiplan-dds-<i>.vertiplan-dds-peers.vertiplan.svc.cluster.local), the
# unicast DDS peers of cyclonedds.xml. publishNotReadyAddresses lets shards
# discover each other before they are ready.
apiVersion: v1
kind: Service
metadata:
  name: vertiplan-dds-peers
  namespace: vertiplan
  labels:
    app.kubernetes.io/name: vertiplan-dds
    app.kubernetes.io/component: dds
spec:
  clusterIP: None
  publishNotReadyAddresses: true
  selector:
    app.kubernetes.io/name: vertiplan-dds
    app.kubernetes.io/component: dds
  ports:
    - name: dds-disc-0
      port: 7410
      protocol: UDP
    - name: dds-data-0
      port: 7411
      protocol: UDP
    - name: dds-disc-1
      port: 7412
      protocol: UDP
    - name: dds-data-1
      port: 7413
      protocol: UDP
    - name: http
      port: 8080
      protocol: TCP
