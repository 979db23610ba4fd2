#!/usr/bin/env bash
# The layering check must fail on a tree that breaks the rule and pass on one that keeps it.
set -euo pipefail
check="$(dirname "$0")/check_layering.py"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/solver/x" "$tmp/api"
echo '#include "solver/conic/solver.h"' > "$tmp/api/ok.cc"
echo '#include <vector>' > "$tmp/solver/x/ok.cc"
python3 "$check" "$tmp" >/dev/null || { echo "clean tree reported as violating"; exit 1; }
echo '#include "api/plan_request.h"' > "$tmp/solver/x/bad.h"
if python3 "$check" "$tmp" >/dev/null; then echo "solver->api include not caught"; exit 1; fi
rm "$tmp/solver/x/bad.h"
echo '#include "service/config.h"' > "$tmp/api/bad.cc"
if python3 "$check" "$tmp" >/dev/null; then echo "api->service include not caught"; exit 1; fi
echo "layering self-test: ok"
