#!/usr/bin/env bash
# The benches whose peers need torch (kept out of CI: torch brings ~5.8 GB):
# Stable-Baselines3 PPO on the animat (bench/py_sb3_ppo.py) and VMAS
# against the native vector env (bench/py_vmas_ratio.py). They run from
# .venv-torch/ (gitignored), made on first use with torch, SB3, VMAS and
# the release build of the `armyant` package.
#
# Usage: bench/py_torch_peers.sh sb3 [TIMESTEPS] [NUM_ENVS]
#        bench/py_torch_peers.sh vmas [AGENT_STEPS]
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
venv="${ARMYANT_TORCH_VENV:-.venv-torch}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import torch, stable_baselines3, vmas, maturin" 2>/dev/null; then
  "$venv/bin/pip" install -q --no-cache-dir torch stable-baselines3 vmas "gymnasium>=1.0" maturin
fi
PATH="$repo/$venv/bin:$PATH" "$venv/bin/pip" install -q --no-build-isolation --force-reinstall --no-deps ./crates/armyant-py
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
case "${1:-}" in
  sb3) shift; "$venv/bin/python" bench/py_sb3_ppo.py "$@" ;;
  vmas) shift; "$venv/bin/python" bench/py_vmas_ratio.py "$@" ;;
  *) echo "usage: $0 sb3 [TIMESTEPS] [NUM_ENVS] | vmas [AGENT_STEPS]" >&2; exit 2 ;;
esac
