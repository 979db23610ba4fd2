#!/usr/bin/env bash
# Installs what is missing, builds in build/test (RelWithDebInfo), runs the
# whole ctest suite with output on failure. Exits non-zero on any failure.
# Options via the environment: VERTIPLAN_TEST_BUILD_DIR, CTEST_ARGS (e.g. "-L conic").
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build_dir="${VERTIPLAN_TEST_BUILD_DIR:-build/test}"
jobs="$(nproc)"
export CYCLONEDDS_URI="file://$PWD/deploy/config/cyclonedds-loopback.xml"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DVERTIPLAN_BUILD_TESTS=ON -DVERTIPLAN_BUILD_BENCH=ON >/dev/null
cmake --build "$build_dir" -j "$jobs"
# shellcheck disable=SC2086
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" ${CTEST_ARGS:-}
