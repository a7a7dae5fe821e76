#!/usr/bin/env bash
# The whole boundary sweep (issue 21, defect 2): every runnable case of
# family_suite.rs's boundary test — every numeric key of every shipped
# scenario at 0, -1, 5e-324, 2^32, 2^63-1, 1e308, nan and inf, on top of the
# suite's shortening overrides, that validates and is small enough to run —
# run with the release binary, JOBS at a time, each under a timeout. CI runs
# one case of each (scenario, key) pair; this runs them all.
#
# Prints the counts, and every case that crashed (exit other than 0 or 2),
# hung (past the timeout) or was refused (exit 2: the test validated it, so
# the CLI must run it); fails if there is any.
#
# Usage: bench/boundary.sh [JOBS] [TIMEOUT_S]   (default 2 60)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${1:-2}"
limit="${2:-60}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cargo build --release -q -p armyant
# The case list, from the test itself (it validates every case first).
ARMYANT_BOUNDARY_LIST="$work/cases.tsv" cargo test -q -p armyant --test family_suite \
  every_numeric_key_at_its_boundaries_validates_or_is_refused_and_runs -- --exact >/dev/null 2>"$work/list.err" || {
  cat "$work/list.err" >&2
  exit 1
}
[ -s "$work/cases.tsv" ] || { echo "FAIL: the test listed no cases" >&2; cat "$work/list.err" >&2; exit 1; }
total=$(wc -l <"$work/cases.tsv")
echo "boundary: $total runnable cases, $jobs at a time, ${limit} s each"
export ARMYANT_BIN="$PWD/target/release/armyant" WORK="$work" LIMIT="$limit"
run_case() {
  # "$1": the case's number, a tab, then the case.
  local n name
  IFS=$'\t' read -r -a parts <<<"$1"
  n="${parts[0]}"
  parts=("${parts[@]:1}")
  name="${parts[0]}"
  local args=(run "$name" --threads 1 --out "$WORK/run-$n")
  for s in "${parts[@]:1}"; do args+=(--set "$s"); done
  local rc=0
  RUST_BACKTRACE=0 timeout --kill-after=5 "$LIMIT" "$ARMYANT_BIN" "${args[@]}" >/dev/null 2>"$WORK/err-$n" || rc=$?
  rm -rf "$WORK/run-$n"
  case "$rc" in
    0) rm -f "$WORK/err-$n" ;;
    124 | 137) echo "HUNG $name ${parts[*]:1}" ;;
    *) echo "EXIT $rc $name ${parts[*]:1}: $(grep -m1 -A1 -E 'panicked at|^error' "$WORK/err-$n" | tr '\n' ' ' | cut -c1-300)" ;;
  esac
}
export -f run_case
t0=$(date +%s)
awk '{ print NR "\t" $0 }' "$work/cases.tsv" |
  xargs -d '\n' -P "$jobs" -n 1 bash -c 'run_case "$1"' _ >"$work/bad.txt"
t1=$(date +%s)
bad=$(wc -l <"$work/bad.txt")
echo "boundary: $total cases run in $((t1 - t0)) s: $((total - bad)) ok, $bad crashed, hung or refused"
if [ "$bad" -gt 0 ]; then
  sort "$work/bad.txt"
  exit 1
fi
