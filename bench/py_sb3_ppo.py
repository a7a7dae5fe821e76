"""Stable-Baselines3 PPO on the animat (issue 16's figure): PPO for
TIMESTEPS steps on armyant's SB3 VecEnv with ``torch.set_num_threads(1)``,
then the goal rate and mean payoff of the trained (deterministic) policy and
of the random policy over the same 50 fixed seeds, and the share of the
training's wall time spent inside the environment. Also runs SB3's own
``check_env`` on every single-agent armyant env (skipped in CI, which has
no torch).

    bench/py_torch_peers.sh sb3 [TIMESTEPS] [NUM_ENVS]
"""

import sys
import time

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.env_checker import check_env

import armyant
from armyant.sb3 import evaluate_policy, make_sb3_vec_env

torch.set_num_threads(1)
steps = int(float(sys.argv[1])) if len(sys.argv) > 1 else 100_000
num_envs = int(sys.argv[2]) if len(sys.argv) > 2 else 8

for name, make in (
    ("Animat", lambda: armyant.AnimatEnv()),
    ("AnimatLab", lambda: armyant.AnimatEnv(scenario="animat-lab")),
    ("CartPole", lambda: armyant.CartPoleEnv()),
    ("CartPoleContinuous", lambda: armyant.CartPoleEnv(continuous=True)),
    ("Labmate", lambda: armyant.LabmateEnv()),
    ("Docking", lambda: armyant.DockingEnv()),
    ("Cave", lambda: armyant.CaveEnv()),
    ("CourseCalvin", lambda: armyant.CourseEnv()),
    ("CourseBob", lambda: armyant.CourseEnv(scenario="course-bob")),
):
    check_env(make(), warn=False)
    print(f"sb3 check_env {name}: ok")

venv = make_sb3_vec_env(num_envs, seed=0)
env_time = [0.0, 0]
inner_step, inner_reset = venv.step_wait, venv.reset


def timed_step():
    t = time.perf_counter()
    out = inner_step()
    env_time[0] += time.perf_counter() - t
    env_time[1] += num_envs
    return out


def timed_reset():
    t = time.perf_counter()
    out = inner_reset()
    env_time[0] += time.perf_counter() - t
    return out


venv.step_wait, venv.reset = timed_step, timed_reset
model = PPO("MlpPolicy", venv, seed=0, verbose=0)
t0 = time.perf_counter()
model.learn(total_timesteps=steps)
wall = time.perf_counter() - t0
assert env_time[1] >= steps, (env_time[1], steps)  # the env did every step PPO asked for


rng = np.random.default_rng(0)
ppo = evaluate_policy(lambda o: int(model.predict(o, deterministic=True)[0]))
rnd = evaluate_policy(lambda o: int(rng.integers(4)))
print(f"PPO {env_time[1]} env-steps ({num_envs} worlds) in {wall:.1f} s wall; "
      f"environment {env_time[0]:.2f} s = {100 * env_time[0] / wall:.2f} % of it")
print("policy | goal rate (50 seeds) | mean payoff")
print(f"PPO    | {ppo[0]:.2f} | {ppo[1]:.1f}")
print(f"random | {rnd[0]:.2f} | {rnd[1]:.1f}")
