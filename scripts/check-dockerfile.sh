#!/usr/bin/env bash
# Static checks of the Dockerfile (no Docker engine runs in CI):
#  - multi-stage on debian:bookworm; the build stage installs exactly scripts/debian-packages.txt
#    through scripts/list-packages.sh, the same list and parser as scripts/setup.sh
#  - no other package is installed inline but nodejs/npm for the dashboard's web stage
#  - scripts/test-packages.txt (test-only: clang, ccache) is disjoint from the list and not in the image
#  - the runtime stage installs the build's runtime-packages.txt, runs as a non-root user,
#    exposes 8080, has a /data volume, and its ENTRYPOINT serves on 0.0.0.0:8080 with
#    /data/scole.db and /app/web, which it copies from the earlier stages
#  - every COPY source exists in the repository
#  - with a built binary (arg 2), runtime-packages.sh names installed packages
# Usage: check-dockerfile.sh [REPO_ROOT] [SCOLE_BINARY]
set -euo pipefail
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
bin="${2:-}"
df="$root/Dockerfile"
fails=0
passes=0
ok() { passes=$((passes + 1)); echo "ok: $*"; }
bad() { fails=$((fails + 1)); echo "FAIL: $*"; }
check() { local what="$1"; shift; if "$@" >/dev/null 2>&1; then ok "$what"; else bad "$what"; fi; }

[ -f "$df" ] || { echo "FAIL: no Dockerfile at $df"; echo "0 passed, 1 failed"; exit 1; }

# Join continuation lines, drop comments.
flat=$(sed -e 's/[[:space:]]*#.*$//' "$df" | awk '{ if (sub(/\\$/, "")) { buf = buf $0 " " } else { print buf $0; buf = "" } }')
stage_of() {  # prints the instructions of stage $1 (by AS name)
  echo "$flat" | awk -v want="$1" 'toupper($1) == "FROM" { cur = ""; for (i = 2; i <= NF; i++) if (toupper($i) == "AS") cur = $(i + 1) } cur == want'
}

froms=$(echo "$flat" | awk 'toupper($1) == "FROM"')
nfrom=$(echo "$froms" | grep -c . || true)
check "multi-stage build ($nfrom stages)" test "$nfrom" -ge 2
check "every stage is FROM debian:bookworm" bash -c "! echo \"$froms\" | grep -v 'FROM debian:bookworm'"

build=$(stage_of build)
runtime=$(stage_of runtime)
web=$(stage_of web)
check "a stage named build" test -n "$build"
check "a stage named runtime" test -n "$runtime"
check "build stage copies the package list and its parser" \
  bash -c "echo \"\$0\" | grep -E '^COPY .*scripts/list-packages.sh' | grep -q 'scripts/debian-packages.txt'" "$build"
check "build stage installs the list: list-packages.sh debian-packages.txt | xargs apt-get install" \
  bash -c "echo \"\$0\" | grep -Eq 'list-packages.sh [^|]*debian-packages.txt *\| *xargs apt-get install -y --no-install-recommends'" "$build"
check "scripts/setup.sh uses the same list and parser" grep -q 'sh scripts/list-packages.sh' "$root/scripts/setup.sh"

# Inline installs: only nodejs/npm (and packages of the list) are allowed.
listed=$(sh "$root/scripts/list-packages.sh" "$root/scripts/debian-packages.txt")
inline=$(echo "$flat" | grep -oE 'apt-get install [^&|;<]*' | sed -E 's/apt-get install//; s/(^| )-[^ ]+//g' | tr ' ' '\n' | grep -v '^$' || true)
stray=""
for p in $inline; do
  case "$p" in nodejs|npm) ;; *) echo "$listed" | grep -qx "$p" || stray="$stray $p" ;; esac
done
check "no package installed inline outside the list (stray:${stray:- none})" test -z "$stray"
dups=$(echo "$listed" | sort | uniq -d)
check "the package list has no duplicates${dups:+ ($dups)}" test -z "$dups"

