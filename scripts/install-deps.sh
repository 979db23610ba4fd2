#!/usr/bin/env bash
# Installs the Debian 12 packages that vertiplan's build, tests and tools need.
# Non-interactive and idempotent: apt-get update runs only when a package is missing.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git clang-format clang-tidy
  # numerics
  libeigen3-dev coinor-libipopt-dev libsuitesparse-dev
  # service
  nlohmann-json3-dev libcpp-httplib-dev libspdlog-dev libfmt-dev
  prometheus-cpp-dev libcli11-dev
  # DDS (idlc ships in cyclonedds-tools and is a build dependency)
  cyclonedds-dev cyclonedds-tools
  # tests and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  curl libxml2-utils python3
  # deployment checks: manifest parsing and the Prometheus scrape test
  python3-yaml prometheus
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
