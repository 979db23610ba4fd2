apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: vertiplan-http
  namespace: vertiplan
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: vertiplan
      app.kubernetes.io/component: http
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: vertiplan-dds
  namespace: vertiplan
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: vertiplan-dds
      app.kubernetes.io/component: dds
