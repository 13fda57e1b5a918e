#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine, builds, and runs every test: the whole suite on
# the dev preset (the real CAN stack under qemu included: label vcan), then the Debian package built
# from the dev tree and checked from a scratch root, the house style (clang-format, clang-tidy),
# then the core, device and CLI tests again under AddressSanitizer + UBSan, the threaded tests
# under ThreadSanitizer, then each libFuzzer target for a short while.
# Ends with one line per stage and its time, also when a stage fails.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

stage_lines=()
started=$SECONDS
report() {
  local rc=$?
  echo "== stages"
  for line in "${stage_lines[@]}"; do echo "$line"; done
  printf '%-52s %5d s%s\n' "total" $((SECONDS - started)) "$( ((rc == 0)) || echo "  (FAILED, exit $rc)")"
}
trap report EXIT

# stage NAME COMMAND...: runs COMMAND and records its time, or its failure, under NAME.
stage() {
  local name=$1 t0=$SECONDS rc=0
  shift
  echo "== $name"
  "$@" || rc=$?
  stage_lines+=("$(printf '%-52s %5d s%s' "$name" $((SECONDS - t0)) "$( ((rc == 0)) || echo "  FAILED")")")
  return "$rc"
}

stage "set-up (Debian packages)" installer/setup.sh
stage "dev build" installer/build.sh dev
stage "dev suite" ctest --preset dev -j "$jobs"
stage "package: cpack on dev, installed and checked" installer/check-package.sh build/dev
stage "style: clang-format, clang-tidy as errors" scripts/check-style.sh build/dev
stage "asan build (ASan + UBSan)" installer/build.sh asan
# The real CAN stack under qemu (label vcan) is a timing test and runs in the dev suite: its ASan
# build inside a guest without KVM once missed 294 of 2000 exchanges and failed on time alone.
stage "asan suite: core, device and the CLI" ctest --preset asan -j "$jobs" -L 'core|device|app' -LE vcan
stage "tsan build (threaded tests)" installer/build.sh tsan
stage "tsan suite: label threads" ctest --preset tsan -j "$jobs"
stage "libFuzzer targets, 10 s each" scripts/fuzz.sh 10
