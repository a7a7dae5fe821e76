"""PettingZoo parallel environments of armyant's multi-agent tasks."""

import functools

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from armyant import _checks
from armyant._native import MultiAnimatCore
from armyant._overrides import to_sets


class MultiAnimatParallelEnv(ParallelEnv):
    """The multi-agent animat (SPEC §5.2) of a ``[dlcs]`` scenario (default
    ``dlcs-animat``: two animats behind two long walls, one goal).

    Agents ``animat_0 … animat_{n-1}``, each with the single animat's
    spaces (``MultiBinary(4)`` detector bits, ``Discrete(4)`` = ``2·RW +
    LW``) and payoff. The agents do not sense or block each other (as in the
    seed). An agent that reaches the goal (``terminated``) or its step cap
    (``truncated``) leaves ``env.agents``; the episode ends when all have.
    ``reset(seed=s)`` draws the starts of trial 0 of repetition 0 of
    ``armyant run dlcs-animat --seed s``.
    """

    metadata = {"name": "armyant_multi_animat_v0", "render_modes": []}

    def __init__(self, scenario="dlcs-animat", overrides=None, render_mode=None):
        if render_mode is not None:
            raise ValueError("MultiAnimatParallelEnv does not render")
        self._core = MultiAnimatCore(str(scenario), to_sets(overrides))
        self.possible_agents = [f"animat_{i}" for i in range(self._core.num_agents)]
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self.agents = []
        self.render_mode = None

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent):
        return spaces.MultiBinary(4)

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent):
        return spaces.Discrete(4)

    def _info(self, i):
        steps, crashes, reached, (x, y, theta) = self._core.agent_info(i)
        return {"steps": steps, "crashes": crashes, "reached_goal": reached, "x": x, "y": y, "theta": theta}

    def reset(self, seed=None, options=None):
        seed = _checks.seed(seed)
        obs = self._core.reset(seed)
        self.agents = list(self.possible_agents)
        return (
            {a: obs[i].copy() for i, a in enumerate(self.agents)},
            {a: self._info(i) for i, a in enumerate(self.agents)},
        )

    def step(self, actions):
        if not isinstance(actions, dict):
            raise TypeError(f"actions must be a dict agent -> action, not {type(actions).__name__}")
        if not self.agents and self._core is not None:
            raise RuntimeError("every agent has finished: call reset() before step()")
        unknown = [a for a in actions if a not in self._index]
        if unknown:
            raise ValueError(f"unknown agents {unknown}; agents are {self.possible_agents}")
        gone = [a for a in actions if a not in self.agents]
        if gone:
            raise ValueError(f"agents {gone} have finished their episode (they left env.agents)")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for agents {missing}")
        acts = [(self._index[a], _checks.discrete_action(actions[a], 4)) for a in self.agents]
        results = self._core.step(acts)
        obs, rew, term, trunc, info = {}, {}, {}, {}, {}
        for i, o, r, te, tr in results:
            a = self.possible_agents[i]
            obs[a] = np.asarray(o, dtype=np.int8)
            rew[a] = r
            term[a] = te
            trunc[a] = tr
            info[a] = self._info(i)
        self.agents = [a for a in self.agents if not (term[a] or trunc[a])]
        return obs, rew, term, trunc, info

    def render(self):
        return None

    def close(self):
        pass


def parallel_env(**kwargs):
    """PettingZoo's conventional constructor."""
    return MultiAnimatParallelEnv(**kwargs)
