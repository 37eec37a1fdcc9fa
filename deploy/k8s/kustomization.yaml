# kubectl apply -k deploy/k8s   (after building and pushing the image, and editing secret.yaml)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - secret.yaml
  - postgres.yaml
  - api.yaml
  - worker.yaml
