#!/usr/bin/env bash
# A throwaway PostgreSQL cluster for the tests: initdb in a folder, the server listening only
# on a unix socket in that folder (no TCP port, so parallel clusters never collide), trust
# authentication for the superuser "scole". initdb refuses to run as root: as root the cluster
# belongs to the unprivileged user "nobody" (runuser), and root connects over the socket.
#   pg_cluster.sh start DIR   prints the connection URL (also written to DIR/url); exit 77 when
#                             PostgreSQL is not installed (the callers skip with a message)
#   pg_cluster.sh stop DIR    stops the server and removes DIR
#   pg_cluster.sh fixture-start FILE / fixture-stop FILE: the CTest fixture of the store tests:
#     a cluster in a new /tmp folder, its URL written to FILE (nothing written, exit 0, when
#     PostgreSQL is not installed: the tests then skip with a message)
set -euo pipefail
cmd="${1:?start|stop}"
dir="${2:?folder}"

find_bin() {
  local name="$1" d
  for d in /usr/lib/postgresql/*/bin; do
    [ -x "$d/$name" ] && { echo "$d/$name"; return 0; }
  done
  command -v "$name" 2>/dev/null || return 1
}

as_owner() {
  if [ "$(id -u)" -eq 0 ]; then runuser -u nobody -- "$@"; else "$@"; fi
}

case "$cmd" in
  start)
    initdb=$(find_bin initdb) || { echo "PostgreSQL is not installed (no initdb; scripts/setup.sh --tests installs it)" >&2; exit 77; }
    pg_ctl=$(find_bin pg_ctl) || { echo "PostgreSQL is not installed (no pg_ctl)" >&2; exit 77; }
    mkdir -p "$dir"
    # As root the folder (not its parents: see the callers) is handed to "nobody".
    dir=$(cd "$dir" && pwd)
    [ "$(id -u)" -eq 0 ] && chown nobody "$dir"
    as_owner "$initdb" -D "$dir/data" -U scole --auth=trust --no-sync -E UTF8 --locale=C >"$dir/initdb.log" 2>&1 \
      || { cat "$dir/initdb.log" >&2; exit 1; }
    # Small, fast and unsafe on a crash (fsync off): this cluster only lives for one test run.
    as_owner "$pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 \
      -o "-c listen_addresses='' -c unix_socket_directories='$dir' -c fsync=off -c synchronous_commit=off -c full_page_writes=off -c max_connections=200" \
      start >/dev/null || { cat "$dir/server.log" >&2; exit 1; }
    url="postgresql:///postgres?host=$dir&user=scole"
    echo "$url" >"$dir/url"
    echo "$url"
    ;;
  stop)
    if [ -d "$dir/data" ]; then
      pg_ctl=$(find_bin pg_ctl) || true
      [ -n "${pg_ctl:-}" ] && as_owner "$pg_ctl" -D "$dir/data" -m immediate -w stop >/dev/null 2>&1 || true
    fi
    rm -rf "$dir"
    ;;
  fixture-start)
    rm -f "$dir" "$dir.dir"
    tmp=$(mktemp -d /tmp/scole-pg.XXXXXX)
    echo "$tmp" >"$dir.dir"
    rc=0
    url=$("$0" start "$tmp") || rc=$?
    if [ "$rc" -eq 77 ]; then rm -rf "$tmp" "$dir.dir"; echo "PostgreSQL is not installed: its store tests will skip"; exit 0; fi
    [ "$rc" -eq 0 ] || exit "$rc"
    echo "$url" >"$dir"
    echo "PostgreSQL test cluster: $url"
    ;;
  fixture-stop)
    [ -f "$dir.dir" ] && "$0" stop "$(cat "$dir.dir")"
    rm -f "$dir" "$dir.dir"
    ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
