#!/usr/bin/env bash
# Wall time of a 32-cell sweep (`armyant sweep --local` + `collect`) against
# the same 32 runs one by one with `armyant run --seed S --set …` (issue 19's
# goal: the overhead of sweep + collect under 2 %).
#
#   cargo build --release && bench/sweep_overhead.sh [ROUNDS] [THREADS]
#
# Each round times both, sweep first then one by one, in a fresh folder.
set -euo pipefail
cd "$(dirname "$0")/.."
ARMYANT="${ARMYANT:-$PWD/target/release/armyant}"
ROUNDS="${1:-2}"
THREADS="${2:-2}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat > "$work/bench.toml" <<'TOML'
scenario = "animat"
seeds = [1]
design = "grid"
metrics = ["lcs.success_rate"]
[set]
"scenario.seeds" = 4
"scenario.trials" = 10
[vary]
"environment.max_steps" = [100, 200, 300, 400]
"environment.payoff.w_crash" = [0.5, 1.0, 2.0, 4.0]
"controllers.lcs.discovery.mutation" = [0.05, 0.1]
TOML
now() { date +%s.%N; }
for r in $(seq 1 "$ROUNDS"); do
  d="$work/round-$r"
  mkdir -p "$d"
  t0=$(now)
  "$ARMYANT" sweep "$work/bench.toml" --local --out "$d/sweep" --threads "$THREADS" > /dev/null
  "$ARMYANT" sweep collect "$d/sweep" > /dev/null
  t1=$(now)
  # The same runs, one `armyant run` each (the overrides from the manifest).
  python3 - "$d/sweep/manifest.json" > "$d/runs.txt" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
for c in m["cells"]:
    for r in c["runs"]:
        print(r["seed"], c["index"], " ".join("--set " + o for o in c["overrides"]))
PY
  t2=$(now)
  while read -r seed cell sets; do
    # shellcheck disable=SC2086
    "$ARMYANT" run animat --seed "$seed" $sets --threads "$THREADS" --out "$d/one/$cell-$seed" > /dev/null
  done < "$d/runs.txt"
  t3=$(now)
  cells=$(wc -l < "$d/runs.txt")
  python3 -c "s=$t1-$t0; o=$t3-$t2; print(f'round $r: $cells runs, sweep --local + collect {s:.2f} s, one by one {o:.2f} s, overhead {100*(s-o)/o:+.2f} %')"
  # The sweep's runs are the one-by-one runs.
  for f in "$d"/sweep/cells/*/seed-*/metrics.csv; do
    cell=$(basename "$(dirname "$(dirname "$f")")"); cell=$((10#${cell#cell-}))
    cmp -s "$f" "$d/one/$cell-1/metrics.csv" || { echo "differs: $f"; exit 1; }
  done
done
