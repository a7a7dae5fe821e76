#!/usr/bin/env bash
# Side-by-side: armyant-control's Mamdani controller vs scikit-fuzzy's
# ControlSystemSimulation on the same system — 2 inputs with 3 triangular
# terms each on [-1, 1], 9 rules (min AND, max aggregation), output with 3
# terms on a 101-point universe, centroid. Prints both per-call times and
# the ratio. Goal (issue 9): armyant ≤ 1 µs per call.
#
# Usage: bench/fuzzy_ratio.sh [CALLS]   (scikit-fuzzy calls timed; default 5000)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
calls="${1:-5000}"
cd "$repo"

. "$repo/bench/peer_venv.sh"
ensure_peer_venv "$repo" 'import numpy, skfuzzy, scipy, networkx' numpy scipy networkx scikit-fuzzy

rs_out="$(cargo bench -q -p armyant-control --bench fuzzy -- mamdani_2x9_call 2>/dev/null)"
echo "$rs_out" | grep -A1 mamdani_2x9_call | head -2
# criterion prints "time:   [low est high]" with units; take the estimate in ns.
rs_ns="$(echo "$rs_out" | grep -oE 'time: +\[[^]]+\]' | head -1 | awk '{
  v = $4; u = $5;
  if (u == "ps") v /= 1000; else if (u == "µs" || u == "us") v *= 1000; else if (u == "ms") v *= 1e6;
  print v }')"

py_ns="$(OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 .venv/bin/python - "$calls" <<'PY'
import sys, time
import numpy as np
import skfuzzy as fuzz
from skfuzzy import control as ctrl
n = int(sys.argv[1])
u = np.linspace(-1, 1, 101)
a, b = ctrl.Antecedent(u, "a"), ctrl.Antecedent(u, "b")
out = ctrl.Consequent(u, "out", defuzzify_method="centroid")
for v in (a, b, out):
    v["lo"] = fuzz.trimf(u, [-1, -1, 0]); v["mid"] = fuzz.trimf(u, [-1, 0, 1]); v["hi"] = fuzz.trimf(u, [0, 1, 1])
names = ["lo", "mid", "hi"]
rules = []
for i in range(3):
    for j in range(3):
        k = 0 if i + j < 2 else (1 if i + j == 2 else 2)
        rules.append(ctrl.Rule(a[names[i]] & b[names[j]], out[names[k]]))
sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))
best = float("inf")
for rep in range(3):
    t = time.perf_counter()
    for c in range(n):
        x = (c % 200) / 100.0 - 1.0
        sim.input["a"] = x; sim.input["b"] = -0.5 * x
        sim.compute()
    best = min(best, (time.perf_counter() - t) / n)
print(best * 1e9)
PY
)"
awk -v r="$rs_ns" -v p="$py_ns" 'BEGIN {
  printf "armyant Mamdani: %.0f ns/call   scikit-fuzzy: %.0f ns/call   ratio scikit-fuzzy/armyant = %.0fx\n", r, p, p / r }'
