# Job workers: scale with `kubectl scale deployment scole-worker --replicas=N`. A worker that
# dies (node lost, OOM-killed) stops renewing its leases; its jobs are queued again after
# --lease-s, or failed after --max-attempts starts.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: scole-worker
  labels: {app.kubernetes.io/name: scole-worker, app.kubernetes.io/part-of: scole-lab}
spec:
  replicas: 4
  selector:
    matchLabels: {app.kubernetes.io/name: scole-worker}
  template:
    metadata:
      labels: {app.kubernetes.io/name: scole-worker, app.kubernetes.io/part-of: scole-lab}
    spec:
      # SIGTERM: the worker stops its jobs and puts them back in the queue (attempt not counted).
      terminationGracePeriodSeconds: 30
      containers:
        - name: worker
          image: scole-lab:latest
          command: ["/usr/local/bin/scole"]
          args: ["worker", "--db", "$(SCOLE_DB_URL)", "--workers", "2", "--lease-s", "30", "--max-attempts", "3"]
          env:
            - name: SCOLE_DB_URL
              valueFrom: {secretKeyRef: {name: scole-db, key: url}}
          resources:
            # Two job slots, each job process limited by --job-memory-mb (4096 MiB by default).
            requests: {cpu: "2", memory: 1Gi}
            limits: {memory: 9Gi}
