"""The heartbeat's RK4 against scipy's solve_ivp at equal accuracy (issue
20): the problem of shared/baselines/bench_vdp.py (N coupled van der Pol
oscillators, K = 0.5, t in [0, 100]). A reference x(T) comes from scipy's
DOP853 at rtol 1e-12; scipy's RK45 at the baseline's tolerances (rtol 1e-6,
atol 1e-9) sets the accuracy to match, max_i |x_i(T) - ref_i|; armyant's
RK4 runs at a ladder of step sizes and the largest step whose error is at
most scipy's is timed against it. The script fails unless that step really
meets the accuracy (outputs compared against the same reference).

    bench/heartbeat_accuracy.sh [N ...]
"""

import json
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

MU, K, T_END = 1.0, 0.5, 100.0
DTS = [0.1, 0.08, 0.05, 0.04, 0.025, 0.02, 0.0125, 0.01, 0.005]


def problem(n):
    i = np.arange(n, dtype=float)
    w2 = 1.2 + 0.2 * ((i * 0.6180339887498949) % 1.0)
    return w2, 2.0 * np.sin(i + 1.0), np.cos(2.0 * i + 1.0), K / (n - 1)


def solve(n, method, rtol, atol):
    w2, x0, v0, c = problem(n)

    def f(t, y):
        x, v = y[:n], y[n:]
        return np.concatenate((v, MU * (1.0 - x * x) * v - w2 * x + c * (x.sum() - x)))

    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, T_END), np.concatenate((x0, v0)), method=method, rtol=rtol, atol=atol)
    return time.perf_counter() - t0, sol.y[:n, -1]


def main():
    binary = sys.argv[1]
    ns = [int(a) for a in sys.argv[2:]] or [3, 100, 1000, 10000]
    for n in ns:
        _, ref = solve(n, "DOP853", 1e-12, 1e-14)
        walls = []
        for _ in range(3):
            wall, x = solve(n, "RK45", 1e-6, 1e-9)
            walls.append(wall)
        scipy_err = float(np.max(np.abs(x - ref)))
        out = subprocess.run([binary, str(n), "3", *map(str, DTS)], check=True, capture_output=True, text=True)
        rows = [json.loads(line) for line in out.stdout.splitlines()]
        ok = [r for r in rows if float(np.max(np.abs(np.array(r["x"]) - ref))) <= scipy_err]
        if not ok:
            sys.exit(f"N={n}: no RK4 step in {DTS} reaches scipy RK45's error {scipy_err:.3e}")
        best = max(ok, key=lambda r: r["dt"])
        err = float(np.max(np.abs(np.array(best["x"]) - ref)))
        assert err <= scipy_err  # equal accuracy, checked against the same reference
        print(json.dumps({"N": n, "scipy_rk45_error": scipy_err, "scipy_rk45_wall_s": min(walls),
                          "armyant_dt": best["dt"], "armyant_error": err, "armyant_wall_s": best["wall"],
                          "ratio": round(min(walls) / best["wall"], 1)}), flush=True)


if __name__ == "__main__":
    main()
