"""The native vector environment: N animat worlds stepped in Rust."""

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from armyant import _checks
from armyant._native import AnimatVecCore
from armyant._overrides import to_sets


class AnimatVectorEnv(VectorEnv):
    """``num_envs`` animat worlds in one Rust object, stepped with the GIL
    released into preallocated numpy arrays. Next-step autoreset, as
    ``gymnasium.vector.SyncVectorEnv``: after a world terminates or
    truncates, the next ``step`` resets it (its action is ignored, reward 0,
    not terminated, not truncated) and returns its first observation.

    ``reset(seed=s)`` seeds world ``i`` with ``s + i`` (a list seeds each),
    as ``SyncVectorEnv`` does, each world exactly as
    :class:`armyant.envs.AnimatEnv` with that seed. With ``copy=False`` the
    returned arrays are the internal buffers, overwritten by the next step.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs=1, scenario="animat", overrides=None, render_mode=None, copy=True):
        if render_mode is not None:
            raise ValueError("the vector env does not render; render a single armyant.envs.AnimatEnv")
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive int, got {num_envs!r}")
        n = int(num_envs)
        self._core = AnimatVecCore(n, str(scenario), to_sets(overrides))
        self.num_envs = n
        self.render_mode = None
        self.copy = bool(copy)
        self.single_observation_space = spaces.MultiBinary(4)
        self.single_action_space = spaces.Discrete(4)
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)
        self._obs = np.zeros((n, 4), dtype=np.int8)
        self._rewards = np.zeros(n, dtype=np.float64)
        self._terminated = np.zeros(n, dtype=np.bool_)
        self._truncated = np.zeros(n, dtype=np.bool_)

    def _out(self, a):
        return a.copy() if self.copy else a

    def reset(self, *, seed=None, options=None):
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, (list, tuple)):
            if len(seed) != self.num_envs:
                raise ValueError(f"{len(seed)} seeds for {self.num_envs} environments")
            seeds = [_checks.seed(s) for s in seed]
        else:
            s = _checks.seed(seed)
            seeds = [_checks.seed(s + i) for i in range(self.num_envs)]
        super().reset(seed=seeds[0] if seed is not None else None)
        self._core.reset(seeds, self._obs)
        return self._out(self._obs), {}

    def step(self, actions):
        a = _checks.discrete_actions(actions, self.num_envs, 4)
        self._core.step(a, self._obs, self._rewards, self._terminated, self._truncated)
        return (
            self._out(self._obs),
            self._out(self._rewards),
            self._out(self._terminated),
            self._out(self._truncated),
            {},
        )
