#!/usr/bin/env bash
# The native vector env vs gymnasium's SyncVectorEnv (bench/py_vector_env.py)
# with the release build of the `armyant` Python package, installed into
# .venv-bench/ (gitignored), one thread.
#
# Usage: bench/py_vector_ratio.sh [ENV_STEPS]   (default 2e6 per measurement)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
. "$repo/bench/peer_venv.sh"
ensure_bench_wheel "$repo"
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 .venv-bench/bin/python bench/py_vector_env.py "${1:-2e6}"
