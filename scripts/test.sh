#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (GoogleTest suites,
# Dockerfile check, fuzz corpus and a bounded libFuzzer run, dashboard unit and browser tests)
# through CTest. The ASan+UBSan suite is scripts/sanitize.sh (too slow for CI: README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --tests
# The libFuzzer build (clang, build-fuzz/: only spec_fuzz and the libraries it needs) for the
# CTest fuzz_spec_smoke; exit 77 = no clang here, and that test is then skipped.
bash scripts/fuzz.sh build || [ $? -eq 77 ]
ctest --test-dir build --output-on-failure -j2
