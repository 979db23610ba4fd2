apiVersion: v1
kind: Namespace
metadata:
  name: vertiplan
  labels:
    app.kubernetes.io/part-of: vertiplan
