# PostgreSQL for the job store: one replica with a persistent volume. With a managed database
# instead, delete this file from kustomization.yaml and put its URL in the scole-db secret.
apiVersion: v1
kind: Service
metadata:
  name: scole-postgres
  labels: {app.kubernetes.io/name: scole-postgres, app.kubernetes.io/part-of: scole-lab}
spec:
  clusterIP: None
  selector: {app.kubernetes.io/name: scole-postgres}
  ports:
    - {name: postgres, port: 5432, targetPort: 5432}
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: scole-postgres
  labels: {app.kubernetes.io/name: scole-postgres, app.kubernetes.io/part-of: scole-lab}
spec:
  serviceName: scole-postgres
  replicas: 1
  selector:
    matchLabels: {app.kubernetes.io/name: scole-postgres}
  template:
    metadata:
      labels: {app.kubernetes.io/name: scole-postgres, app.kubernetes.io/part-of: scole-lab}
    spec:
      containers:
        - name: postgres
          image: docker.io/library/postgres:15
          env:
            - {name: POSTGRES_USER, value: scole}
            - {name: POSTGRES_DB, value: scole}
            - name: POSTGRES_PASSWORD
              valueFrom: {secretKeyRef: {name: scole-db, key: password}}
            - {name: PGDATA, value: /var/lib/postgresql/data/pgdata}
          ports:
            - {name: postgres, containerPort: 5432}
          readinessProbe:
            exec: {command: ["pg_isready", "-U", "scole", "-d", "scole"]}
            periodSeconds: 5
          volumeMounts:
            - {name: data, mountPath: /var/lib/postgresql/data}
  volumeClaimTemplates:
    - metadata: {name: data}
      spec:
        accessModes: [ReadWriteOnce]
        resources: {requests: {storage: 10Gi}}
