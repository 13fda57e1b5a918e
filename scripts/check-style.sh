#!/usr/bin/env bash
# The house style (../shared/STYLE.md, .clang-format, .clang-tidy), checked rather than
# remembered (#15):
#   1. clang-format: every tracked C++ file is formatted (clang-format --dry-run -Werror);
#   2. clang-tidy on the production code (app, core, device, ui): naming, bugprone, and no
#      function over 60 lines (readability-function-size), all as errors.
# Usage: scripts/check-style.sh [BUILD_DIR]   (default build/dev: its compile_commands.json)
#        scripts/check-style.sh --format-only | --tidy-only [BUILD_DIR]
# Exits non-zero with the findings when the tree does not meet the style.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

format_check() {
  mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.cpp.in')
  echo "check-style: clang-format on ${#files[@]} files"
  clang-format --dry-run -Werror "${files[@]}"
}

tidy_check() {
  local build=$1
  if [[ ! -f $build/compile_commands.json ]]; then
    echo "check-style: $build/compile_commands.json is missing: configure that build first" >&2
    return 1
  fi
  # The translation units of the production code; generated sources and tests are not ours to
  # hold to the function-size rule (a test's steps read best in one body).
  mapfile -t units < <(git ls-files 'app/*.cpp' 'core/*.cpp' 'device/*.cpp' 'ui/*.cpp')
  echo "check-style: clang-tidy (naming, bugprone, function size) on ${#units[@]} files, $jobs jobs"
  local checks='-*,readability-identifier-naming,bugprone-*,-bugprone-easily-swappable-parameters,readability-function-size'
  local out findings rc=0
  out=$(mktemp)
  # run-clang-tidy 14 has no -warnings-as-errors: every finding in our own files fails the check;
  # a non-zero exit without one is clang-tidy itself failing (a file it could not parse).
  run-clang-tidy -quiet -p "$build" -j "$jobs" -checks="$checks" "${units[@]/#/$PWD/}" 2>&1 |
    sed 's/\x1b\[[0-9;]*m//g' >"$out" || rc=$?
  [[ -n ${HYBRIDARM_TIDY_LOG:-} ]] && cp "$out" "$HYBRIDARM_TIDY_LOG"
  findings=$(grep -E "^$PWD/(app|core|device|ui)/[^:]+:[0-9]+:[0-9]+: (warning|error):" "$out" |
             sort -u || true)
  if [[ -n $findings ]]; then
    echo "$findings" >&2
    echo "check-style: clang-tidy found $(grep -c . <<<"$findings") finding(s)" >&2
  elif ((rc != 0)); then
    tail -40 "$out" >&2
    echo "check-style: clang-tidy failed (exit $rc)" >&2
  fi
  rm -f "$out"
  [[ -z $findings ]] && ((rc == 0))
}

case ${1:-} in
  --format-only) format_check; exit ;;
  --tidy-only) tidy_check "${2:-build/dev}"; exit ;;
esac
format_check
tidy_check "${1:-build/dev}"
echo "check-style: the tree meets the house style"
