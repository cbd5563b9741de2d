#!/usr/bin/env bash
# Sets everything up and runs every test: the development build, then the same suite
# under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs="$(nproc)"
cmake --preset dev
cmake --build --preset dev -j"$jobs"
ctest --preset dev
cmake --preset asan
cmake --build --preset asan -j"$jobs"
ctest --preset asan
