#!/usr/bin/env bash
# The README test command: installs the Debian packages, builds, and runs every test with ctest.
# `ci/test.sh --sanitize` does the same in a separate ASan + UBSan build (build-asan/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/ci/install-deps.sh"
if [ "${1:-}" = "--sanitize" ]; then
  build="$root/build-asan"
  CMAKE_BUILD_TYPE=RelWithDebInfo bash "$root/ci/build.sh" "$build" -DTESSERA_SANITIZE=ON -DTESSERA_BENCHMARKS=OFF
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS="suppressions=$root/ci/lsan.supp"
else
  build="$root/build"
  bash "$root/ci/build.sh" "$build"
fi
ctest --test-dir "$build" --output-on-failure -j"$(nproc 2>/dev/null || echo 2)"
