#!/usr/bin/env bash
# HTTP throughput and latency of `scole serve` beside nginx serving the same bytes as static
# files, with wrk on the same machine (issue 11, target 1). Bench-only dependencies (wrk, nginx)
# are installed here if missing; nothing of this runs in the test suite.
#
#   bash bench/http.sh [build/server/scole] [duration_s=10]
#
# Prints one table row per (path, connections): requests/s and p50/p99 latency for scole and
# nginx, and the ratio. The "result" row is GET /api/jobs/{id}/result of a stored ~200 KB
# result; nginx serves the identical body from a file. Both keep connections alive; wrk uses
# 2 threads (or 1 for 1 connection).
set -euo pipefail
cd "$(dirname "$0")/.."
SCOLE=${1:-build/server/scole}
DURATION=${2:-10}

need=()
command -v wrk >/dev/null 2>&1 || need+=(wrk)
command -v nginx >/dev/null 2>&1 || [ -x /usr/sbin/nginx ] || need+=(nginx-light)
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get install -y --no-install-recommends "${need[@]}" >/dev/null
fi
NGINX=$(command -v nginx || echo /usr/sbin/nginx)

work=$(mktemp -d)
cleanup() {
  [ -n "${scole_pid:-}" ] && kill "$scole_pid" 2>/dev/null || true
  [ -f "$work/nginx.pid" ] && kill "$(cat "$work/nginx.pid")" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# scole on a free port, fresh database.
"$SCOLE" serve --port 0 --db "$work/bench.db" --workers 1 --log-level warn >"$work/scole.out" 2>"$work/scole.err" &
scole_pid=$!
for _ in $(seq 100); do grep -q "listening on" "$work/scole.out" 2>/dev/null && break; sleep 0.1; done
port=$(sed -n 's/.*:\([0-9]*\)$/\1/p' "$work/scole.out" | head -1)
base="http://127.0.0.1:$port"

# A stored result of about 200 KB: a modes job with shapes (size depends on count).
id=$(curl -s -X POST "$base/api/jobs" -H 'Content-Type: application/json' \
  -d '{"kind":"modes","params":{"case":"actual","count":30,"include_shapes":true}}' | sed -n 's/.*"id":"\([0-9a-f]*\)".*/\1/p')
for _ in $(seq 300); do
  st=$(curl -s "$base/api/jobs/$id" | sed -n 's/.*"status":"\([a-z]*\)".*/\1/p')
  [ "$st" = succeeded ] && break
  sleep 0.1
done

mkdir -p "$work/www/api/jobs/$id"
curl -s "$base/api/health" -o "$work/www/api/health"
curl -s "$base/api/jobs/$id/result" -o "$work/www/api/jobs/$id/result"
result_bytes=$(stat -c %s "$work/www/api/jobs/$id/result")

nport=$((port + 1))
cat >"$work/nginx.conf" <<EOF
worker_processes 2;
pid $work/nginx.pid;
error_log $work/nginx.err;
events { worker_connections 1024; }
http {
  access_log off;
  default_type application/json;
  keepalive_requests 1000000;
  client_body_temp_path $work/tmp; proxy_temp_path $work/tmp; fastcgi_temp_path $work/tmp;
  uwsgi_temp_path $work/tmp; scgi_temp_path $work/tmp;
  server { listen 127.0.0.1:$nport; root $work/www; }
}
EOF
mkdir -p "$work/tmp"
"$NGINX" -c "$work/nginx.conf" -p "$work"
sleep 0.3

# wrk -> "req/s p50_ms p99_ms"
measure() {
  local url=$1 conns=$2 threads=2
  [ "$conns" -lt 2 ] && threads=1
  wrk -t"$threads" -c"$conns" -d"${DURATION}s" --latency "$url" 2>/dev/null | awk '
    /Requests\/sec/ {rps=$2}
    /^ +50%/ {p50=$2} /^ +99%/ {p99=$2}
    function ms(x) { if (x ~ /us$/) return x/1000; if (x ~ /ms$/) return x+0; if (x ~ /s$/) return x*1000; return x }
    END { printf "%.0f %.3f %.3f\n", rps, ms(p50), ms(p99) }'
}

echo "scole $("$SCOLE" --version | awk '{print $2}') vs $("$NGINX" -v 2>&1 | sed 's/.*\///'), $(nproc) cores, ${DURATION} s per run, result $result_bytes bytes"
printf "| path | connections | scole req/s | scole p50 ms | scole p99 ms | nginx req/s | nginx p99 ms | scole/nginx |\n"
printf "| --- | --- | --- | --- | --- | --- | --- | --- |\n"
for path in "/api/health" "/api/jobs/$id/result"; do
  label=$path; [ "$path" != "/api/health" ] && label="result (~$((result_bytes / 1024)) KB)"
  for c in 1 16 64; do
    read -r s_rps s_p50 s_p99 < <(measure "$base$path" "$c")
    read -r n_rps _ n_p99 < <(measure "http://127.0.0.1:$nport$path" "$c")
    ratio=$(awk -v a="$s_rps" -v b="$n_rps" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "-" }')
    printf "| %s | %d | %s | %s | %s | %s | %s | %s |\n" "$label" "$c" "$s_rps" "$s_p50" "$s_p99" "$n_rps" "$n_p99" "$ratio"
  done
done
