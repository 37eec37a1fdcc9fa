#!/bin/sh
# Prints the Debian package names of scripts/debian-packages.txt (comments and blank lines
# dropped), one a line. Used by scripts/setup.sh and the Dockerfile, so both install exactly
# the same list.
set -eu
list="${1:-$(dirname "$0")/debian-packages.txt}"
sed -e 's/#.*//' -e 's/[[:space:]]//g' "$list" | grep -v '^$'
