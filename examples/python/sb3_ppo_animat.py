"""Stable-Baselines3 PPO on the animat through armyant's SB3 VecEnv
(same-step autoreset), then the goal rate of the trained and the random
policy over 50 fixed seeds.

    pip install stable-baselines3      # brings torch; not part of armyant's CI
    python examples/python/sb3_ppo_animat.py [TIMESTEPS]
"""

import sys
import time

import numpy as np
import torch
from stable_baselines3 import PPO

from armyant.sb3 import evaluate_policy, make_sb3_vec_env

torch.set_num_threads(1)
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
venv = make_sb3_vec_env(8, seed=0)
model = PPO("MlpPolicy", venv, seed=0, verbose=0)
t0 = time.perf_counter()
model.learn(total_timesteps=steps)
print(f"PPO {steps} steps in {time.perf_counter() - t0:.1f} s")


rng = np.random.default_rng(0)
print("PPO    goal rate %.2f, mean payoff %.1f" % evaluate_policy(lambda o: int(model.predict(o, deterministic=True)[0])))
print("random goal rate %.2f, mean payoff %.1f" % evaluate_policy(lambda o: int(rng.integers(4))))
