#!/bin/sh
# Prints the Debian packages that own the shared libraries the given ELF
# binaries load, one per line, sorted: the runtime stage of the Dockerfile
# installs exactly these. Fails if a library belongs to no package.
set -eu
[ "$#" -gt 0 ] || { echo "usage: $0 BINARY..." >&2; exit 2; }
libs=$(for b in "$@"; do ldd "$b"; done | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u)
[ -n "$libs" ] || { echo "runtime-packages: no shared libraries found" >&2; exit 1; }
# dpkg records paths as installed; with /usr merged a library may be known
# under /lib or /usr/lib, by its link name or its target. One query for all.
candidates=$(for lib in $libs; do
  real=$(readlink -f "$lib")
  for p in "$lib" "$real"; do echo "$p"; echo "${p#/usr}"; echo "/usr${p#/usr}"; done
done | sort -u)
# shellcheck disable=SC2086
owned=$(dpkg-query -S $candidates 2>/dev/null || true)
for lib in $libs; do
  real=$(readlink -f "$lib")
  pkg=$(printf '%s\n' "$owned" | awk -F': ' -v a="$lib" -v b="$real" '
    { p = $2; sub(/^\/usr/, "", p); x = a; sub(/^\/usr/, "", x); y = b; sub(/^\/usr/, "", y)
      if (p == x || p == y) { split($1, n, ":"); print n[1]; exit } }')
  if [ -z "$pkg" ]; then
    echo "runtime-packages: no package owns $lib" >&2
    exit 1
  fi
  echo "$pkg"
done | sort -u
