# Scales the HTTP tier on CPU and on the queue depth per pod. The Pods
# metric needs prometheus-adapter (or another custom-metrics API server)
# exposing vertiplan_queue_depth; see docs/deploy.md for its rule. The DDS
# StatefulSet is not autoscaled: its shard map is static.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: vertiplan-http
  namespace: vertiplan
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: vertiplan-http
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
    - type: Pods
      pods:
        metric:
          name: vertiplan_queue_depth
        target:
          type: AverageValue
          # Half of queue_capacity (32): scale before 503s start.
          averageValue: "16"
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
