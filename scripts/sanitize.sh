#!/usr/bin/env bash
# Builds the C++ test suite with AddressSanitizer + UndefinedBehaviorSanitizer (g++, the
# CMake preset `asan`, build-asan/) and runs it (ctest -LE 'browser|fuzz'). Any finding fails the run:
# UBSan aborts (-fno-sanitize-recover=undefined), ASan and LeakSanitizer halt the process, and
# the failing test prints the report with its stack.
# Not part of scripts/test.sh (CI): see README.md, "Sanitizers and fuzzing", for the timings.
# Usage: scripts/sanitize.sh [extra ctest arguments, e.g. -R server]
# Needs the packages of scripts/debian-packages.txt (scripts/setup.sh) and ccache for rebuilds.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
command -v ccache >/dev/null 2>&1 || { echo "sanitize: ccache is not installed (apt-get install ccache)"; exit 1; }

# LeakSanitizer stops the process's threads through ptrace at exit; where ptrace is forbidden
# (some containers, or under strace/gdb) it dies with "LeakSanitizer has encountered a fatal
# error". Probe once with a tiny leak-free program and turn leak detection off only then.
detect_leaks=1
probe_dir=$(mktemp -d)
trap 'rm -rf "$probe_dir"' EXIT
echo 'int main() { return 0; }' > "$probe_dir/probe.cpp"
if ! g++ -fsanitize=address "$probe_dir/probe.cpp" -o "$probe_dir/probe" 2>"$probe_dir/cc.log"; then
  cat "$probe_dir/cc.log"; echo "sanitize: g++ cannot build with -fsanitize=address"; exit 1
fi
if ! ASAN_OPTIONS=detect_leaks=1 "$probe_dir/probe" >"$probe_dir/run.log" 2>&1; then
  detect_leaks=0
  echo "sanitize: LeakSanitizer does not work here (needs ptrace), leak detection OFF:"
  sed 's/^/  /' "$probe_dir/run.log"
fi

# halt_on_error: stop at the first report, with a non-zero exit, so the test fails;
# detect_stack_use_after_return: catches references to a dead stack frame (lambdas, threads);
# check_initialization_order: static-initialisation order bugs between translation units.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=$detect_leaks:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1${SCOLE_EXTRA_ASAN_OPTIONS:+:$SCOLE_EXTRA_ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
echo "sanitize: ASAN_OPTIONS=$ASAN_OPTIONS"
echo "sanitize: UBSAN_OPTIONS=$UBSAN_OPTIONS"

t0=$(date +%s)
cmake --preset asan
cmake --build --preset asan
t1=$(date +%s)
# Label fuzz (fuzz_spec_smoke) runs the clang libFuzzer build, the same in every suite: left out.
ctest --test-dir build-asan -LE 'browser|fuzz' --output-on-failure -j2 "$@"
t2=$(date +%s)
echo "sanitize: build $((t1 - t0)) s, tests $((t2 - t1)) s"
