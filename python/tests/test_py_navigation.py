"""The SSX caves and the obstacle course (CALVIN, BOB) as Gymnasium envs."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import armyant


@pytest.mark.parametrize("env_id", ["armyant/Cave-v0", "armyant/CourseCalvin-v0", "armyant/CourseBob-v0"])
def test_check_env(env_id):
    env = gymnasium.make(env_id, render_mode="rgb_array")
    check_env(env.unwrapped)


def _flat(obs):
    if isinstance(obs, dict):
        return tuple(np.concatenate([np.asarray(v, dtype=np.float64).ravel() for v in obs.values()]))
    return tuple(obs)


def _rollout(env, seed, policy, steps):
    obs, _ = env.reset(seed=seed)
    out = []
    for _ in range(steps):
        obs, r, te, tr, info = env.step(policy(obs))
        out.append((r, te, tr, _flat(obs)))
        if te or tr:
            break
    return out, info


def _seek(obs):
    # Head for the goal: turn toward its bearing at full speed.
    return np.array([1.0, np.clip(1.5 * obs[2], -1.0, 1.0)], dtype=np.float32)


def test_cave_seeded_resets_repeat_and_an_empty_cave_is_crossed():
    env = armyant.CaveEnv()
    a, _ = _rollout(env, 4, _seek, 50)
    b, _ = _rollout(env, 4, _seek, 50)
    assert a == b
    first, _ = env.reset(seed=4)
    following, _ = env.reset()  # the next cave, not cave 0 again
    again, _ = env.reset(seed=4)
    assert np.array_equal(first, again) and not np.array_equal(first, following)
    empty = armyant.CaveEnv(overrides={"navigation.rocks": 0})
    steps, info = _rollout(empty, 1, _seek, 2000)
    assert steps[-1][1] and not steps[-1][2], "heading for the goal in an empty cave reaches it"
    assert info["reached_goal"] and info["collisions"] == 0
    # progress is paid: a full-speed step straight at the goal earns about 1
    assert max(s[0] for s in steps) > 0.9


def test_cave_standing_still_is_truncated_at_the_time_limit():
    env = armyant.CaveEnv(overrides={"navigation.rocks": 0})
    steps, info = _rollout(env, 0, lambda o: np.array([0.0, 0.0], dtype=np.float32), 5000)
    assert steps[-1][2] and not steps[-1][1]
    assert info["time"] >= 300.0 - 1e-9 and not info["reached_goal"]
    assert all(s[0] == 0.0 for s in steps)


def _lane_follow(obs):
    return np.array([0.7, 0.0], dtype=np.float32)


def test_course_driving_down_the_lane_is_paid_in_metres():
    env = armyant.CourseEnv(overrides={"navigation.bales": 0})
    obs, info = env.reset(seed=2)
    assert obs["cameras"].shape[0] == 2  # CALVIN's two side cameras
    total = 0.0
    for _ in range(40):
        obs, r, te, tr, info = env.step(np.array([0.9, 0.0], dtype=np.float32))
        total += r
        if te or tr:
            break
    assert total == pytest.approx(info["distance"]) and info["distance"] > 6.0
    bob = armyant.CourseEnv(scenario="course-bob")
    o, _ = bob.reset(seed=2)
    assert o["cameras"].shape[0] == 1  # BOB's forward camera
    assert o["cameras"].any(), "the forward camera sees the lane lines at the start"


def test_course_seeded_resets_repeat():
    env = armyant.CourseEnv()
    a, _ = _rollout(env, 3, _lane_follow, 40)
    b, _ = _rollout(env, 3, _lane_follow, 40)
    assert a == b


@pytest.mark.parametrize("make", [
    lambda: armyant.CaveEnv(render_mode="rgb_array", render_size=(320, 240)),
    lambda: armyant.CourseEnv(render_mode="rgb_array", render_size=(320, 240)),
    lambda: armyant.LabmateEnv(render_mode="rgb_array", render_size=(320, 240)),
    lambda: armyant.DockingEnv(render_mode="rgb_array", render_size=(320, 240)),
    lambda: armyant.CartPoleEnv(render_mode="rgb_array", render_size=(320, 240)),
])
def test_every_single_agent_env_renders_an_image_that_follows_the_robot(make):
    env = make()
    env.reset(seed=0)
    img = env.render()
    assert img.shape == (240, 320, 3) and img.dtype == np.uint8
    assert len(np.unique(img.reshape(-1, 3), axis=0)) >= 3  # background, world, robot
    action = env.action_space.sample() if not isinstance(env.action_space, gymnasium.spaces.Discrete) else 1
    for _ in range(15):
        _, _, te, tr, _ = env.step(action)
        if te or tr:
            break
    assert not np.array_equal(env.render(), img), "the image follows the robot"
    none = type(env)()
    none.reset(seed=0)
    assert none.render() is None  # no render_mode: nothing drawn


def test_bad_input_raises():
    env = armyant.CaveEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2))
    env.reset(seed=0)
    with pytest.raises(ValueError):
        env.step(np.zeros(3))
    with pytest.raises(ValueError):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(armyant.ScenarioError, match="cave"):
        armyant.CaveEnv(scenario="course-calvin")
    with pytest.raises(armyant.ScenarioError, match="course"):
        armyant.CourseEnv(scenario="ssx-fuzzy")
    with pytest.raises(ValueError, match="vehicle"):
        armyant.CourseEnv(vehicle="bob")
    with pytest.raises(armyant.ScenarioError):
        armyant.CaveEnv(overrides={"navigation.rocks": -3})
    env = armyant.CourseEnv(overrides={"navigation.bales": 0})
    env.reset(seed=0)
    done = False
    while not done:
        _, _, te, tr, _ = env.step(np.array([0.0, 0.0], dtype=np.float32))
        done = te or tr
    with pytest.raises(RuntimeError, match="ended"):
        env.step(np.zeros(2))
