# The job store's credentials. Replace both values before applying (or create the secret with
# kubectl create secret generic scole-db --from-literal=password=... --from-literal=url=...).
# `url` is what scole serve and scole worker connect to: the in-cluster StatefulSet by default,
# or any PostgreSQL 12+ (e.g. a managed one).
apiVersion: v1
kind: Secret
metadata:
  name: scole-db
  labels: {app.kubernetes.io/part-of: scole-lab}
type: Opaque
stringData:
  password: change-me
  url: postgresql://scole:change-me@scole-postgres:5432/scole
