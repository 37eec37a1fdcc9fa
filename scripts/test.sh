#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (GoogleTest suites,
# Dockerfile check, dashboard unit and browser tests) through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j2
