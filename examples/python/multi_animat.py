"""The dlcs-animat agents as a PettingZoo ParallelEnv, driven by the
animat's hand-coded Boolean rules.

    python examples/python/multi_animat.py
"""

from armyant.pettingzoo import MultiAnimatParallelEnv


def rules(obs):
    s3, s2, s1, s0 = (int(b) for b in obs)
    if s3:
        return 1
    if s2:
        return 2
    if s1 and s0:
        return 3
    return 2 if s1 or not s0 else 1


env = MultiAnimatParallelEnv()
obs, infos = env.reset(seed=1)
while env.agents:
    obs, rewards, terminated, truncated, infos = env.step({a: rules(obs[a]) for a in env.agents})
    for a in terminated:
        if terminated[a] or truncated[a]:
            i = infos[a]
            print(f"{a}: {'reached the goal' if terminated[a] else 'timed out'} after {i['steps']} steps")
