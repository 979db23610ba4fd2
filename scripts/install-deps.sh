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
# Debian's prometheus package would start a server on 0.0.0.0:9090; tests
# run their own on 127.0.0.1. A policy-rc.d answering 101 stops maintainer
# scripts from starting services during this install.
temp_policy=""
if [ ! -e /usr/sbin/policy-rc.d ]; then
  printf '#!/bin/sh\nexit 101\n' | $SUDO tee /usr/sbin/policy-rc.d >/dev/null
  $SUDO chmod 0755 /usr/sbin/policy-rc.d
  temp_policy=1
fi
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
if [ -n "$temp_policy" ]; then $SUDO rm -f /usr/sbin/policy-rc.d; fi
if [ -d /run/systemd/system ] && systemctl list-unit-files prometheus.service >/dev/null 2>&1; then
  $SUDO systemctl disable --now prometheus.service >/dev/null 2>&1 || true
fi
