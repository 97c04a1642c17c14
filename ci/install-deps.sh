#!/usr/bin/env bash
# Installs every Debian package Tessera needs to build, test and benchmark.
# Idempotent and non-interactive: packages already present are skipped by apt itself, and the
# package index is refreshed only when something is actually missing (keeps CI re-runs fast).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libopencv-dev libopencv-contrib-dev
  libceres-dev
  libpcl-dev
  libosmesa6-dev
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev
  libyaml-cpp-dev
  nlohmann-json3-dev
  libcli11-dev
  libfmt-dev libspdlog-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
