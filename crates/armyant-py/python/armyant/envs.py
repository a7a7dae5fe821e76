"""Gymnasium environments of the seeds' tasks."""

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from armyant import _checks
from armyant._native import AnimatCore
from armyant._overrides import to_sets


def _render_mode(cls, render_mode):
    if render_mode is not None and render_mode not in cls.metadata["render_modes"]:
        raise ValueError(
            f"render_mode {render_mode!r} is not supported; use one of {cls.metadata['render_modes']} or None"
        )
    return render_mode


class _Rendered:
    """``render()`` for ``render_mode="rgb_array"``: the core's image."""

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        w, h = self._render_size
        return self._core.render(w, h)


class AnimatEnv(_Rendered, gym.Env):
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
        self.render_mode = _render_mode(type(self), render_mode)
        self._core = AnimatCore(str(scenario), to_sets(overrides))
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


class _CoreEnv(_Rendered, gym.Env):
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

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, scenario="cartpole-qprs", overrides=None, continuous=False, render_mode=None,
                 render_size=(400, 200)):
        from armyant._native import CartPoleCore

        self.render_mode = _render_mode(type(self), render_mode)
        self._render_size = (int(render_size[0]), int(render_size[1]))

        self._core = CartPoleCore(str(scenario), to_sets(overrides), bool(continuous))
        self.continuous = bool(continuous)
        x, theta, force, _ = self._core.limits()
        high = np.array([2 * x, np.inf, 2 * theta, np.inf], dtype=np.float64)
        self.observation_space = spaces.Box(-high, high, dtype=np.float64)
        if self.continuous:
            self.action_space = spaces.Box(-force, force, shape=(1,), dtype=np.float32)
        else:
            self.action_space = spaces.Discrete(2)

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

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, scenario="labmate-ideal", overrides=None, render_mode=None, render_size=(400, 300)):
        from armyant._native import LabmateCore

        self.render_mode = _render_mode(type(self), render_mode)
        self._render_size = (int(render_size[0]), int(render_size[1]))

        self._core = LabmateCore(str(scenario), to_sets(overrides))
        radius, max_range = self._core.limits()
        self.observation_space = spaces.Box(-radius, max_range + radius, shape=(8,), dtype=np.float64)
        self.action_space = spaces.Box(np.array([0.0, -1.0], dtype=np.float32),
                                       np.array([1.0, 1.0], dtype=np.float32), dtype=np.float32)

    def step(self, action):
        a = np.asarray(action)
        if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.number) or a.shape != (2,):
            raise ValueError(f"action must be 2 numbers (speed, turn), got {action!r}")
        obs, r, te, tr = self._core.step(float(a[0]), float(a[1]))
        return obs, r, te, tr, {"steps": self._core.steps}


class DockingEnv(_Rendered, gym.Env):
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

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, scenario="docking", overrides=None, render_mode=None, render_size=(400, 400)):
        from armyant._native import DockingCore

        self.render_mode = _render_mode(type(self), render_mode)
        self._render_size = (int(render_size[0]), int(render_size[1]))

        self._core = DockingCore(str(scenario), to_sets(overrides))
        self.observation_space = spaces.MultiDiscrete([2, 2, 2, 8])
        self.action_space = spaces.Discrete(16)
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


def _two_numbers(action, what):
    a = np.asarray(action)
    if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.number) or a.shape != (2,):
        raise ValueError(f"action must be 2 numbers ({what}), got {action!r}")
    if not np.isfinite(a).all():
        raise ValueError(f"action must be finite ({what}), got {action!r}")
    return float(a[0]), float(a[1])


