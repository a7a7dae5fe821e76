"""PettingZoo parallel environments of armyant's multi-agent tasks."""

import functools

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from armyant import _checks
from armyant._native import DlcsSwarmCore, MultiAnimatCore
from armyant._overrides import to_sets


def _check_actions(env, actions):
    """One action for each live agent of ``env``, and no other: else a clear error."""
    if not isinstance(actions, dict):
        raise TypeError(f"actions must be a dict agent -> action, not {type(actions).__name__}")
    if not env.agents:
        raise RuntimeError("every agent has finished: call reset() before step()")
    unknown = [a for a in actions if a not in env._index]
    if unknown:
        raise ValueError(f"unknown agents {unknown}; agents are {env.possible_agents}")
    gone = [a for a in actions if a not in env.agents]
    if gone:
        raise ValueError(f"agents {gone} have finished their episode (they left env.agents)")
    missing = [a for a in env.agents if a not in actions]
    if missing:
        raise ValueError(f"no action for agents {missing}")


class _AnimatAgents(ParallelEnv):
    """Agents ``animat_0 … animat_{n-1}`` of a ``[dlcs]`` scenario's map,
    each observing the animat's four detector bits; ``_Core`` is the
    native half, which resets all of them and reports each one's info."""

    _Core = None

    def __init__(self, scenario="dlcs-animat", overrides=None, render_mode=None):
        if render_mode is not None:
            raise ValueError(f"{type(self).__name__} does not render")
        self._core = self._Core(str(scenario), to_sets(overrides))
        self.possible_agents = [f"animat_{i}" for i in range(self._core.num_agents)]
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self.agents = []
        self.render_mode = None

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent):
        return spaces.MultiBinary(4)

    def reset(self, seed=None, options=None):
        seed = _checks.seed(seed)
        obs = self._core.reset(seed)
        self.agents = list(self.possible_agents)
        return (
            {a: obs[i].copy() for i, a in enumerate(self.agents)},
            {a: self._info(i) for i, a in enumerate(self.agents)},
        )

    def render(self):
        return None

    def close(self):
        pass


class MultiAnimatParallelEnv(_AnimatAgents):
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
    _Core = MultiAnimatCore

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent):
        return spaces.Discrete(4)

    def _info(self, i):
        steps, crashes, reached, (x, y, theta) = self._core.agent_info(i)
        return {"steps": steps, "crashes": crashes, "reached_goal": reached, "x": x, "y": y, "theta": theta}

    def step(self, actions):
        _check_actions(self, actions)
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


class DlcsParallelEnv(_AnimatAgents):
    """The distributed LCS of a ``[dlcs]`` scenario (SPEC §3, the seed's
    Figure 2; default ``dlcs-animat``), with the DLCS message exchange
    inside ``step``: every live agent senses, runs its classifier system's
    cycle — receiving and sending classifiers, actions and payments over
    an in-process bus exactly as in ``armyant run dlcs-animat`` — moves and
    is reinforced, in id order; then the bus advances one tick.

    The agents' own classifier systems choose the actions (a DLCS agent's
    action is its effector posting; to drive the same world from a Python
    policy use :class:`MultiAnimatParallelEnv`), so each agent's action
    space is ``Discrete(1)`` — ``0``, "let your classifier system act" —
    and ``infos[agent]["action"]`` reports what it did (``2·RW + LW``).
    Learning carries over from one ``reset()`` to the next: each is the
    next trial. ``reset(seed=s)`` starts afresh as repetition 0 of
    ``armyant run … --seed s``, so the trials that follow equal its
    ``dlcs`` rows of ``trials.csv``. Infos also carry each agent's rule
    count and the classifiers it has sent and accepted.
    """

    metadata = {"name": "armyant_dlcs_v0", "render_modes": []}
    _Core = DlcsSwarmCore

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent):
        return spaces.Discrete(1)

    def _info(self, i, action=None):
        steps, crashes, reached, (x, y, theta), rules, sent, accepted = self._core.agent_info(i)
        info = {
            "steps": steps,
            "crashes": crashes,
            "reached_goal": reached,
            "x": x,
            "y": y,
            "theta": theta,
            "rules": rules,
            "classifiers_sent": sent,
            "classifiers_accepted": accepted,
        }
        if action is not None:
            info["action"] = action
        return info

    def step(self, actions):
        _check_actions(self, actions)
        for a in self.agents:
            _checks.discrete_action(actions[a], 1)
        obs, rew, term, trunc, info = {}, {}, {}, {}, {}
        for i, o, r, te, tr, act in self._core.step():
            a = self.possible_agents[i]
            obs[a] = np.asarray(o, dtype=np.int8)
            rew[a] = r
            term[a] = te
            trunc[a] = tr
            info[a] = self._info(i, act)
        self.agents = [a for a in self.agents if not (term[a] or trunc[a])]
        return obs, rew, term, trunc, info

    def rules(self, agent):
        """The agent's rule list in the ``.rules`` text format."""
        return self._core.rules(self._index[agent])


def parallel_env(**kwargs):
    """PettingZoo's conventional constructor."""
    return MultiAnimatParallelEnv(**kwargs)
