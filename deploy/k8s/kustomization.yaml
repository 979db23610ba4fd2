# kubectl apply -k deploy/k8s   (kubectl >= 1.14 has kustomize built in)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: vertiplan
resources:
  - namespace.yaml
  - configmap.yaml
  - deployment.yaml
  - service.yaml
  - statefulset-dds.yaml
  - service-dds.yaml
  - pdb.yaml
  - hpa.yaml
