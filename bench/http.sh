#!/usr/bin/env bash
# HTTP throughput and latency of `scole serve` beside nginx serving the same bytes as static
# files, with wrk on the same machine (issue 11, target 1). Bench-only dependencies (wrk, nginx)
# are installed here if missing; nothing of this runs in the test suite.
#
#   bash bench/http.sh [build/server/scole] [duration_s=10] [baseline_scole]
#
# Prints one table row per (path, connections): requests/s and p50/p99 latency for scole and
# nginx, and the ratio. The "result" row is GET /api/jobs/{id}/result of a stored ~280 KB
# result; nginx serves the identical body from a file. Both keep connections alive; wrk uses
# 2 threads (or 1 for 1 connection). With a third argument (another scole binary, e.g. one
# built from main) that server is measured too, right after the first in every row, with the
# server CPU time per request of both (process CPU from /proc, the steadier figure on a
# shared machine).
#
# Every answer is checked: nginx and scole must serve byte-identical bodies before the runs,
# and a run with any non-2xx response prints ERROR instead of a figure. (Run as root, nginx's
# workers could not read the mktemp folder (mode 0700) and answered 403 to every request: the
# earlier "nginx" figures in bench/README.md measured those 403 pages.)
set -euo pipefail
cd "$(dirname "$0")/.."
SCOLE=${1:-build/server/scole}
DURATION=${2:-10}
BASE=${3:-}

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
  [ -n "${base_pid:-}" ] && kill "$base_pid" 2>/dev/null || true
  [ -f "$work/nginx.pid" ] && kill "$(cat "$work/nginx.pid")" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
# nginx's workers run as another user when started by root: they must be able to read the files.
chmod 755 "$work"

# scole on a free port, fresh database; prints the port.
start_scole() {
  local bin=$1 name=$2
  "$bin" serve --port 0 --db "$work/$name.db" --workers 1 --log-level warn >"$work/$name.out" 2>"$work/$name.err" &
  echo $! >"$work/$name.pid"
  for _ in $(seq 100); do grep -q "listening on" "$work/$name.out" 2>/dev/null && break; sleep 0.1; done
  sed -n 's/.*:\([0-9]*\)$/\1/p' "$work/$name.out" | head -1
}

# A stored result of about 280 KB: a modes job with shapes (size depends on count); prints its id.
store_result() {
  local url=$1 id st
  id=$(curl -s -X POST "$url/api/jobs" -H 'Content-Type: application/json' \
    -d '{"kind":"modes","params":{"case":"actual","count":30,"include_shapes":true}}' | sed -n 's/.*"id":"\([0-9a-f]*\)".*/\1/p')
  for _ in $(seq 300); do
    st=$(curl -s "$url/api/jobs/$id" | sed -n 's/.*"status":"\([a-z]*\)".*/\1/p')
    [ "$st" = succeeded ] && break
    sleep 0.1
  done
  echo "$id"
}

port=$(start_scole "$SCOLE" scole)
scole_pid=$(cat "$work/scole.pid")
base="http://127.0.0.1:$port"
id=$(store_result "$base")
if [ -n "$BASE" ]; then
  bport=$(start_scole "$BASE" base)
  base_pid=$(cat "$work/base.pid")
  bid=$(store_result "http://127.0.0.1:$bport")
fi

mkdir -p "$work/www/api/jobs/$id"
curl -s "$base/api/health" -o "$work/www/api/health"
curl -s "$base/api/jobs/$id/result" -o "$work/www/api/jobs/$id/result"
result_bytes=$(stat -c %s "$work/www/api/jobs/$id/result")
chmod -R a+rX "$work/www"

nport=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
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

# Before any run: nginx serves exactly scole's bytes (a 403 page or a 404 would be measured too).
curl -s "http://127.0.0.1:$nport/api/jobs/$id/result" -o "$work/nginx.body"
if ! cmp -s "$work/nginx.body" "$work/www/api/jobs/$id/result" ||
   [ "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$nport/api/health")" != 200 ]; then
  echo "nginx does not serve scole's bytes: $(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$nport/api/jobs/$id/result")" >&2
  exit 1
