"""armyant.XCSClassifier against xcsf from Python on the k-bit multiplexer,
identical parameters (those of bench/xcsf_ratio.sh: beta 0.2, alpha 0.1,
epsilon_0 0.01, nu 5, theta_GA 25, chi 0.8 uniform crossover, theta_del 20,
delta 0.1, theta_sub 20, both subsumptions, offspring fitness x0.1 and
error x0.25, roulette; N and P# by task).

Protocol, the same on both sides: blocks of 1000 explore problems (random
inputs, random action, reward 1 if right else 0), then 1000 fresh random
inputs classified greedily; "problems to 100 %" is the first block after
which all 1000 are right. Throughput: explore problems per CPU-second of
the training calls only (process CPU time).

    python bench/py_xcs_ratio.py [SEEDS] [BITS...]      (default 3 seeds, 11 20)
Needs `pip install xcsf scikit-learn` beside armyant (release build: `pip install ./crates/armyant-py`).
"""

import json
import sys
import time

import numpy as np
import xcsf

import armyant

TASKS = {6: (400, 0.33, 20_000), 11: (800, 0.33, 60_000), 20: (2000, 0.6, 150_000)}


def mux(X, k):
    addr = np.zeros(len(X), dtype=np.int64)
    for i in range(k):
        addr = addr * 2 + X[:, i]
    return X[np.arange(len(X)), k + addr].astype(np.int64)


def k_of(bits):
    k = 1
    while k + 2**k < bits:
        k += 1
    assert k + 2**k == bits
    return k


def run_armyant(bits, n, ph, cap, seed):
    k = k_of(bits)
    rng = np.random.default_rng(seed)
    clf = armyant.XCSClassifier(n_iter=0, n=n, p_hash=ph, crossover="uniform", error_reduction=0.25,
                                random_state=seed)
    first = None
    cpu = 0.0
    done = 0
    while done < cap:
        Xe = rng.integers(0, 2, size=(1000, bits)).astype(np.uint8)
        ye = mux(Xe, k)
        clf.set_params(n_iter=1000)
        c0 = time.process_time()
        if done == 0:
            clf.fit(Xe, ye)  # 2 classes present in any 1000 random rows
        else:
            clf.partial_fit(Xe, ye)
        cpu += time.process_time() - c0
        done += 1000
        Xt = rng.integers(0, 2, size=(1000, bits)).astype(np.uint8)
        if first is None and (clf.predict(Xt) == mux(Xt, k)).all():
            first = done
            break
    return {"side": "armyant", "bits": bits, "seed": seed, "problems": done, "to_100": first,
            "per_cpu_s": done / cpu}


def run_xcsf(bits, n, ph, cap, seed):
    k = k_of(bits)
    rng = np.random.default_rng(seed)
    xcs = xcsf.XCS(
        x_dim=bits, y_dim=1, n_actions=2, omp_num_threads=1, random_state=seed, pop_init=False,
        pop_size=n, max_trials=1, perf_trials=1000, loss_func="mae", alpha=0.1, beta=0.2,
        delta=0.1, e0=0.01, nu=5, init_error=0, init_fitness=0.01, theta_del=20, theta_sub=20,
        set_subsumption=True, m_probation=2_000_000_000, compaction=False, stateful=True,
        gamma=0.95, teletransportation=50, p_explore=1.0,
        ea={"select_type": "roulette", "select_size": 0.4, "theta_ea": 25, "lambda": 2,
            "p_crossover": 0.8, "err_reduc": 0.25, "fit_reduc": 0.1, "subsumption": True,
            "pred_reset": False},
        action={"type": "integer"},
        condition={"type": "ternary", "args": {"p_dontcare": ph, "bits": 1}},
        prediction={"type": "constant"},
    )
    first = None
    cpu = 0.0
    done = 0
    while done < cap:
        Xe = rng.integers(0, 2, size=(1000, bits))
        ye = mux(Xe, k)
        ae = rng.integers(0, 2, size=1000)
        Xf = Xe.astype(np.float64)
        c0 = time.process_time()
        for i in range(1000):
            xcs.fit(Xf[i], int(ae[i]), float(ae[i] == ye[i]))
        cpu += time.process_time() - c0
        done += 1000
        Xt = rng.integers(0, 2, size=(1000, bits))
        pa = xcs.predict(Xt.astype(np.float64))
        if first is None and (pa.argmax(axis=1) == mux(Xt, k)).all():
            first = done
            break
    return {"side": "xcsf", "bits": bits, "seed": seed, "problems": done, "to_100": first,
            "per_cpu_s": done / cpu}


def main():
    seeds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    tasks = [int(b) for b in sys.argv[2:]] or [11, 20]
    for bits in tasks:
        n, ph, cap = TASKS[bits]
        res = {"armyant": [], "xcsf": []}
        for seed in range(1, seeds + 1):
            for side, fn in (("armyant", run_armyant), ("xcsf", run_xcsf)):
                r = fn(bits, n, ph, cap, seed)
                res[side].append(r)
                print(json.dumps(r), flush=True)
        a = np.median([r["per_cpu_s"] for r in res["armyant"]])
        x = np.median([r["per_cpu_s"] for r in res["xcsf"]])
        to = {s: sorted(r["to_100"] if r["to_100"] else float("inf") for r in res[s]) for s in res}
        print(f"{bits}-mux: armyant {a:,.0f} vs xcsf {x:,.0f} explore problems/CPU-s, ratio {a / x:.1f}x; "
              f"problems to 100 %: armyant median {np.median(to['armyant'])}, xcsf median {np.median(to['xcsf'])}",
              flush=True)


if __name__ == "__main__":
    main()
