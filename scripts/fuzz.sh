#!/usr/bin/env bash
# libFuzzer on the job-spec path (tests/fuzz/spec_fuzz.cpp: a POST /api/jobs body through
# json::parse and api::normalize_spec), built with clang++ + ASan + UBSan into build-fuzz/
# (CMake preset `fuzz`: only the target spec_fuzz, scole_api and scole_engine are compiled).
#   scripts/fuzz.sh build          configure + build build-fuzz/ (scripts/test.sh runs this)
#   scripts/fuzz.sh smoke          the CTest test fuzz_spec_smoke: a fixed number of inputs from
#                                  the seed corpus, same seed every time; rebuilds incrementally
#   scripts/fuzz.sh run [SECONDS]  fuzz for SECONDS (default 600), random seed, with inputs up to
#                                  256 KiB; new inputs go to build-fuzz/corpus/, crashes to
#                                  build-fuzz/artifacts/ (replay one: build-fuzz/tests/fuzz/spec_fuzz FILE)
# Exit 77 (CTest: skipped) when clang++ or its libFuzzer runtime is missing (scripts/test-packages.txt),
# or, for `smoke`, when build-fuzz/ was never built.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
mode="${1:-run}"
bin=build-fuzz/tests/fuzz/spec_fuzz
corpus=tests/fuzz/corpus

skip() { echo "SKIP: $*"; exit 77; }

have_libfuzzer() {
  command -v clang++ >/dev/null 2>&1 || return 1
  local d; d=$(mktemp -d)
  printf '#include <cstdint>\n#include <cstddef>\nextern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n' > "$d/t.cpp"
  local ok=0
  clang++ -fsanitize=fuzzer,address,undefined "$d/t.cpp" -o "$d/t" >/dev/null 2>&1 || ok=1
  rm -rf "$d"
  return $ok
}

build() {
  have_libfuzzer || skip "clang++ with libFuzzer is not installed (apt-get install clang libclang-rt-dev; scripts/test-packages.txt)"
  command -v ccache >/dev/null 2>&1 || skip "ccache is not installed (the preset's compiler launcher; scripts/test-packages.txt)"
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
  [ -f build-fuzz/CMakeCache.txt ] || cmake --preset fuzz
  cmake --build --preset fuzz
}

# halt_on_error / -fno-sanitize-recover: a sanitizer report stops the run and fails it.
# Leak detection stays off here: libFuzzer's own -detect_leaks needs ptrace as well, and leaks are
# the ASan suite's job (scripts/sanitize.sh).
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=0:allocator_may_return_null=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"

case "$mode" in
  build)
    build
    ;;
  smoke)
    [ -f build-fuzz/CMakeCache.txt ] || skip "build-fuzz/ is not built: run scripts/fuzz.sh build (scripts/test.sh does)"
    build
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
    mkdir -p build-fuzz/artifacts
    # New inputs go to the throw-away first folder; the corpus in the repository stays as it is.
    # -runs bounds the work (deterministic with -seed), -max_total_time bounds a slow machine.
    # -error_exitcode=1: libFuzzer's default (77) is CTest's skip code, which reported a finding as a skip.
    "$bin" -seed=1 -runs="${SCOLE_FUZZ_RUNS:-20000}" -max_total_time=120 -max_len=4096 -timeout=10 -error_exitcode=1 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/ "$work" "$corpus"
    ;;
  run)
    build
    mkdir -p build-fuzz/corpus build-fuzz/artifacts
    "$bin" -max_total_time="${2:-600}" -max_len=262144 -timeout=10 -error_exitcode=1 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix=build-fuzz/artifacts/ build-fuzz/corpus "$corpus"
    ;;
  *)
    echo "usage: $0 build|smoke|run [SECONDS]" >&2
    exit 2
    ;;
esac
