"""armyant.XCSClassifier on the 11-multiplexer, and xcsf beside it when it
is installed (`pip install xcsf`), with the same parameters.

    python examples/python/xcs_multiplexer.py
"""

import itertools
import time

import numpy as np

import armyant

K = 3
BITS = K + 2**K
X = np.array(list(itertools.product([0, 1], repeat=BITS)), dtype=np.uint8)
y = X[np.arange(len(X)), K + X[:, :K] @ (1 << np.arange(K - 1, -1, -1))]

clf = armyant.XCSClassifier(n_iter=0, n=800, p_hash=0.33, crossover="uniform", error_reduction=0.25, random_state=1)
clf.fit(X, y)
clf.set_params(n_iter=1000)
t0 = time.process_time()
for block in range(1, 61):
    clf.partial_fit(X, y)
    acc = clf.score(X, y)
    if acc == 1.0:
        break
cpu = time.process_time() - t0
print(f"armyant XCS: {block * 1000} explore problems, accuracy {acc:.3f} on all {len(X)} inputs, "
      f"{block * 1000 / cpu:,.0f} problems/CPU-s (with scoring), {len(clf.population_)} macro-classifiers")

try:
    import xcsf
except ImportError:
    print("xcsf is not installed: pip install xcsf")
else:
    xcs = xcsf.XCS(
        x_dim=BITS, y_dim=1, n_actions=2, omp_num_threads=1, random_state=1, pop_init=False,
        pop_size=800, max_trials=1, perf_trials=1000, loss_func="mae", alpha=0.1, beta=0.2,
        delta=0.1, e0=0.01, nu=5, init_error=0, init_fitness=0.01, theta_del=20, theta_sub=20,
        set_subsumption=True, m_probation=2_000_000_000, compaction=False, stateful=True,
        p_explore=1.0,
        ea={"select_type": "roulette", "theta_ea": 25, "lambda": 2, "p_crossover": 0.8,
            "err_reduc": 0.25, "fit_reduc": 0.1, "subsumption": True, "pred_reset": False},
        action={"type": "integer"},
        condition={"type": "ternary", "args": {"p_dontcare": 0.33, "bits": 1}},
        prediction={"type": "constant"},
    )
    rng = np.random.default_rng(1)
    Xf = X.astype(np.float64)
    t0 = time.process_time()
    for block in range(1, 61):
        rows = rng.integers(0, len(X), size=1000)
        acts = rng.integers(0, 2, size=1000)
        for i, a in zip(rows, acts):
            xcs.fit(Xf[i], int(a), float(a == y[i]))
        pa = xcs.predict(Xf)
        acc = float((pa.argmax(axis=1) == y).mean())
        if acc == 1.0:
            break
    cpu = time.process_time() - t0
    print(f"xcsf:        {block * 1000} explore problems, accuracy {acc:.3f}, {block * 1000 / cpu:,.0f} problems/CPU-s")
