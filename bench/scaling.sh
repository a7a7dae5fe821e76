#!/usr/bin/env bash
# Scaling of the simulator (anchors scene, native inputs): cost against
# robots, one process and two at once (the machine's two cores), for
# docs/results/scaling.md. For each N it runs STEPS·10⁴/N env-steps (at
# least 10), so every point does about the same agent-steps, and prints a
# markdown table: agent-steps per CPU-second of one process; with two
# processes started together, each one's rate and their summed rate per
# wall-second (1 vs 2 "threads" of work on 2 cores); then the log–log slope
# of CPU time per env-step against N between neighbouring points (1 =
# linear cost). Every run must end on the same checksum as the one-process
# run of the same N (the two copies do the same work), or the script fails.
#
# Usage: bench/scaling.sh [STEPS_AT_1E4]   (default 100)
set -euo pipefail
repo="$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
base="${1:-100}"
cd "$repo"
cargo build --release -q -p armyant-sim --example anchors_scene
bin="$repo/target/release/examples/anchors_scene"
rate() { grep -oE 'per CPU-second [0-9]+' | grep -oE '[0-9]+$'; }
wall() { grep -oE ', [0-9]+ agent-steps/s' | grep -oE '[0-9]+'; }
end_sum() { grep -E '^checksum end:'; }
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| robots N | env-steps | 1 process: agent-steps/CPU-s | 2 processes: each, agent-steps/CPU-s | 2 processes: summed agent-steps/wall-s | slope d log(CPU-s per env-step) / d log N |"
echo "|---|---|---|---|---|---|"
prev_n=""; prev_cost=""
for n in 100 1000 10000 100000; do
  steps=$(( base * 10000 / n )); [ "$steps" -lt 10 ] && steps=10
  one="$("$bin" "$n" "$steps" 1)"
  a="$(mktemp)"; b="$(mktemp)"
  "$bin" "$n" "$steps" 1 >"$a" & pa=$!
  "$bin" "$n" "$steps" 1 >"$b" & pb=$!
  wait "$pa" "$pb"
  for f in "$a" "$b"; do
    [ "$(end_sum <"$f")" = "$(end_sum <<<"$one")" ] || { echo "FAIL: N=$n two-process run ended on another checksum" >&2; exit 1; }
  done
  r1="$(rate <<<"$one")"; ra="$(rate <"$a")"; rb="$(rate <"$b")"
  wsum=$(( $(wall <"$a") + $(wall <"$b") ))
  cost="$(awk -v r="$r1" -v n="$n" 'BEGIN { printf "%.9g", n / r }')"
  slope="—"
  if [ -n "$prev_n" ]; then
    slope="$(awk -v c1="$prev_cost" -v c2="$cost" -v n1="$prev_n" -v n2="$n" 'BEGIN { printf "%.2f", log(c2 / c1) / log(n2 / n1) }')"
  fi
  echo "| $n | $steps | $r1 | $ra, $rb | $wsum | $slope |"
  rm -f "$a" "$b"
  prev_n="$n"; prev_cost="$cost"
done
echo
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
