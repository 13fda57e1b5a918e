#!/usr/bin/env bash
# Compares the control loop's wake-up latency (bench/rt/loop_latency) with Debian's cyclictest
# (package rt-tests) at the same SCHED_FIFO priority and interval, and prints both p99 and max and
# the ratios ours / cyclictest (target: within 1.1x).
#
# By default the two run CONCURRENTLY for the same duration, so that both see the same machine
# load and the same hypervisor hiccups; --back-to-back runs cyclictest first, then ours.
# cyclictest holds /dev/cpu_dma_latency at 0 while it runs: run concurrently, our loop profits
# from that too; back to back, it does not.
#
# --cpus A,B pins our loop thread to CPU A and cyclictest's to CPU B (default: unpinned), to
# tell a difference between the two programs from a difference between the two CPUs.
#
# usage: scripts/latency_vs_cyclictest.sh [--duration S] [--priority P] [--interval US]
#                                         [--back-to-back] [--cpus A,B] [--harness PATH]
set -euo pipefail

duration=60
priority=40
interval_us=1000
mode=concurrent
harness=""
cpus=""

while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --priority) priority="$2"; shift 2 ;;
    --interval) interval_us="$2"; shift 2 ;;
    --back-to-back) mode=back-to-back; shift ;;
    --harness) harness="$2"; shift 2 ;;
    --cpus) cpus="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ -z "$harness" ]]; then
  harness="$(ls -t "$repo"/build/*/bench/rt/loop_latency 2>/dev/null | head -n 1 || true)"
fi
if [[ -z "$harness" || ! -x "$harness" ]]; then
  echo "loop_latency not found: build the bench/rt targets, or pass --harness PATH" >&2
  exit 1
fi

sudo_cmd=()
if [[ "$(id -u)" -ne 0 ]]; then sudo_cmd=(sudo); fi
if ! command -v cyclictest >/dev/null 2>&1; then
  echo "installing rt-tests for cyclictest"
  "${sudo_cmd[@]}" apt-get install -y rt-tests >/dev/null 2>&1 ||
    { "${sudo_cmd[@]}" apt-get update -qq && "${sudo_cmd[@]}" apt-get install -y rt-tests >/dev/null; }
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rate_hz="$(awk -v i="$interval_us" 'BEGIN { printf "%.6g", 1e6 / i }')"
# -h 10000: 1 µs bins up to 10 ms, as our histogram. -q: only the summary. -m: mlockall.
cyclic=("${sudo_cmd[@]}" cyclictest -m -q -p "$priority" -i "$interval_us" -t 1 -D "$duration"
        -h 10000)
ours=("${sudo_cmd[@]}" "$harness" --duration "$duration" --rate "$rate_hz" --priority "$priority")
if [[ -n "$cpus" ]]; then
  ours+=(--cpu "${cpus%%,*}")
  cyclic+=(-a "${cpus##*,}")
fi

echo "running for ${duration} s, SCHED_FIFO ${priority}, interval ${interval_us} µs, ${mode}" \
  "${cpus:+(ours on CPU ${cpus%%,*}, cyclictest on CPU ${cpus##*,})}"
if [[ "$mode" == concurrent ]]; then
  "${cyclic[@]}" >"$work/cyclictest.txt" 2>&1 &
  cyclic_pid=$!
  "${ours[@]}" >"$work/ours.txt" 2>&1
  wait "$cyclic_pid"
else
  "${cyclic[@]}" >"$work/cyclictest.txt" 2>&1
  "${ours[@]}" >"$work/ours.txt" 2>&1
fi

# cyclictest: nearest-rank p99 from the histogram lines "<µs> <count>", max from its summary.
read -r ct_count ct_p99 ct_max ct_overflow < <(awk '
  /^[0-9]+ [0-9]+$/ { bin[n] = $1 + 0; cnt[n] = $2 + 0; total += $2; n++ }
  /^# Histogram Overflows:/ { overflow = $4 + 0 }
  /^# Max Latencies:/ { max = $4 + 0 }
  END {
    all = total + overflow
    rank = int(0.99 * all); if (rank < 0.99 * all) rank++
    if (rank < 1) rank = 1
    p99 = max; c = 0
    for (i = 0; i < n; i++) { c += cnt[i]; if (c >= rank) { p99 = bin[i]; break } }
    print all, p99, max, overflow
  }' "$work/cyclictest.txt")

read -r our_p99 our_max < <(awk '/^wake_latency_us/ {
    for (i = 2; i < NF; i++) { if ($i == "p99") p99 = $(i + 1); if ($i == "max") max = $(i + 1) }
    print p99, max }' "$work/ours.txt")
our_overruns="$(awk '/^overruns/ { print $2 }' "$work/ours.txt")"
our_cycles="$(awk '/^overruns/ { print $6 }' "$work/ours.txt")"

if [[ -z "${our_p99:-}" || -z "${ct_p99:-}" ]]; then
  echo "could not parse the results" >&2
  echo "--- ours"; cat "$work/ours.txt" >&2
  echo "--- cyclictest"; cat "$work/cyclictest.txt" >&2
  exit 1
fi

echo
echo "--- loop_latency"
grep -E '^(rt|memory|affinity|wake_latency_us|compute_us|overruns):?' "$work/ours.txt"
echo "--- cyclictest"
grep -E '^# (Total|Min|Avg|Max|Histogram Overflows)' "$work/cyclictest.txt"
echo
awk -v op="$our_p99" -v om="$our_max" -v cp="$ct_p99" -v cm="$ct_max" \
    -v oc="$our_cycles" -v cc="$ct_count" -v ov="$our_overruns" -v mode="$mode" 'BEGIN {
  printf "wake-up latency [µs]   %12s %12s %8s\n", "loop_latency", "cyclictest", "ratio"
  rp = (cp > 0) ? op / cp : 0; rm = (cm > 0) ? om / cm : 0
  printf "p99                    %12.1f %12.1f %8.2f\n", op, cp, rp
  printf "max                    %12.1f %12.1f %8.2f\n", om, cm, rm
  printf "samples                %12d %12d\n", oc, cc
  printf "our overruns: %d (%s run)\n", ov, mode
  printf "p99 within 1.1x: %s; max within 1.1x: %s\n", (rp <= 1.1 ? "yes" : "no"), (rm <= 1.1 ? "yes" : "no")
}'
