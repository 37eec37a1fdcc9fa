#!/usr/bin/env bash
# Installs what is missing, builds, and serves SCOLE Lab on http://localhost:8080 with the
# SQLite database ./scole.db. Extra arguments go to `scole serve` (e.g. --port 9090).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
exec build/server/scole serve --db ./scole.db "$@"
