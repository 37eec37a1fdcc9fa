#!/usr/bin/env bash
# Regenerates the figure gallery: docs/figures.md (`scole figures`: the paper's claim, our numbers
# and the verdict per figure) and its pictures docs/img/figures/*.png (tests/browser/figures.mjs:
# the dashboard in headless Chromium on each figure's named scenario). Commit both; the api test
# FiguresDoc fails when either is out of date or missing.
#   scripts/update-figures.sh            (BUILD=build by default)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
cmake --build "$BUILD" -j2 --target scole
"$BUILD/server/scole" figures --out docs/figures.md
[ -d web/node_modules ] || (cd web && npm ci)
out="$BUILD/test-artifacts/figures"
node tests/browser/figures.mjs "$BUILD/server/scole" --web web --out "$out" --figures docs/figures.md
mkdir -p docs/img/figures
rm -f docs/img/figures/*.png
cp "$out"/*.png docs/img/figures/
echo "docs/figures.md and $(ls docs/img/figures/*.png | wc -l) pictures in docs/img/figures/ updated"
