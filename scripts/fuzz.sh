#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in build/fuzz and runs each for
# the given seconds (default 300), starting from its seeds in fuzz/corpus/<name>/ and keeping the
# grown corpus in build/fuzz/corpus/<name>/. Prints executions per target; exits 1 on a finding
# (the crashing input is kept in build/fuzz/artifacts/<name>/, its reproducer command printed).
#   scripts/fuzz.sh [seconds-per-target]        HYBRIDARM_JOBS=N limits the build's parallelism
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
if ! [[ $seconds =~ ^[0-9]+$ ]] || ((seconds == 0)); then
  echo "fuzz: seconds per target must be a positive whole number, not '$seconds'" >&2
  exit 2
fi
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ is missing (packages clang and libclang-rt-14-dev; run installer/setup.sh)" >&2
  exit 1
fi
build=build/fuzz
jobs=${HYBRIDARM_JOBS:-$(nproc)}

cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHYBRIDARM_FUZZ=ON -DHYBRIDARM_BUILD_UI=OFF -DHYBRIDARM_BUILD_BENCH=OFF \
  -DHYBRIDARM_BUILD_TESTS=OFF -DHYBRIDARM_WERROR=OFF >/dev/null
cmake --build "$build" --target hybridarm_fuzzers -j "$jobs"

summary=()
failed=0
while IFS='|' read -r name binary seeds dict; do
  [[ -n $name ]] || continue
  corpus=$build/corpus/$name
  artifacts=$build/artifacts/$name/
  mkdir -p "$corpus" "$artifacts"
  args=(-max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$artifacts"
        -max_len=4096 -timeout=10 -rss_limit_mb=2048)
  [[ -n $dict ]] && args+=(-dict="$dict")
  dirs=("$corpus")
  [[ -d $seeds ]] && dirs+=("$seeds")
  log=$build/$name.log
  echo "== $name for $seconds s"
  if "$binary" "${args[@]}" "${dirs[@]}" >"$log" 2>&1; then
    result=ok
  else
    result="FINDING (see $log; reproduce: $binary $artifacts<file>)"
    failed=1
    tail -n 40 "$log"
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 || true)
  units=$(find "$corpus" -type f | wc -l)
  summary+=("$(printf '%-28s %12s execs  %-10s corpus %5s  %s' "$name" "${execs:-?}" "$cov" "$units" "$result")")
done <"$build/fuzz/fuzzers.txt"

echo "== fuzz summary ($seconds s per target)"
printf '%s\n' "${summary[@]}"
exit "$failed"
