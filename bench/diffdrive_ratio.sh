#!/usr/bin/env bash
# Side-by-side: armyant-sim's anchors scene vs the numpy baseline
# (shared/baselines/numpy_diffdrive.py), same scene, same N and STEPS, both
# single-threaded, rates in agent-steps per CPU-second.
#
# The timed pairs do provably the same work: both sides take their wheel
# speeds and sonar noise from the same splitmix64 draws and step with the
# baseline's heading-first Euler update (`anchors_scene --shared-inputs`
# against bench/diffdrive_inputs.py, which runs the baseline's own code with
# only its two random draws replaced). Each pair's end-of-run checksum (steps,
# rejected moves, Σx, Σy, Σcos θ, Σsin θ, Σ last readings) must agree, or the
# script fails. The unmodified baseline and armyant's native mode (its own
# random stream, the exact arc step) are timed once more for reference.
#
# Usage: bench/diffdrive_ratio.sh [STEPS_N100] [STEPS_N10000] [PAIRS]
set -euo pipefail
repo="$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
shared="$repo/../shared"
steps_small="${1:-2000}"
steps_large="${2:-100}"
pairs="${3:-5}"

cd "$repo"
cargo build --release -q -p armyant-sim --example anchors_scene
bin="$repo/target/release/examples/anchors_scene"

. "$repo/bench/peer_venv.sh"
ensure_peer_venv "$repo" 'import numpy' numpy
py() { OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 .venv/bin/python "$@"; }

rate() { grep -oE 'per CPU-second [0-9,]+' | grep -oE '[0-9,]+$' | tr -d ,; }
end_sum() { grep -E '^checksum end:' | sed 's/^checksum end: //'; }
t0_sum() { grep -E '^checksum t=0:' | sed 's/^checksum t=0: //; s/ r0=.*//'; }

for spec in "100 $steps_small" "10000 $steps_large"; do
  set -- $spec
  n="$1"; steps="$2"
  echo "N=$n steps=$steps, $pairs paired runs on shared inputs"
  ratios=()
  for k in $(seq "$pairs"); do
    py_out="$(py bench/diffdrive_inputs.py "$shared/baselines" "$n" "$steps")"
    rs_out="$("$bin" "$n" "$steps" 0 --shared-inputs)"
    py_end="$(end_sum <<<"$py_out")"; rs_end="$(end_sum <<<"$rs_out")"
    if [ -z "$py_end" ] || [ -z "$rs_end" ]; then
      echo "  FAILED: a side printed no end checksum" >&2; exit 1
    fi
    # Same step and rejection counts exactly; sums to 1e-9 relative (the two
    # libm's sin/cos/log may differ in the last bit).
    if ! py - "$py_end" "$rs_end" <<'PY'
import sys
a, b = (dict(f.split("=") for f in s.split()) for s in sys.argv[1:3])
ok = a.keys() == b.keys() and all(
    a[k] == b[k] if k in ("steps", "rejected")
    else abs(float(a[k]) - float(b[k])) <= 1e-9 * max(1.0, abs(float(a[k])))
    for k in a)
sys.exit(0 if ok else 1)
PY
    then
      echo "  END CHECKSUMS DIFFER: numpy [$py_end] armyant [$rs_end]" >&2; exit 1
    fi
    if [ "$(t0_sum <<<"$py_out")" != "$(t0_sum <<<"$rs_out")" ]; then
      echo "  t=0 CHECKSUMS DIFFER" >&2; exit 1
    fi
    py_rate="$(rate <<<"$py_out")"; rs_rate="$(rate <<<"$rs_out")"
    r="$(awk -v a="$rs_rate" -v b="$py_rate" 'BEGIN { printf "%.2f", a / b }')"
    ratios+=("$r")
    echo "  pair $k: numpy $py_rate, armyant $rs_rate agent-steps/CPU-s, ratio ${r}x; end checksum equal: $rs_end"
  done
  sorted="$(printf '%s\n' "${ratios[@]}" | sort -g)"
  median="$(awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }' <<<"$sorted")"
  echo "  ratio armyant/numpy (same work) = ${median}x median, range $(head -1 <<<"$sorted")-$(tail -1 <<<"$sorted")x"
  peer="$(py "$shared/baselines/numpy_diffdrive.py" "$n" "$steps" | rate)"
  native="$("$bin" "$n" "$steps" | rate)"
  awk -v a="$native" -v b="$peer" 'BEGIN { printf "  reference, one run each: unmodified baseline %d, armyant native (own stream, arc step) %d agent-steps/CPU-s, %.1fx\n", b, a, a / b }'
done