fi

# CPU seconds (user + system) of a process so far.
cpu_s() { awk -v hz="$(getconf CLK_TCK)" '{printf "%.4f", ($14 + $15) / hz}' "/proc/$1/stat"; }

# wrk -> "req/s p50_ms p99_ms requests"; "ERROR ..." when any answer was not 2xx.
measure() {
  local url=$1 conns=$2 threads=2
  [ "$conns" -lt 2 ] && threads=1
  wrk -t"$threads" -c"$conns" -d"${DURATION}s" --latency "$url" 2>/dev/null | awk '
    /Requests\/sec/ {rps=$2}
    /requests in/ {n=$1}
    /Non-2xx/ {bad=$NF}
    /^ +50%/ {p50=$2} /^ +99%/ {p99=$2}
    function ms(x) { if (x ~ /us$/) return x/1000; if (x ~ /ms$/) return x+0; if (x ~ /s$/) return x*1000; return x }
    END { if (bad > 0) printf "ERROR %d-non-2xx - %d\n", bad, n; else printf "%.0f %.3f %.3f %d\n", rps, ms(p50), ms(p99), n }'
}

# measure with the server's CPU per request: "req/s p50 p99 cpu_us_per_request"
measure_scole() {
  local url=$1 conns=$2 pid=$3 t0 t1 rps p50 p99 n
  t0=$(cpu_s "$pid")
  read -r rps p50 p99 n < <(measure "$url" "$conns")
  t1=$(cpu_s "$pid")
  echo "$rps $p50 $p99 $(awk -v a="$t0" -v b="$t1" -v n="$n" 'BEGIN { if (n > 0) printf "%.1f", (b - a) * 1e6 / n; else print "-" }')"
}

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b + 0 > 0 && a + 0 > 0) printf "%.2f", a / b; else print "-" }'; }
echo "scole $("$SCOLE" --version | awk '{print $2}') vs $("$NGINX" -v 2>&1 | sed 's/.*\///'), $(nproc) cores, ${DURATION} s per run, result $result_bytes bytes, load average $(cut -d' ' -f1-3 /proc/loadavg)"
if [ -z "$BASE" ]; then
  printf "| path | connections | scole req/s | scole p50 ms | scole p99 ms | scole CPU us/req | nginx req/s | nginx p99 ms | scole/nginx |\n"
  printf "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
else
  printf "| path | connections | scole req/s | scole p50 / p99 ms | scole CPU us/req | nginx req/s | nginx p99 ms | scole/nginx | baseline req/s | baseline p50 / p99 ms | baseline CPU us/req | baseline/nginx |\n"
  printf "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
fi
for kind in health result; do
  if [ $kind = health ]; then path=/api/health; bpath=/api/health; label=/api/health
  else path="/api/jobs/$id/result"; bpath="/api/jobs/${bid:-}/result"; label="result (~$((result_bytes / 1024)) KB)"; fi
  for c in 1 16 64; do
    read -r s_rps s_p50 s_p99 s_cpu < <(measure_scole "$base$path" "$c" "$scole_pid")
    read -r n_rps _ n_p99 _ < <(measure "http://127.0.0.1:$nport$path" "$c")
    if [ -z "$BASE" ]; then
      printf "| %s | %d | %s | %s | %s | %s | %s | %s | %s |\n" "$label" "$c" "$s_rps" "$s_p50" "$s_p99" "$s_cpu" "$n_rps" "$n_p99" "$(ratio "$s_rps" "$n_rps")"
    else
      read -r b_rps b_p50 b_p99 b_cpu < <(measure_scole "http://127.0.0.1:$bport$bpath" "$c" "$base_pid")
      printf "| %s | %d | %s | %s / %s | %s | %s | %s | %s | %s | %s / %s | %s | %s |\n" "$label" "$c" "$s_rps" "$s_p50" "$s_p99" "$s_cpu" \
        "$n_rps" "$n_p99" "$(ratio "$s_rps" "$n_rps")" "$b_rps" "$b_p50" "$b_p99" "$b_cpu" "$(ratio "$b_rps" "$n_rps")"
    fi
  done
done
