#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine, builds, and runs every test: the whole suite on
# the dev preset (the real CAN stack under qemu included: label vcan), then the core and device
# tests again under AddressSanitizer + UBSan, then each libFuzzer target for a short while.
set -euo pipefail
cd "$(dirname "$0")/.."
installer/setup.sh
jobs=$(nproc)

echo "== dev build and the whole suite"
installer/build.sh dev
ctest --preset dev -j "$jobs"

echo "== asan build (ASan + UBSan) and the core and device tests"
installer/build.sh asan
ctest --preset asan -j "$jobs" -L 'core|device'

echo "== libFuzzer targets, 10 s each (scripts/fuzz.sh N for longer runs)"
scripts/fuzz.sh 10
