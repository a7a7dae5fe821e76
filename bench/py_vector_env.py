"""Env-steps per second of armyant's native vector env against
gymnasium.vector.SyncVectorEnv over the single armyant env, animat, random
actions from numpy, N = 1, 64, 1024, one thread.

Needs the release build of the package: `bench/py_vector_ratio.sh` makes it.
Prints one JSON line per N and the ratios.
"""

import json
import sys
import time

import numpy as np
from gymnasium.vector import SyncVectorEnv

import armyant
from armyant.vector import AnimatVectorEnv


def rate(env, n, steps, seed=0):
    rng = np.random.default_rng(seed)
    actions = rng.integers(0, 4, size=(steps, n))
    env.reset(seed=seed)
    t0 = time.process_time()
    for t in range(steps):
        env.step(actions[t])
    dt = time.process_time() - t0
    return n * steps / dt


def main():
    budget = float(sys.argv[1]) if len(sys.argv) > 1 else 2e6  # env-steps per measurement
    rows = []
    for n in (1, 64, 1024):
        steps = max(int(budget / n), 50)
        native = rate(AnimatVectorEnv(num_envs=n, copy=False), n, steps)
        sync_steps = max(steps // 50, 20)
        sync = rate(SyncVectorEnv([lambda: armyant.make("animat") for _ in range(n)], copy=False), n, sync_steps)
        row = {"N": n, "native_steps_per_cpu_s": round(native), "sync_steps_per_cpu_s": round(sync),
               "ratio": round(native / sync, 1)}
        rows.append(row)
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
