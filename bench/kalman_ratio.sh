#!/usr/bin/env bash
# Side-by-side: armyant-tracking's ConstantVelocity Kalman filter vs the
# peers of shared/baselines/bench_kf.py (filterpy's KalmanFilter and a hand
# numpy loop): the same 4-state model, Q, R, P0 and deterministic
# measurements, predict + update per step, single-threaded.
#
# Equal work is checked, not assumed: both sides run the same STEPS (the
# baseline's functions are called with STEPS; its own main(), fixed at
# 100,000 steps, is not run), and the three final state estimates must agree
# to 1e-9 relative, else the script fails. Timing: RUNS paired runs (each
# pair runs armyant, filterpy and numpy once, one after the other); the
# ratio of each pair, then the median and the range over pairs.
#
# Usage: bench/kalman_ratio.sh [STEPS] [RUNS]   (defaults 100000, 5)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
shared="$repo/../shared"
steps="${1:-100000}"
runs="${2:-5}"

cd "$repo"
cargo build --release -q -p armyant-tracking --example kf_bench
bin="$repo/target/release/examples/kf_bench"

. "$repo/bench/peer_venv.sh"
ensure_peer_venv "$repo" 'import numpy, filterpy' numpy filterpy

OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 "$repo/.venv/bin/python" - \
  "$shared/baselines/bench_kf.py" "$bin" "$steps" "$runs" <<'PY'
import re, statistics, subprocess, sys
path, binary, steps, runs = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
src = open(path).read()
# The baseline ends with a bare `main()` call; load its functions without it.
assert src.rstrip().endswith("main()"), "bench_kf.py changed shape"
peer = {}
exec(compile(src.rstrip()[: -len("main()")], path, "exec"), peer)
zs = [peer["meas"](k + 1).reshape(2, 1) for k in range(steps)]
flat = [z.ravel() for z in zs]

rates = {"armyant": [], "filterpy": [], "numpy": []}
finals = {}
for _ in range(runs):
    out = subprocess.run([binary, str(steps), "1"], check=True, capture_output=True, text=True).stdout
    m = re.search(r"(\d+) steps\s+\S+\s+([0-9.e+-]+) steps/s.*x=\[([^\]]+)\]", out)
    assert m and int(m.group(1)) == steps, f"armyant did not run {steps} steps: {out}"
    rates["armyant"].append(float(m.group(2)))
    finals["armyant"] = [float(v) for v in m.group(3).split()]
    for name, fn, data in (("filterpy", peer["run_filterpy"], zs), ("numpy", peer["run_numpy"], flat)):
        wall, x = fn(steps, data)
        rates[name].append(steps / wall)
        finals[name] = [float(v) for v in x]

ref = finals["armyant"]
for name in ("filterpy", "numpy"):
    for a, b in zip(ref, finals[name]):
        if abs(a - b) > 1e-9 * max(1.0, abs(a), abs(b)):
            sys.exit(f"FAIL: final states differ: armyant {ref} vs {name} {finals[name]}")
print(f"steps {steps} on every side, {runs} paired runs; final states agree to 1e-9: x = {ref}")
for name, r in rates.items():
    print(f"  {name:9s} median {statistics.median(r):.4e} steps/s  (range {min(r):.4e} .. {max(r):.4e})")
for peer_name in ("filterpy", "numpy"):
    ratios = [a / b for a, b in zip(rates["armyant"], rates[peer_name])]
    print(f"ratio armyant/{peer_name}: median {statistics.median(ratios):.0f}x  (range {min(ratios):.0f}x .. {max(ratios):.0f}x over {runs} pairs)")
PY
