# SCOLE Lab on several processes: PostgreSQL, the API (scole serve --workers 0: HTTP only) and
# N job workers (scole worker), all on one job store. Any API replica answers for any job;
# workers claim jobs with FOR UPDATE SKIP LOCKED and hold a lease (README, "Many machines").
#
#   podman build -t scole-lab .                    # or: docker build -t scole-lab .
#   docker compose -f deploy/compose.yaml up -d --scale worker=8
#   curl http://localhost:8080/api/health
#
# The password defaults to "scole" for a local try; set SCOLE_DB_PASSWORD (and SCOLE_TOKEN for
# an API token) in the environment or an .env file beside this one for anything else.
# scripts/check-deploy.sh (CTest deploy_check) checks every scole flag used here against the
# binary's --help, since no container engine runs in CI.
name: scole-lab

x-scole-db: &scole_db postgresql://scole:${SCOLE_DB_PASSWORD:-scole}@postgres:5432/scole

services:
  postgres:
    image: docker.io/library/postgres:15
    environment:
      POSTGRES_USER: scole
      POSTGRES_PASSWORD: ${SCOLE_DB_PASSWORD:-scole}
      POSTGRES_DB: scole
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "scole", "-d", "scole"]
      interval: 2s
      timeout: 2s
      retries: 30
    restart: unless-stopped

  api:
    image: scole-lab
    build:
      context: ..
      dockerfile: Dockerfile
    entrypoint: ["/usr/local/bin/scole"]
    command: ["serve", "--host", "0.0.0.0", "--port", "8080", "--db", *scole_db, "--workers", "0", "--web", "/app/web"]
    environment:
      SCOLE_TOKEN: ${SCOLE_TOKEN:-}
    ports:
      - "8080:8080"
    depends_on:
      postgres:
        condition: service_healthy
    restart: unless-stopped

  worker:
    image: scole-lab
    entrypoint: ["/usr/local/bin/scole"]
    # Each worker process runs up to --workers jobs at once (each in its own job process);
    # scale the number of processes with --scale worker=N.
    command: ["worker", "--db", *scole_db, "--workers", "2", "--lease-s", "30", "--max-attempts", "3"]
    depends_on:
      postgres:
        condition: service_healthy
    deploy:
      replicas: 2
    restart: unless-stopped

volumes:
  pgdata:
