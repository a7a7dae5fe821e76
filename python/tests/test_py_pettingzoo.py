"""The multi-agent animat as a PettingZoo ParallelEnv."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

from armyant.pettingzoo import DlcsParallelEnv, MultiAnimatParallelEnv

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


# The DLCS swarm with its message exchange inside step().

DLCS_SHORT = {"dlcs.max_steps": 60}


def test_dlcs_parallel_api_test_passes():
    parallel_api_test(DlcsParallelEnv(overrides=DLCS_SHORT), num_cycles=200)


def test_dlcs_parallel_seed_test_passes():
    parallel_seed_test(lambda: DlcsParallelEnv(overrides=DLCS_SHORT))


def _dlcs_trials(env, seed, trials):
    """(trial, agent, reached, steps, crashes, payoff) of `trials` trials."""
    rows = []
    for t in range(trials):
        env.reset(seed=seed if t == 0 else None)
        payoff = {a: 0.0 for a in env.agents}
        info = {}
        while env.agents:
            _, rew, _, _, inf = env.step({a: 0 for a in env.agents})
            for a, r in rew.items():
                payoff[a] += r
            info.update(inf)
        for a in env.possible_agents:
            i = env._index[a]
            rows.append((t, i, int(info[a]["reached_goal"]), info[a]["steps"], info[a]["crashes"], payoff[a]))
    return rows


def test_dlcs_trials_equal_the_cli_runs_dlcs_rows(tmp_path):
    import csv
    import os
    import pathlib
    import subprocess

    root = pathlib.Path(__file__).resolve().parents[2]
    binary = os.environ.get("ARMYANT_BIN", str(root / "target" / "debug" / "armyant"))
    sets = {"scenario.seeds": 1, "scenario.trials": 3, "dlcs.max_steps": 80}
    out = tmp_path / "run"
    cmd = [binary, "run", "dlcs-animat", "--seed", "7", "--out", str(out)]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    with open(out / "metrics.csv", newline="") as f:
        cli = [
            (int(r["trial"]), int(r["agent"]), int(r["reached"]), int(r["steps"]), int(r["crashes"]),
             float(r["payoff"]))
            for r in csv.DictReader(f)
            if r["mode"] == "dlcs" and r["rep"] == "0"
        ]
    env = DlcsParallelEnv(overrides={"dlcs.max_steps": 80})
    py = _dlcs_trials(env, 7, 3)
    assert len(cli) == 6 and py == cli
    # Sharing happened inside step: the agents sent classifiers to each other.
    info = env._info(0)
    assert info["classifiers_sent"] > 0 and env._core.bus_counts()[0] > 0


def test_dlcs_learning_carries_over_resets_and_a_seed_starts_afresh():
    env = DlcsParallelEnv(overrides=DLCS_SHORT)
    first = _dlcs_trials(env, 3, 2)
    again = _dlcs_trials(env, 3, 2)
    assert first == again
    env.reset(seed=3)
    rules0 = env.rules("animat_0")
    assert rules0.startswith("# armyant rules")
    # the agents' lists start identical (the seed's "same identical set of random rules")
    assert rules0 == env.rules("animat_1")


def test_dlcs_actions_are_checked():
    env = DlcsParallelEnv(overrides=DLCS_SHORT)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="outside Discrete\\(1\\)"):
        env.step({a: 1 for a in env.agents})
    with pytest.raises(ValueError, match="no action"):
        env.step({})
    _, _, _, _, info = env.step({a: 0 for a in env.agents})
    assert all(0 <= i["action"] < 4 for i in info.values())
    with pytest.raises(armyant_scenario_error()):
        DlcsParallelEnv(scenario="animat")


def armyant_scenario_error():
    import armyant

    return armyant.ScenarioError
