#!/usr/bin/env bash
# Side-by-side: one learning step of the DCS actor-critic (armyant-dcs) vs a
# numpy DCS actor-critic step written the same way (bmu + second by a
# vectorised distance, CHL with bmu-row decay, Kohonen step on the
# neighbourhood, normalised RBF output, TD error, REINFORCE updates), both
# with 100 units and 8-D input, single-threaded. Issue 8 goal: ≤ 5 µs per
# step in Rust.
#
# Equal work (issue 20): both sides start from the same 100 centres and step
# on the same 1024 inputs (the Rust example dumps them); before timing, the
# numpy side must find the same bmu and second unit for every input on the
# starting net, and after the run both report the mean neighbourhood size
# (units touched per step). The script fails if any bmu/second differs, if
# a side did not do the steps it was asked, or if the mean neighbourhoods
# differ by more than a factor 1.5.
#
# Usage: bench/dcs_ratio.sh [STEPS]
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
steps="${1:-200000}"
cd "$repo"
cargo build --release -q -p armyant-dcs --example dcs_steps
. "$repo/bench/peer_venv.sh"
ensure_peer_venv "$repo" 'import numpy' numpy

dump="$(mktemp)"
trap 'rm -f "$dump"' EXIT
rs_out="$(target/release/examples/dcs_steps "$steps" "$dump")"
py_steps=$((steps / 10))
py_out="$(OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 .venv/bin/python - "$py_steps" "$dump" <<'PY'
import sys, time
import numpy as np
steps = int(sys.argv[1])
rows = [l.split() for l in open(sys.argv[2])]
C = np.array([[float(v) for v in r[1:]] for r in rows if r[0] == "c"])
X = np.array([[float(v) for v in r[3:]] for r in rows if r[0] == "x"])
want = np.array([[int(r[1]), int(r[2])] for r in rows if r[0] == "x"])
rng = np.random.default_rng(1)
n, d, k = 100, 8, 2
assert C.shape == (n, d) and X.shape == (1024, d), (C.shape, X.shape)
for x, (wb, ws) in zip(X, want):
    dist = ((C - x) ** 2).sum(axis=1)
    o = np.argsort(dist, kind="stable")
    if (o[0], o[1]) != (wb, ws):
        print(f"MISMATCH bmu/second numpy {o[0]},{o[1]} armyant {wb},{ws}")
        sys.exit(1)
print("bmu/second agree on all 1024 inputs")
V = np.zeros(n); MU = np.tile([0.3, 0.0], (n, 1)); SG = np.full((n, k), 0.2)
tau = np.zeros(n)
links = [dict() for _ in range(n)]    # bmu-row connection strengths
gamma, beta, a_mu, a_sg, smin, smax = 0.95, 0.5, 0.5, 0.05, 0.05, 1.0
prev = None
t = time.perf_counter()
for s in range(steps):
    x = X[s % 1024]
    dist = ((C - x) ** 2).sum(axis=1)
    b, sec = np.argpartition(dist, 1)[:2]
    if dist[sec] < dist[b]: b, sec = sec, b
    nb = [b] + list(links[b].keys())
    h = np.exp(-(dist[nb] - dist[b]) / (2 * 0.3 ** 2)); a = h / h.sum()
    v = a @ V[nb]; mu = a @ MU[nb]; sg = a @ SG[nb]
    if prev is not None:
        px, pnb, pa, pu, pmu, psg, pv, pb, ps = prev
        td = 0.01 + gamma * v - pv
        V[pnb] += beta * td * pa
        MU[pnb] += a_mu * td * np.outer(pa, pu - pmu)
        SG[pnb] = np.clip(SG[pnb] + a_sg * td * np.outer(pa, ((pu - pmu) ** 2 - psg ** 2) / psg), smin, smax)
        row = links[pb]
        for j in list(row):
            if j != ps:
                row[j] *= 0.9
                if row[j] < 0.01: del row[j]
        row[ps] = 1.0; links[ps][pb] = 1.0
        C[pb] += 0.05 * (px - C[pb])
        for j in row: C[j] += 0.005 * (px - C[j])
        tau *= 0.995; tau[pb] += td * td
    u = mu + sg * rng.standard_normal(k)
    prev = (x, nb, a, u, mu, sg, v, b, sec)
    done = s + 1
el = time.perf_counter() - t
hood = 0
for x in X:
    dist = ((C - x) ** 2).sum(axis=1)
    hood += 1 + len(links[int(np.argmin(dist))])
print(f"steps {done}")
print(f"mean neighbourhood {hood / len(X):.3f}")
print(f"us per step {1e6 * el / steps:.3f}")
PY
)"
fail() { echo "FAIL (unequal work): $*" >&2; exit 1; }
echo "$py_out" | grep -q '^bmu/second agree' || fail "numpy did not reproduce the bmu/second of every input"
rs_done="$(grep -oE 'steps [0-9]+ seconds' <<<"$rs_out" | grep -oE '[0-9]+')"
py_done="$(grep -oE '^steps [0-9]+' <<<"$py_out" | grep -oE '[0-9]+')"
[ "$rs_done" = "$steps" ] || fail "armyant did $rs_done steps, asked $steps"
[ "$py_done" = "$py_steps" ] || fail "numpy did $py_done steps, asked $py_steps"
rs_hood="$(grep -oE 'mean neighbourhood [0-9.]+' <<<"$rs_out" | grep -oE '[0-9.]+$')"
py_hood="$(grep -oE 'mean neighbourhood [0-9.]+' <<<"$py_out" | grep -oE '[0-9.]+$')"
awk -v a="$rs_hood" -v b="$py_hood" 'BEGIN { r = a / b; exit !(r <= 1.5 && r >= 1 / 1.5) }' \
  || fail "mean neighbourhood armyant $rs_hood vs numpy $py_hood (more than 1.5x apart)"
echo "$py_out" | grep -v '^us per step'
rs_us="$(grep -oE 'us per step [0-9.]+' <<<"$rs_out" | grep -oE '[0-9.]+$')"
py_us="$(grep -oE 'us per step [0-9.]+' <<<"$py_out" | grep -oE '[0-9.]+$')"
echo "$rs_out"
echo "armyant-dcs : $rs_us us per learning step (100 units, 8-D)"
echo "numpy DCS   : $py_us us per learning step ($py_steps steps)"
awk -v a="$rs_us" -v b="$py_us" 'BEGIN { printf "ratio numpy/armyant = %.1fx faster in Rust; goal <= 5 us: %s\n", b / a, (a <= 5 ? "met" : "NOT met") }'
