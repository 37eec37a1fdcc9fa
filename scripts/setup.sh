#!/usr/bin/env bash
# Installs what is missing and builds SCOLE Lab into build/. Idempotent: a second run
# installs nothing and rebuilds only what changed.
#  - Debian packages: exactly scripts/debian-packages.txt (the Dockerfile uses the same list),
#    and with --tests (scripts/test.sh) also scripts/test-packages.txt (clang for libFuzzer, ccache)
#  - nodejs + npm only if `npm` is missing; chromium only if /usr/bin/chromium is missing
#    (the browser tests drive it); neither is in the list, since a machine may bring its own
#  - the dashboard's npm packages (web/), then cmake configure + build (Release)
set -euo pipefail
cd "$(dirname "$0")/.."

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

lists=(scripts/debian-packages.txt)
if [ "${1:-}" = "--tests" ]; then lists+=(scripts/test-packages.txt); fi

missing=()
for p in $(for l in "${lists[@]}"; do sh scripts/list-packages.sh "$l"; done); do
  if ! dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
done
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
[ -x /usr/bin/chromium ] || missing+=(chromium)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
else
  echo "setup: all Debian packages present"
fi

if [ -f web/package.json ]; then
  stamp=web/node_modules/.scole-setup-stamp
  want=$(cat web/package.json web/package-lock.json 2>/dev/null | sha256sum | cut -d' ' -f1)
  if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
    echo "setup: installing the dashboard's npm packages"
    if [ -f web/package-lock.json ]; then
      (cd web && npm ci --no-audit --no-fund)
    else
      (cd web && npm install --no-audit --no-fund)
    fi
    echo "$want" > "$stamp"
  else
    echo "setup: web/node_modules up to date"
  fi
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
