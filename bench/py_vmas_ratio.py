"""armyant's native animat vector env against VMAS (torch, CPU) on VMAS's
closest task, ``navigation`` (agents with a lidar), side by side in one run:
agent-steps per CPU-second at the same number of worlds and agents, random
actions, one thread each.

Equal work, checked: both sides step the same number of agents the same
number of times (the counts are compared before a ratio is printed), and
each agent casts the same number of range rays a step — VMAS's lidar gets
``n_lidar_rays = 14``, the animat's two obstacle sectors cast 7 rays each.
What differs, and favours VMAS: its navigation lidar sees only other
agents, so with one agent per world its rays meet nothing, while the
animat's meet the map's walls. With A agents per world, armyant runs
N·A single-agent worlds (the animat's agents do not sense each other).

    bench/py_torch_peers.sh vmas [AGENT_STEPS]
"""

import json
import sys
import time

import numpy as np
import torch
import vmas

from armyant.vector import AnimatVectorEnv

torch.set_num_threads(1)
RAYS = 14


def vmas_rate(n, agents, steps):
    env = vmas.make_env("navigation", num_envs=n, device="cpu", continuous_actions=True, seed=0,
                        n_agents=agents, n_lidar_rays=RAYS)
    env.reset()
    g = torch.Generator().manual_seed(0)
    acts = [torch.rand((steps, n, 2), generator=g) * 2 - 1 for _ in range(agents)]
    done = 0
    t0 = time.process_time()
    for t in range(steps):
        env.step([a[t] for a in acts])
        done += n * agents
    return done, done / (time.process_time() - t0)


def armyant_rate(worlds, steps):
    env = AnimatVectorEnv(num_envs=worlds, copy=False)
    env.reset(seed=0)
    actions = np.random.default_rng(0).integers(0, 4, size=(steps, worlds))
    done = 0
    t0 = time.process_time()
    for t in range(steps):
        env.step(actions[t])
        done += worlds
    return done, done / (time.process_time() - t0)


def main():
    budget = float(sys.argv[1]) if len(sys.argv) > 1 else 2e6
    for n, agents in ((1, 1), (64, 1), (1024, 1), (64, 4), (1024, 4)):
        steps_v = max(int(budget / 20 / (n * agents)), 20)
        count_v, v = vmas_rate(n, agents, steps_v)
        count_a, a = armyant_rate(n * agents, steps_v)
        if count_v != count_a:
            sys.exit(f"unequal work: VMAS stepped {count_v} agent-steps, armyant {count_a}")
        print(json.dumps({"worlds": n, "agents": agents, "agent_steps": count_a, "rays_per_agent_step": RAYS,
                          "vmas_agent_steps_per_cpu_s": round(v), "armyant_agent_steps_per_cpu_s": round(a),
                          "ratio": round(a / v, 1)}), flush=True)


if __name__ == "__main__":
    main()
