"""Env-steps per second of armyant's native vector env against
gymnasium.vector.SyncVectorEnv over the single armyant env, animat, random
actions from numpy, N = 1, 64, 1024, one thread.

Needs the release build of the package: `bench/py_vector_ratio.sh` makes it.
Prints one JSON line per N and the ratios.

Equal work (issue 20): before timing each N, both envs are reset with the
same seed and stepped on the same actions, and every observation, reward,
termination and truncation must agree step for step; the timed loops count
the env-steps each side returned. Any difference exits 1.
"""

import json
import sys
import time

import numpy as np
from gymnasium.vector import SyncVectorEnv

import armyant
from armyant.vector import AnimatVectorEnv


def same_work(native, sync, n, steps, seed=0):
    """Steps both envs on the same seed and actions; exits 1 at the first
    differing output. Returns the number of env-steps compared."""
    rng = np.random.default_rng(seed + 1)
    actions = rng.integers(0, 4, size=(steps, n))
    a, _ = native.reset(seed=seed)
    b, _ = sync.reset(seed=seed)
    if not np.array_equal(np.asarray(a), np.asarray(b)):
        sys.exit(f"FAIL (unequal work) N={n}: reset observations differ")
    for t in range(steps):
        ra = native.step(actions[t])
        rb = sync.step(actions[t])
        for name, x, y in zip(("obs", "reward", "terminated", "truncated"), ra[:4], rb[:4]):
            if not np.array_equal(np.asarray(x), np.asarray(y)):
                sys.exit(f"FAIL (unequal work) N={n}: {name} differs at step {t}")
    return n * steps


def rate(env, n, steps, seed=0):
    rng = np.random.default_rng(seed)
    actions = rng.integers(0, 4, size=(steps, n))
    env.reset(seed=seed)
    t0 = time.process_time()
    done = 0
    for t in range(steps):
        done += len(env.step(actions[t])[1])
    dt = time.process_time() - t0
    if done != n * steps:
        sys.exit(f"FAIL (unequal work) N={n}: {done} env-steps returned, {n * steps} asked")
    return done / dt


def main():
    budget = float(sys.argv[1]) if len(sys.argv) > 1 else 2e6  # env-steps per measurement
    rows = []
    for n in (1, 64, 1024):
        steps = max(int(budget / n), 50)
        sync_steps = max(steps // 50, 20)
        native_env = AnimatVectorEnv(num_envs=n, copy=True)
        sync_env = SyncVectorEnv([lambda: armyant.make("animat") for _ in range(n)], copy=True)
        checked = same_work(native_env, sync_env, n, sync_steps)
        native = rate(AnimatVectorEnv(num_envs=n, copy=False), n, steps)
        sync = rate(SyncVectorEnv([lambda: armyant.make("animat") for _ in range(n)], copy=False), n, sync_steps)
        row = {"N": n, "env_steps_compared_equal": checked, "native_steps_per_cpu_s": round(native), "sync_steps_per_cpu_s": round(sync),
               "ratio": round(native / sync, 1)}
        rows.append(row)
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
