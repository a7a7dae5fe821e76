"""Gymnasium environments of the seeds' tasks."""

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from armyant import _checks
from armyant._native import AnimatCore
from armyant._overrides import to_sets


class AnimatEnv(gym.Env):
    """The SPIE animat (SPEC §5.1) of an ``[environment]`` animat scenario.

    Observation ``MultiBinary(4)``: the detector bits ``s3 s2 s1 s0`` =
    left obstacle, right obstacle, left goal, right goal. Action
    ``Discrete(4)``: ``2·RW + LW`` (0 stop, 1 left tread only = pivot right,
    2 right tread only = pivot left, 3 forward). Reward: the seed's payoff
    ``W_goal·g(f_goal) + W_angle·g(f_angle) − W_crash·f_crash``.
    ``terminated`` when the goal is reached, ``truncated`` at
    ``environment.max_steps``.

    ``reset(seed=s)`` restarts the environment's stream where repetition 0
    of ``armyant run SCENARIO --seed s`` starts: the k-th reset after it
    draws that repetition's trial-k start pose. The first reset without a
    seed uses the scenario's own ``seed``.

    ``info``: ``steps``, ``crashes``, ``reached_goal`` (as in
    ``trials.csv``), ``x``, ``y`` (as in ``trajectories.csv``), ``theta``,
    ``goal_distance``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, scenario="animat", overrides=None, render_mode=None, render_size=(400, 400)):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode {render_mode!r} is not supported; use one of {self.metadata['render_modes']} or None"
            )
        self._core = AnimatCore(str(scenario), to_sets(overrides))
        self.render_mode = render_mode
        self._render_size = (int(render_size[0]), int(render_size[1]))
        self.observation_space = spaces.MultiBinary(4)
        self.action_space = spaces.Discrete(4)
        self.scenario = self._core.scenario_name

    @property
    def max_steps(self):
        return self._core.max_steps

    def reset(self, *, seed=None, options=None):
        seed = _checks.seed(seed)
        super().reset(seed=seed)
        obs = self._core.reset(seed)
        return obs, self._core.info()

    def step(self, action):
        a = _checks.discrete_action(action, 4)
        obs, reward, terminated, truncated = self._core.step(a)
        return obs, reward, terminated, truncated, self._core.info()

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        w, h = self._render_size
        return self._core.render(w, h)


class _CoreEnv(gym.Env):
    """An environment whose native core starts each episode from a seed:
    ``reset`` returns the core's first observation and ``{"steps": 0}``."""

    def reset(self, *, seed=None, options=None):
        seed = _checks.seed(seed)
        super().reset(seed=seed)
        return self._core.reset(seed), {"steps": 0}


class CartPoleEnv(_CoreEnv):
    """Cart-pole with Gymnasium ``CartPole-v1`` dynamics (armyant-envs
    ``cartpole``) from a ``[qprs]`` scenario (default ``cartpole-qprs``,
    whose ``max_steps`` truncates). Observation ``Box(4)`` float64
    ``[x, ẋ, θ, θ̇]``; action ``Discrete(2)`` (0 left, 1 right) or, with
    ``continuous=True``, a force ``Box(-force_mag, force_mag, (1,))``.
    Reward +1 a step; ``terminated`` when the pole falls or the cart leaves
    the track, ``truncated`` at ``max_steps``. ``reset(seed=s)`` uses the
    stream of repetition 0 of ``armyant run cartpole-qprs --seed s``.
    """

    metadata = {"render_modes": [], "render_fps": 50}

    def __init__(self, scenario="cartpole-qprs", overrides=None, continuous=False, render_mode=None):
        if render_mode is not None:
            raise ValueError("CartPoleEnv does not render")
        from armyant._native import CartPoleCore

        self._core = CartPoleCore(str(scenario), to_sets(overrides), bool(continuous))
        self.continuous = bool(continuous)
        x, theta, force, _ = self._core.limits()
        high = np.array([2 * x, np.inf, 2 * theta, np.inf], dtype=np.float64)
        self.observation_space = spaces.Box(-high, high, dtype=np.float64)
        if self.continuous:
            self.action_space = spaces.Box(-force, force, shape=(1,), dtype=np.float32)
        else:
            self.action_space = spaces.Discrete(2)
        self.render_mode = None

    def step(self, action):
        if self.continuous:
            a = np.asarray(action)
            if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.number) or a.size != 1:
                raise ValueError(f"action must be one number (a force in N), got {action!r}")
            a = float(a.reshape(-1)[0])
        else:
            a = float(_checks.discrete_action(action, 2))
        obs, r, te, tr = self._core.step(a)
        return obs, r, te, tr, {"steps": self._core.steps}