# The test-only list (clang for libFuzzer, ccache) stays out of the image: setup.sh --tests installs it.
if [ -f "$root/scripts/test-packages.txt" ]; then
  test_only=$(sh "$root/scripts/list-packages.sh" "$root/scripts/test-packages.txt")
  both=$(printf '%s\n%s\n' "$listed" "$test_only" | sort | uniq -d | tr '\n' ' ')
  check "no package is in both debian-packages.txt and test-packages.txt${both:+ ($both)}" test -z "$both"
  check "the Dockerfile does not use the test-only list" bash -c "! grep -q 'test-packages.txt' '$df'"
  check "scripts/setup.sh installs the test-only list with --tests" grep -q 'scripts/test-packages.txt' "$root/scripts/setup.sh"
fi

check "runtime stage installs the build's runtime-packages.txt" \
  bash -c "echo \"\$0\" | grep -q 'COPY --from=build .*runtime-packages.txt' && echo \"\$0\" | grep -Eq 'xargs apt-get install -y --no-install-recommends < */tmp/runtime-packages.txt'" "$runtime"
user=$(echo "$runtime" | awk 'toupper($1) == "USER" { print $2 }' | tail -n1)
check "runtime stage runs as a non-root user ($user)" bash -c "test -n '$user' && test '$user' != root && test '$user' != 0"
check "runtime stage exposes 8080" bash -c "echo \"\$0\" | grep -Eq '^EXPOSE +8080'" "$runtime"
check "runtime stage declares the /data volume" bash -c "echo \"\$0\" | grep -Eq '^VOLUME.*/data'" "$runtime"
entry=$(echo "$runtime" | awk 'toupper($1) == "ENTRYPOINT"' | tail -n1)
for want in '"serve"' '"--host", "0.0.0.0"' '"--port", "8080"' '"--db", "/data/scole.db"' '"--web", "/app/web"'; do
  check "ENTRYPOINT has $want" bash -c "echo '$entry' | grep -qF -- '$want'"
done
exe=$(echo "$entry" | sed -E 's/^ENTRYPOINT *\[ *"([^"]+)".*/\1/')
check "runtime stage copies the built scole to the ENTRYPOINT's $exe" \
  bash -c "echo \"\$0\" | grep -Eq '^COPY --from=build [^ ]*scole $exe\$'" "$runtime"
check "runtime stage copies the dashboard to /app/web" bash -c "echo \"\$0\" | grep -Eq '^COPY --from=[a-z]+ [^ ]+ /app/web/?\$'" "$runtime"
check "the build stage builds the scole target" bash -c "echo \"\$0\" | grep -q -- '--target scole'" "$build"
if [ -n "$web" ]; then
  check "web stage runs npm ci (vendors the browser libraries)" bash -c "echo \"\$0\" | grep -q 'npm ci'" "$web"
fi

# COPY sources must exist in the repository (and not be ignored by .dockerignore).
missing=""
while read -r src; do
  [ -z "$src" ] && continue
  [ -e "$root/$src" ] || missing="$missing $src"
done < <(echo "$flat" | awk 'toupper($1) == "COPY" && $2 !~ /^--from/ { for (i = 2; i < NF; i++) print $i }')
check "every COPY source exists in the repository (missing:${missing:- none})" test -z "$missing"
check ".dockerignore keeps build trees and node_modules out" bash -c "grep -q '^build/' '$root/.dockerignore' && grep -q 'node_modules' '$root/.dockerignore'"

if [ -n "$bin" ] && [ -x "$bin" ]; then
  rt=$(sh "$root/scripts/runtime-packages.sh" "$bin")
  echo "runtime packages of $bin: $(echo $rt)"
  check "runtime packages include libcpp-httplib0.11 and libsqlite3-0" bash -c "echo '$rt' | grep -qx libcpp-httplib0.11 && echo '$rt' | grep -qx libsqlite3-0"
  check "runtime packages include libmatio11 (the state-space .mat files)" bash -c "echo '$rt' | grep -qx libmatio11"
  check "runtime packages include libpq5 (the PostgreSQL job store)" bash -c "echo '$rt' | grep -qx libpq5"
  notinst=""
  for p in $rt; do dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q "install ok installed" || notinst="$notinst $p"; done
  check "every runtime package is a real, installed package (not:${notinst:- none})" test -z "$notinst"
fi

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
