"""The multi-agent animat as a PettingZoo ParallelEnv."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

from armyant.pettingzoo import MultiAnimatParallelEnv

SHORT = {"dlcs.max_steps": 60}


def test_parallel_api_test_passes():
    parallel_api_test(MultiAnimatParallelEnv(overrides=SHORT), num_cycles=200)


def test_parallel_seed_test_passes():
    parallel_seed_test(lambda: MultiAnimatParallelEnv(overrides=SHORT))


def test_agents_leave_when_they_finish_and_the_episode_ends():
    env = MultiAnimatParallelEnv(overrides={"dlcs.max_steps": 10, "dlcs.agents": 3})
    obs, info = env.reset(seed=2)
    assert env.agents == ["animat_0", "animat_1", "animat_2"]
    assert all(o.shape == (4,) and o.dtype == np.int8 for o in obs.values())
    for t in range(10):
        assert len(env.agents) == 3
        _, _, term, trunc, info = env.step({a: 0 for a in env.agents})
    assert all(trunc.values()) and not any(term.values())
    assert env.agents == []
    with pytest.raises(RuntimeError, match="reset"):
        env.step({})


def test_a_reached_goal_terminates_only_that_agent():
    env = MultiAnimatParallelEnv(overrides={"dlcs.goal_radius": 20000.0})
    env.reset(seed=0)
    _, _, term, trunc, info = env.step({a: 3 for a in env.agents})
    assert all(term.values()) and not any(trunc.values())
    assert all(i["reached_goal"] for i in info.values())


def test_bad_actions_raise():
    env = MultiAnimatParallelEnv(overrides=SHORT)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="no action"):
        env.step({"animat_0": 1})
    with pytest.raises(ValueError, match="unknown"):
        env.step({"animat_0": 1, "animat_1": 1, "bob": 0})
    with pytest.raises(ValueError):
        env.step({"animat_0": 7, "animat_1": 1})
    with pytest.raises(TypeError):
        env.step({"animat_0": 0.5, "animat_1": 1})
    with pytest.raises(TypeError):
        env.step([0, 1])
    env.step({"animat_0": 1, "animat_1": 2})


def test_an_animat_scenario_is_refused_with_a_clear_error():
    import armyant

    with pytest.raises(armyant.ScenarioError, match="dlcs"):
        MultiAnimatParallelEnv(scenario="animat")
