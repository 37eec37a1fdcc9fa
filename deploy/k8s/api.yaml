# The REST API and dashboard: HTTP only (--workers 0), any number of replicas, each answering for
# any job (status, progress and cancellation go through the database).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: scole-api
  labels: {app.kubernetes.io/name: scole-api, app.kubernetes.io/part-of: scole-lab}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: scole-api}
  template:
    metadata:
      labels: {app.kubernetes.io/name: scole-api, app.kubernetes.io/part-of: scole-lab}
    spec:
      containers:
        - name: api
          image: scole-lab:latest
          command: ["/usr/local/bin/scole"]
          args: ["serve", "--host", "0.0.0.0", "--port", "8080", "--db", "$(SCOLE_DB_URL)", "--workers", "0", "--web", "/app/web"]
          env:
            - name: SCOLE_DB_URL
              valueFrom: {secretKeyRef: {name: scole-db, key: url}}
          ports:
            - {name: http, containerPort: 8080}
          readinessProbe:
            httpGet: {path: /api/health, port: http}
            periodSeconds: 5
          livenessProbe:
            httpGet: {path: /api/health, port: http}
            periodSeconds: 20
            failureThreshold: 3
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {memory: 1Gi}
---
apiVersion: v1
kind: Service
metadata:
  name: scole-api
  labels: {app.kubernetes.io/name: scole-api, app.kubernetes.io/part-of: scole-lab}
spec:
  selector: {app.kubernetes.io/name: scole-api}
  ports:
    - {name: http, port: 80, targetPort: http}
