"""The docking task (seek goal) as a Gymnasium env."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import armyant


def test_check_env():
    check_env(gymnasium.make("armyant/Docking-v0").unwrapped)


def test_seeded_resets_repeat_and_a_time_out_truncates():
    env = armyant.DockingEnv()
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=5)
    assert np.array_equal(a, b)
    done = False
    while not done:  # 0 = no rotation, no translation: never docks
        obs, r, te, tr, info = env.step(0)
        assert env.observation_space.contains(obs)
        done = te or tr
    assert tr and not te


def test_bad_input_raises():
    env = armyant.DockingEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    env.reset(seed=0)
    for bad in (16, -1, 1.5):
        with pytest.raises((TypeError, ValueError)):
            env.step(bad)
    with pytest.raises(armyant.ScenarioError, match="docking"):
        armyant.DockingEnv(scenario="animat")
