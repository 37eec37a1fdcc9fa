#!/bin/sh
# Prints the Debian packages that provide the shared libraries a binary loads (its runtime
# dependencies), one a line. The Dockerfile's runtime stage installs exactly these, so the
# image cannot drift from what the build linked.
set -eu
bin="$1"
ldd "$bin" | awk '/=> \// { print $3 } /^[[:space:]]*\/[^ ]+ \(/ { print $1 }' | sort -u | while read -r lib; do
  for p in "$lib" "$(readlink -f "$lib")" "/usr$lib" "$(echo "$lib" | sed 's|^/usr||')"; do
    if pkg=$(dpkg -S "$p" 2>/dev/null); then
      echo "$pkg" | head -n1 | cut -d: -f1
      break
    fi
  done
done | sort -u
