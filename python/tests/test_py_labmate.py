"""The Labmate as a Gymnasium env (Box of sonar ranges)."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import armyant


@pytest.mark.parametrize("scenario", ["labmate-ideal", "labmate-realistic"])
def test_check_env(scenario):
    env = gymnasium.make("armyant/Labmate-v0", scenario=scenario)
    check_env(env.unwrapped)
    assert env.observation_space.shape == (8,)


def test_seeded_resets_repeat_and_episodes_end_split():
    env = armyant.LabmateEnv()
    a, _ = env.reset(seed=3)
    b, _ = env.reset(seed=3)
    assert np.array_equal(a, b)
    ends = {"terminated": 0, "truncated": 0}
    for _ in range(5):
        done = False
        while not done:
            obs, r, te, tr, info = env.step(np.array([1.0, 0.0], dtype=np.float32))
            assert env.observation_space.contains(obs)
            assert not (te and tr)
            done = te or tr
        ends["terminated" if te else "truncated"] += 1
        env.reset()
    assert ends["terminated"] > 0  # driving straight at full speed meets a wall


def test_bad_input_raises():
    env = armyant.LabmateEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2))
    env.reset(seed=0)
    for bad in (np.zeros(3), "go", np.array([np.nan, 0.0])):
        with pytest.raises((TypeError, ValueError)):
            env.step(bad)
    with pytest.raises(armyant.ScenarioError, match="labmate"):
        armyant.LabmateEnv(scenario="animat")
