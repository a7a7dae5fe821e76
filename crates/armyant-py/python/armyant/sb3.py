"""A Stable-Baselines3 ``VecEnv`` over the native animat vector env.

SB3's convention differs from Gymnasium's next-step autoreset: a world that
ends is reset in the same ``step``, the returned observation is its new
first one, and the last observation is in
``infos[i]["terminal_observation"]``; ``infos[i]["TimeLimit.truncated"]``
marks a truncation. :class:`SameStepAnimatVec` does that without SB3 (and
is what the tests check); :func:`make_sb3_vec_env` wraps it in SB3's
``VecEnv`` class (SB3 and torch are not dependencies of armyant).
"""

import numpy as np
from gymnasium import spaces

from armyant import _checks
from armyant._native import AnimatVecCore
from armyant._overrides import to_sets


class SameStepAnimatVec:
    """N animat worlds with same-step autoreset."""

    def __init__(self, num_envs, scenario="animat", overrides=None):
        self.num_envs = int(num_envs)
        self._core = AnimatVecCore(self.num_envs, str(scenario), to_sets(overrides))
        self.observation_space = spaces.MultiBinary(4)
        self.action_space = spaces.Discrete(4)
        n = self.num_envs
        self._obs = np.zeros((n, 4), dtype=np.int8)
        self._rewards = np.zeros(n, dtype=np.float64)
        self._terminated = np.zeros(n, dtype=np.bool_)
        self._truncated = np.zeros(n, dtype=np.bool_)
        self._seeds = [None] * n

    def seed(self, seed=None):
        """Seeds the next reset: world i gets ``seed + i``."""
        s = _checks.seed(seed)
        self._seeds = [None if s is None else _checks.seed(s + i) for i in range(self.num_envs)]
        return self._seeds

    def reset(self):
        self._core.reset(self._seeds, self._obs)
        self._seeds = [None] * self.num_envs
        return self._obs.copy()

    def step(self, actions):
        a = _checks.discrete_actions(actions, self.num_envs, 4)
        self._core.step(a, self._obs, self._rewards, self._terminated, self._truncated)
        done = self._terminated | self._truncated
        infos = [{} for _ in range(self.num_envs)]
        if done.any():
            for i in np.flatnonzero(done):
                infos[i]["terminal_observation"] = self._obs[i].copy()
                infos[i]["TimeLimit.truncated"] = bool(self._truncated[i] and not self._terminated[i])
            self._core.reset_ended(self._obs)
        return self._obs.copy(), self._rewards.astype(np.float32), done.copy(), infos


def make_sb3_vec_env(num_envs, scenario="animat", overrides=None, seed=None):
    """A ``stable_baselines3.common.vec_env.VecEnv`` of ``num_envs`` animat
    worlds (needs stable-baselines3)."""
    from stable_baselines3.common.vec_env import VecEnv

    class AnimatSB3VecEnv(VecEnv):
        def __init__(self):
            self._inner = SameStepAnimatVec(num_envs, scenario, overrides)
            super().__init__(num_envs, self._inner.observation_space, self._inner.action_space)
            self._actions = None
            if seed is not None:
                self._inner.seed(seed)

        def reset(self):
            seeds = getattr(self, "_seeds", None)
            if seeds and seeds[0] is not None:
                self._inner.seed(seeds[0])
            return self._inner.reset()

        def step_async(self, actions):
            self._actions = actions

        def step_wait(self):
            return self._inner.step(self._actions)

        def seed(self, seed=None):
            return self._inner.seed(seed)

        def close(self):
            pass

        def get_attr(self, attr_name, indices=None):
            return [getattr(self._inner, attr_name)] * len(self._get_indices(indices))

        def set_attr(self, attr_name, value, indices=None):
            raise AttributeError("the armyant vector env's worlds have no settable attributes")

        def env_method(self, method_name, *args, indices=None, **kwargs):
            raise AttributeError(f"the armyant vector env's worlds have no method {method_name}")

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * len(self._get_indices(indices))

    return AnimatSB3VecEnv()


def evaluate_policy(policy, scenario="animat", seeds=range(50), overrides=None):
    """Goal rate and mean payoff of ``policy(obs) -> action`` over one
    episode of the single-agent animat per seed in ``seeds`` (each starts
    as repetition 0 of ``armyant run SCENARIO --seed s``): the fixed test
    set the SB3 example and bench compare PPO and the random policy on."""
    import armyant

    env = armyant.make(scenario, overrides=overrides)
    seeds = list(seeds)
    goals, payoff = 0, 0.0
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        done = False
        while not done:
            obs, r, te, tr, info = env.step(policy(obs))
            payoff += r
            done = te or tr
        goals += info["reached_goal"]
    return goals / len(seeds), payoff / len(seeds)
