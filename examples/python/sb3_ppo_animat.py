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

import armyant
from armyant.sb3 import make_sb3_vec_env

torch.set_num_threads(1)
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
venv = make_sb3_vec_env(8, seed=0)
model = PPO("MlpPolicy", venv, seed=0, verbose=0)
t0 = time.perf_counter()
model.learn(total_timesteps=steps)
print(f"PPO {steps} steps in {time.perf_counter() - t0:.1f} s")


def evaluate(policy):
    env = armyant.make("animat")
    goals, payoff = 0, 0.0
    for seed in range(50):
        obs, _ = env.reset(seed=seed)
        done = False
        while not done:
            obs, r, te, tr, info = env.step(policy(obs))
            payoff += r
            done = te or tr
        goals += info["reached_goal"]
    return goals / 50, payoff / 50


rng = np.random.default_rng(0)
print("PPO    goal rate %.2f, mean payoff %.1f" % evaluate(lambda o: int(model.predict(o, deterministic=True)[0])))
print("random goal rate %.2f, mean payoff %.1f" % evaluate(lambda o: int(rng.integers(4))))
