#!/usr/bin/env bash
# Side-by-side: armyant-sim's anchors scene vs the numpy baseline
# (shared/baselines/numpy_diffdrive.py), same scene, same N and STEPS, both
# single-threaded, rates in agent-steps per CPU-second.
#
# Usage: bench/diffdrive_ratio.sh [STEPS_N100] [STEPS_N10000]
set -euo pipefail
repo="$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
shared="$repo/../shared"
steps_small="${1:-2000}"
steps_large="${2:-100}"

cd "$repo"
cargo build --release -q -p armyant-sim --example anchors_scene
bin="$repo/target/release/examples/anchors_scene"

. "$repo/bench/peer_venv.sh"
ensure_peer_venv "$repo" 'import numpy' numpy

rate() { grep -oE 'per CPU-second [0-9,]+' | grep -oE '[0-9,]+$' | tr -d ,; }
checksum() { grep -E '^checksum t=0:' | sed 's/^checksum t=0: //'; }

for spec in "100 $steps_small" "10000 $steps_large"; do
  set -- $spec
  n="$1"; steps="$2"
  py_out="$(OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 .venv/bin/python "$shared/baselines/numpy_diffdrive.py" "$n" "$steps")"
  rs_out="$("$bin" "$n" "$steps")"
  py_rate="$(rate <<<"$py_out")"; rs_rate="$(rate <<<"$rs_out")"
  py_sum="$(checksum <<<"$py_out")"; rs_sum="$(checksum <<<"$rs_out")"
  echo "N=$n steps=$steps"
  echo "  numpy   : $py_rate agent-steps/CPU-s   checksum $py_sum"
  echo "  armyant : $rs_rate agent-steps/CPU-s   checksum $rs_sum"
  if [ "$py_sum" = "$rs_sum" ]; then echo "  checksums match"; else echo "  CHECKSUMS DIFFER"; fi
  awk -v a="$rs_rate" -v b="$py_rate" 'BEGIN { printf "  ratio armyant/numpy = %.1fx\n", a / b }'
done
