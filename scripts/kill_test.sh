#!/usr/bin/env bash
# The session store's crash test, many times (issue #5): a child process records a synthetic
# session through the real Recorder and is killed with SIGKILL at a random moment; after each
# kill the database must pass PRAGMA integrity_check, the session must be recovered as "crashed"
# and hold every sample the child had reported committed. CTest runs it 20 times; this runs it
# RUNS times (default 200) with the same binary.
#
# Usage: scripts/kill_test.sh [RUNS] [BUILD_DIR]     (BUILD_DIR default: build/dev)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-200}
build=${2:-build/dev}
test_bin="$build/tests/core/store/core_store_crash_test"
if [[ ! -x "$test_bin" ]]; then
  echo "kill_test: $test_bin is not built; build it with: cmake --build $build --target core_store_crash_test" >&2
  exit 2
fi
echo "kill_test: $runs SIGKILL runs with $test_bin"
HYBRIDARM_KILL_RUNS="$runs" exec "$test_bin" --gtest_filter='CrashTest.ASessionKilled*' --gtest_color=no
