#!/usr/bin/env bash
# Installs what is missing, builds Release in build/release and runs the daemon
# in the foreground on 127.0.0.1:${PORT:-8080} with the loopback-only DDS config.
# Extra arguments go to `vertiplan serve` (e.g. --workers 2).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build_dir="build/release"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DVERTIPLAN_BUILD_TESTS=OFF -DVERTIPLAN_BUILD_BENCH=OFF >/dev/null
cmake --build "$build_dir" -j "$(nproc)" --target vertiplan
port="${PORT:-8080}"
export CYCLONEDDS_URI="file://$PWD/deploy/config/cyclonedds-loopback.xml"
cat >&2 <<MSG
vertiplan: starting on http://127.0.0.1:${port} (Ctrl-C or SIGTERM drains and stops). Try:
  curl -s http://127.0.0.1:${port}/health/live
  curl -s -H 'Prefer: wait=10' -H 'Content-Type: application/json' \\
       --data @proto/json/v1/examples/cruise_descent_scenario1.json http://127.0.0.1:${port}/v1/plans
MSG
exec "$build_dir/service/vertiplan" serve --listen "127.0.0.1:${port}" "$@"
