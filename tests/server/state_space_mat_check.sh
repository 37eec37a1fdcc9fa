#!/bin/sh
# Runs state_space_mat_check.py with a Python that has SciPy (Debian's /usr/bin/python3 first:
# a python3 earlier on PATH, e.g. pyenv's, may lack it). Exit 77 = skipped (CTest SKIP_RETURN_CODE).
# Usage: state_space_mat_check.sh SCOLE_EXE WORK_DIR
dir=$(dirname "$0")
for py in /usr/bin/python3 python3; do
  if command -v "$py" >/dev/null 2>&1 && "$py" -c 'import scipy.io, numpy' >/dev/null 2>&1; then
    exec "$py" "$dir/state_space_mat_check.py" "$@"
  fi
done
echo "SKIP: no python3 with SciPy (install python3-scipy: scripts/setup.sh --tests, scripts/test-packages.txt)"
exit 77
