"""The distributed LCS of dlcs-animat as a PettingZoo ParallelEnv: the
agents' own classifier systems act and share rules inside every step.

    python examples/python/dlcs_parallel.py [TRIALS]
"""

import sys

from armyant.pettingzoo import DlcsParallelEnv

trials = int(sys.argv[1]) if len(sys.argv) > 1 else 20
env = DlcsParallelEnv()
for t in range(trials):
    obs, infos = env.reset(seed=1 if t == 0 else None)  # later resets: the next trial, learning kept
    last = dict(infos)
    while env.agents:
        obs, rewards, terminated, truncated, infos = env.step({a: 0 for a in env.agents})
        last.update(infos)  # an agent's last info is from the step it finished
    infos = last
    reached = sum(int(infos[a]["reached_goal"]) for a in env.possible_agents)
    sent = sum(infos[a]["classifiers_sent"] for a in env.possible_agents)
    accepted = sum(infos[a]["classifiers_accepted"] for a in env.possible_agents)
    print(f"trial {t:3d}: {reached}/{len(env.possible_agents)} reached the goal; "
          f"classifiers sent {sent}, accepted {accepted} so far")
