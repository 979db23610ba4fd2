#!/usr/bin/env bash
# Checks that every C++ file of the project is clang-format clean.
# --fix rewrites the files instead.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=(--dry-run --Werror)
if [ "${1:-}" = "--fix" ]; then mode=(-i); fi
mapfile -t files < <(git ls-files -co --exclude-standard -- '*.h' '*.cc' '*.cpp' '*.hpp' | grep -v '^tests/data/' || true)
if [ "${#files[@]}" -eq 0 ]; then exit 0; fi
clang-format "${mode[@]}" "${files[@]}"
echo "lint: ${#files[@]} files clang-format clean"
