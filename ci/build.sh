#!/usr/bin/env bash
# Configures and builds Tessera. Usage: ci/build.sh [BUILD_DIR] [extra cmake args...]
# Release by default; TESSERA_SANITIZE=ON for the ASan/UBSan build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
shift || true
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}" "$@" >"$build.configure.log" 2>&1 || {
  cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j"$jobs"