class LabmateEnv(_CoreEnv):
    """The Labmate (seed 001, SPEC §5.4) of a ``[dcs]`` ``task = "labmate"``
    scenario (default ``labmate-ideal``; ``labmate-realistic`` has the
    noisy sonar), on the training map. Observation ``Box(8)`` float64: the
    eight sonar ranges (m, rim to obstacle, cut off at ``max_range``).
    Action ``Box([0, -1], [1, 1])``: forward speed as a share of the range
    ``min_speed..max_speed`` and turn rate as a share of ``max_turn``.
    Reward: the change of the seed's evaluation plus the scenario's speed
    and straightness bonuses, −1 on an approach. ``terminated`` on an
    approach (or a bumper), ``truncated`` at the trial's step limit.
    ``reset(seed=s)`` starts a fresh Labmate on the stream of repetition 0's
    training in ``armyant run``; later resets continue from where the last
    trial ended, as the run's trials do.
    """

    metadata = {"render_modes": [], "render_fps": 10}

    def __init__(self, scenario="labmate-ideal", overrides=None, render_mode=None):
        if render_mode is not None:
            raise ValueError("LabmateEnv does not render")
        from armyant._native import LabmateCore

        self._core = LabmateCore(str(scenario), to_sets(overrides))
        radius, max_range = self._core.limits()
        self.observation_space = spaces.Box(-radius, max_range + radius, shape=(8,), dtype=np.float64)
        self.action_space = spaces.Box(np.array([0.0, -1.0], dtype=np.float32),
                                       np.array([1.0, 1.0], dtype=np.float32), dtype=np.float32)
        self.render_mode = None

    def step(self, action):
        a = np.asarray(action)
        if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.number) or a.shape != (2,):
            raise ValueError(f"action must be 2 numbers (speed, turn), got {action!r}")
        obs, r, te, tr = self._core.step(float(a[0]), float(a[1]))
        return obs, r, te, tr, {"steps": self._core.steps}


class DockingEnv(gym.Env):
    """The docking task's whole *seek goal* (SPEC §4, armyant-envs
    ``docking``) of a ``[docking]`` scenario (default ``docking``).
    Observation ``MultiDiscrete([2, 2, 2, 8])``: the left, middle and right
    IR beacon detectors and the quantised middle ultrasonic range; action
    ``Discrete(16)``: rotation code in the high two bits, translation in the
    low two; reward the task's payoff (its costs, negated). ``terminated``
    when docked, ``truncated`` at ``max_steps``. ``reset(seed=s)`` starts a
    fresh robot on the stream of repetition 0's seek runs in ``armyant
    run``; later resets continue its trial count.
    """

    metadata = {"render_modes": [], "render_fps": 10}

    def __init__(self, scenario="docking", overrides=None, render_mode=None):
        if render_mode is not None:
            raise ValueError("DockingEnv does not render")
        from armyant._native import DockingCore

        self._core = DockingCore(str(scenario), to_sets(overrides))
        self.observation_space = spaces.MultiDiscrete([2, 2, 2, 8])
        self.action_space = spaces.Discrete(16)
        self.render_mode = None
        self._steps = 0

    def reset(self, *, seed=None, options=None):
        seed = _checks.seed(seed)
        super().reset(seed=seed)
        self._steps = 0
        return np.asarray(self._core.reset(seed), dtype=np.int64), {"steps": 0}

    def step(self, action):
        a = _checks.discrete_action(action, 16)
        obs, r, te, tr = self._core.step(a)
        self._steps += 1
        return np.asarray(obs, dtype=np.int64), r, te, tr, {"steps": self._steps}
