#!/usr/bin/env bash
# Side-by-side: armyant-heartbeat's fixed-step RK4 (mean-field full coupling)
# vs the numpy RK4 and scipy solve_ivp of shared/baselines/bench_vdp.py, same
# problem (N van der Pol oscillators, λ_ij = K/(N−1), K = 0.5, dt = 0.01,
# t ∈ [0, 100]), all single-threaded. Prints oscillator-steps per second, the
# final x0(T) of both RK4s (they integrate the same problem; the script fails
# unless they agree to 1e-6) and the ratio. Goal (issue 6): ≥ 1e8 oscillator-steps/s per core at N = 1e4.
#
# Usage: bench/heartbeat_ratio.sh
set -euo pipefail
repo="$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
shared="$repo/../shared"

cd "$repo"
cargo build --release -q -p armyant-heartbeat --example vdp_bench
bin="$repo/target/release/examples/vdp_bench"

. "$repo/bench/peer_venv.sh"
ensure_peer_venv "$repo" 'import numpy, scipy' numpy scipy

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
py_out="$(cd "$tmp" && OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 "$repo/.venv/bin/python" "$shared/baselines/bench_vdp.py")"
rs_out="$("$bin" 3 100 1000 10000 100000)"
echo "$py_out"
echo "$rs_out"
echo
field() { grep -oE "$1=[^ ]+" | head -1 | cut -d= -f2; }
for n in 3 100 1000 10000 100000; do
  rs_line="$(grep -E "N= *$n " <<<"$rs_out" || true)"
  rk_line="$(grep -E "^numpy_RK4 +N= *$n " <<<"$py_out" || true)"
  ivp_line="$(grep -E "^solve_ivp_RK45 +N= *$n " <<<"$py_out" || true)"
  rs_rate="$(field osc-steps/s <<<"$rs_line")"
  if [ -z "$rk_line" ]; then
    printf "N=%-6s armyant %s osc-steps/s (no Python run at this N)\n" "$n" "$rs_rate"
    continue
  fi
  rk_rate="$(field osc-steps/s <<<"$rk_line")"
  ivp_tu="$(field osc-tu/s <<<"$ivp_line")"
  rs_x="$(field 'x0\(T\)' <<<"$rs_line")"; rk_x="$(field 'x0\(T\)' <<<"$rk_line")"
  # Both RK4s integrate the same problem from the same start: their final
  # x0(T) must agree (the two sum the coupling in different orders).
  if ! awk -v xa="$rs_x" -v xb="$rk_x" 'BEGIN { d = xa - xb; if (d < 0) d = -d; exit !(xa != "" && xb != "" && d <= 1e-6 * (1 + (xb < 0 ? -xb : xb))) }'; then
    echo "N=$n: x0(T) DIFFERS (armyant '$rs_x', numpy '$rk_x'): not the same work" >&2
    exit 1
  fi
  awk -v n="$n" -v a="$rs_rate" -v b="$rk_rate" -v c="$ivp_tu" -v xa="$rs_x" -v xb="$rk_x" 'BEGIN {
    printf "N=%-6s armyant %.3e osc-steps/s | numpy RK4 %.3e -> ratio %.1fx | vs scipy RK45 (osc-time-units/s, armyant = rate*dt) %.1fx | x0(T) %s vs %s\n",
      n, a, b, a / b, (a * 0.01) / c, xa, xb }'
done
