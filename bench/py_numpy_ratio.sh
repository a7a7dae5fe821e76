#!/usr/bin/env bash
# The native animat vector env against a pure-numpy animat
# (bench/py_numpy_animat.py), with the release build of the `armyant`
# Python package installed into .venv-bench/ (gitignored), one thread. The
# script fails unless both sides end in the same poses with the same
# rewards and sensor bits.
#
# Usage: bench/py_numpy_ratio.sh [ENV_STEPS]   (default 2e5 per measurement; numpy at N = 1 runs ~1,000 steps a second)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
. "$repo/bench/peer_venv.sh"
ensure_bench_wheel "$repo"
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 .venv-bench/bin/python bench/py_numpy_animat.py "${1:-2e5}"
