apiVersion: v1
kind: Service
metadata:
  name: vertiplan-http
  namespace: vertiplan
  labels:
    app.kubernetes.io/name: vertiplan
    app.kubernetes.io/component: http
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: vertiplan
    app.kubernetes.io/component: http
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