class CaveEnv(_Rendered, gym.Env):
    """The SSX caves (SPEC §7, seed 000) of a ``[navigation]`` cave scenario
    (default ``ssx-fuzzy``): random rock-strewn caves, always passable, heard
    through an imprecise acoustic fan.

    Observation ``Box(13)`` float64: the nearest echo's range (m, from the
    rim, biased and noisy; the cut-off ``max_range`` when nothing echoes)
    and bearing (rad, + left), the goal's bearing (rad) and distance (m),
    then the nine raw beam ranges (m, right first, cut off at
    ``max_range``). Action ``Box([0, -1], [1, 1])``: speed and turn as
    shares of the top speed and turn rate, one 0.2 s step each.

    Reward (not in the seed, whose score is per run): the progress toward
    the goal as a share of a full-speed step, −1 on a bump — the payoff the
    project's cave classifier system learns from. ``terminated`` at the goal
    (within 0.5 m), ``truncated`` at the time limit. ``reset(seed=s)`` is
    cave 0 of ``armyant run SCENARIO --seed s``; each later reset the next
    cave. ``info``: ``reached_goal``, ``time``, ``collisions``, ``x``,
    ``y``, ``theta``, ``range_bias``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 5}

    def __init__(self, scenario="ssx-fuzzy", overrides=None, render_mode=None, render_size=(400, 400)):
        from armyant._native import CaveCore

        self.render_mode = _render_mode(type(self), render_mode)
        self._render_size = (int(render_size[0]), int(render_size[1]))
        self._core = CaveCore(str(scenario), to_sets(overrides))
        max_range, size, _, _, _, _ = self._core.limits()
        low = np.array([0.0, -np.pi * 1.5, -np.pi, 0.0] + [0.0] * 9)
        high = np.array([max_range * 4, np.pi * 1.5, np.pi, size * 1.5] + [max_range] * 9)
        self.observation_space = spaces.Box(low, high, dtype=np.float64)
        self.action_space = spaces.Box(np.array([0.0, -1.0], dtype=np.float32),
                                       np.array([1.0, 1.0], dtype=np.float32), dtype=np.float32)

    def _info(self):
        reached, time, collisions, x, y, theta, bias = self._core.info()
        return {"reached_goal": reached, "time": time, "collisions": collisions, "x": x, "y": y,
                "theta": theta, "range_bias": bias, "steps": self._core.steps}

    def _clip(self, obs):
        # Noise can carry a bearing or range past the nominal bounds.
        return np.clip(obs, self.observation_space.low, self.observation_space.high)

    def reset(self, *, seed=None, options=None):
        seed = _checks.seed(seed)
        super().reset(seed=seed)
        return self._clip(self._core.reset(seed)), self._info()

    def step(self, action):
        speed, turn = _two_numbers(action, "speed, turn")
        obs, r, te, tr = self._core.step(speed, turn)
        return self._clip(obs), r, te, tr, self._info()


class CourseEnv(_Rendered, gym.Env):
    """The obstacle course (SPEC §5.5, seed 002) of CALVIN or BOB from a
    ``[navigation]`` course scenario (default ``course-calvin``): a painted
    lane with hay bales, driven by a cart with speed and steering.

    Observation ``Dict``: ``ranges`` ``Box(5)`` (the ultrasonic ranges, m,
    leftmost beam first), ``bumpers`` ``MultiBinary(3)`` (left, centre,
    right banks pressed in the last step), ``line`` ``MultiBinary(2)`` (the
    downward line detectors, left and right), ``cameras``
    ``MultiBinary((n, rows, cols))`` — the vehicle's binarised ground
    images: BOB's forward camera (n = 1) or CALVIN's left and right side
    cameras (n = 2, both grabbed every step, where the real CALVIN's video
    switch grabs one), with the scenario's glare and shadows when
    ``glare`` (default: when the scenario has them). Action
    ``Box([-1, -1], [1, 1])``: speed as a share of the speed limit
    (negative backs up) and steering angle as a share of the cart's 0.5 rad
    limit (+ left); ``max_speed`` and ``max_steer`` give the units.

    Reward (not in the seed, which ranks whole runs by completion, time,
    collisions and bales moved): metres of lane newly covered, −1 for each
    new bumper contact. ``terminated`` at the lane's end or on leaving the
    lane (the run ends, as in the competition), ``truncated`` at the time
    limit. ``reset(seed=s)`` is layout 0 of ``armyant run SCENARIO --seed
    s``; each later reset the next layout. ``info``: ``completed``,
    ``out_of_bounds``, ``distance``, ``time``, ``collisions``,
    ``obstacles_moved``, ``x``, ``y``, ``theta``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 5}

    def __init__(self, scenario="course-calvin", overrides=None, vehicle=None, glare=None, render_mode=None,
                 render_size=(400, 400)):
        from armyant._native import CourseCore

        self.render_mode = _render_mode(type(self), render_mode)
        self._render_size = (int(render_size[0]), int(render_size[1]))
        self._core = CourseCore(str(scenario), to_sets(overrides), vehicle, glare)
        v, steer, max_range, n, rows, cols, _ = self._core.limits()
        self.observation_space = spaces.Dict({
            "ranges": spaces.Box(0.0, max_range, shape=(5,), dtype=np.float64),
            "bumpers": spaces.MultiBinary(3),
            "line": spaces.MultiBinary(2),
            "cameras": spaces.MultiBinary((n, rows, cols)),
        })
        self.max_speed, self.max_steer = v, steer
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def _obs(self, raw):
        ranges, bumpers, line, cameras = raw
        return {
            "ranges": np.clip(np.asarray(ranges, dtype=np.float64), 0.0, self.observation_space["ranges"].high),
            "bumpers": np.asarray(bumpers, dtype=np.int8),
            "line": np.asarray(line, dtype=np.int8),
            "cameras": cameras,
        }

    def _info(self):
        completed, oob, distance, time, collisions, moved, x, y, theta = self._core.info()
        return {"completed": completed, "out_of_bounds": oob, "distance": distance, "time": time,
                "collisions": collisions, "obstacles_moved": moved, "x": x, "y": y, "theta": theta,
                "steps": self._core.steps}

    def reset(self, *, seed=None, options=None):
        seed = _checks.seed(seed)
        super().reset(seed=seed)
        return self._obs(self._core.reset(seed)), self._info()

    def step(self, action):
        speed, steer = _two_numbers(action, "speed, steer as shares of their limits")
        raw, r, te, tr = self._core.step(self.max_speed * speed, self.max_steer * steer)
        return self._obs(raw), r, te, tr, self._info()
