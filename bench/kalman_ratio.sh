#!/usr/bin/env bash
# Side-by-side: armyant-tracking's ConstantVelocity Kalman filter vs
# shared/baselines/bench_kf.py (filterpy's KalmanFilter and a hand numpy
# loop): the same 4-state model, Q, R, P0 and deterministic measurements,
# predict + update per step, best of 3, single-threaded. Prints both rates,
# both final states (they should agree) and the ratio.
#
# Usage: bench/kalman_ratio.sh [STEPS]   (default 100000, the baseline's)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
shared="$repo/../shared"
steps="${1:-100000}"

cd "$repo"
cargo build --release -q -p armyant-tracking --example kf_bench
bin="$repo/target/release/examples/kf_bench"

. "$repo/bench/peer_venv.sh"
ensure_peer_venv "$repo" 'import numpy, filterpy' numpy filterpy

# bench_kf.py writes bench_kf_py.json into the working directory: run it in a
# scratch folder.
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
py_out="$(cd "$tmp" && OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 "$repo/.venv/bin/python" "$shared/baselines/bench_kf.py")"
rs_out="$("$bin" "$steps")"
echo "$py_out"
echo "$rs_out"

rate() { grep -E "^$1 " | grep -oE '[0-9.]+e[+-]?[0-9]+ steps/s' | cut -d' ' -f1; }
fp="$(rate filterpy_KalmanFilter <<<"$py_out")"
np="$(rate numpy_hand_KF <<<"$py_out")"
rs="$(rate armyant_ConstantVelocity <<<"$rs_out")"
awk -v a="$rs" -v b="$fp" -v c="$np" 'BEGIN {
  printf "ratio armyant/filterpy = %.0fx   armyant/numpy-hand = %.0fx\n", a / b, a / c }'
