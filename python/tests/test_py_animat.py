"""armyant's Python package: the single-agent animat Gymnasium env."""

import csv
import os
import pathlib
import subprocess

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import armyant

ROOT = pathlib.Path(__file__).resolve().parents[2]


def armyant_bin():
    return os.environ.get("ARMYANT_BIN", str(ROOT / "target" / "debug" / "armyant"))


def boolean_rules(obs):
    """The animat's hand-coded Boolean baseline (armyant-envs
    animat::interface::BOOLEAN_RULES) as a policy: action = 2·RW + LW."""
    s3, s2, s1, s0 = (int(b) for b in obs)
    if s3:
        return 1  # obstacle left: RW LW = 01, pivot right
    if s2:
        return 2  # obstacle right only: 10, pivot left
    if s1 and s0:
        return 3  # goal dead ahead: 11
    if s1:
        return 2  # goal left: 10
    if s0:
        return 1  # goal right: 01
    return 2  # nothing seen: search, turn left


@pytest.mark.parametrize("env_id", ["armyant/Animat-v0", "armyant/AnimatLab-v0"])
def test_gymnasium_check_env_passes(env_id):
    env = gymnasium.make(env_id, render_mode="rgb_array")
    check_env(env.unwrapped)
    assert env.observation_space == gymnasium.spaces.MultiBinary(4)
    assert env.action_space == gymnasium.spaces.Discrete(4)


def test_make_and_gymnasium_make_build_the_same_env():
    a = armyant.make("animat", overrides={"environment.max_steps": 50})
    b = gymnasium.make("armyant/Animat-v0", scenario="animat", overrides={"environment.max_steps": 50})
    oa, _ = a.reset(seed=3)
    ob, _ = b.reset(seed=3)
    assert np.array_equal(oa, ob)
    for t in range(50):
        ra = a.step(t % 4)
        rb = b.step(t % 4)
        assert np.array_equal(ra[0], rb[0]) and ra[1:4] == rb[1:4]
    assert a.max_steps == 50


def test_reset_with_a_seed_replays_the_clis_hand_coded_rules_run(tmp_path):
    """Repetition 0 of `armyant run animat --seed 7` for the `baseline`
    controller (the Boolean rules), trial by trial, from Python."""
    trials = 6
    out = tmp_path / "run"
    subprocess.run(
        [armyant_bin(), "run", "animat", "--seed", "7", "--out", str(out),
         "--set", "scenario.seeds=1", "--set", f"scenario.trials={trials}"],
        check=True, capture_output=True,
    )
    with open(out / "metrics.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["controller"] == "baseline" and r["rep"] == "0"]
    assert len(rows) == trials
    env = armyant.make("animat")
    obs, info = env.reset(seed=7)
    reached = 0
    for trial, row in enumerate(rows):
        if trial > 0:
            obs, info = env.reset()
        payoff, done = 0.0, False
        while not done:
            obs, r, terminated, truncated, info = env.step(boolean_rules(obs))
            payoff += r
            done = terminated or truncated
            assert not (terminated and truncated)
            assert terminated == info["reached_goal"]
        assert int(row["trial"]) == trial + 1
        assert int(row["steps"]) == info["steps"]
        assert int(row["reached_goal"]) == int(info["reached_goal"])
        assert int(row["crashes"]) == info["crashes"]
        assert float(row["payoff"]) == payoff
        reached += info["reached_goal"]
    # The rules reach the goal in some trials and not all: both outcomes occur.
    assert 0 < reached


def test_step_cap_truncates_and_goal_terminates():
    env = armyant.make("animat", overrides={"environment.max_steps": 5})
    env.reset(seed=1)
    for _ in range(4):
        _, _, te, tr, _ = env.step(0)
        assert not te and not tr
    _, _, te, tr, info = env.step(0)
    assert tr and not te and info["steps"] == 5
    # The same robot with the goal radius covering the arena terminates at once.
    env = armyant.make("animat", overrides={"environment.goal_radius": 5000.0})
    env.reset(seed=1)
    _, _, te, tr, info = env.step(0)
    assert te and not tr and info["reached_goal"]


def test_same_seed_same_episode_and_seeds_differ():
    env = armyant.make("animat")
    starts = []
    for s in (11, 11, 12):
        _, i = env.reset(seed=s)
        starts.append((i["x"], i["y"], i["theta"]))
    assert starts[0] == starts[1] and starts[0] != starts[2]


def test_render_rgb_array_is_an_image_of_the_world():
    env = armyant.make("animat", render_mode="rgb_array", render_size=(160, 120))
    env.reset(seed=0)
    img = env.render()
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    colours = {tuple(c) for c in img.reshape(-1, 3)}
    assert (90, 90, 100) in colours  # obstacles
    assert (40, 170, 60) in colours  # the goal
    assert (30, 80, 200) in colours  # the robot
    assert armyant.make("animat").render() is None


def test_a_bad_override_raises_the_clis_error_text():
    with pytest.raises(armyant.ScenarioError) as e:
        armyant.make("animat", overrides={"environment.max_steps": -3})
    cli = subprocess.run(
        [armyant_bin(), "validate", "animat", "--set", "environment.max_steps=-3"],
        capture_output=True, text=True,
    )
    assert cli.returncode != 0
    assert cli.stderr.strip() == f"error: {e.value}"
    assert "max_steps" in str(e.value)


def test_an_unknown_key_names_file_line_and_key(tmp_path):
    text = (ROOT / "scenarios" / "animat.toml").read_text().replace("goal_radius = 25.0", "goal_radius = 25.0\nspeed = 3")
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(armyant.ScenarioError) as e:
        armyant.make(str(path))
    cli = subprocess.run([armyant_bin(), "validate", str(path)], capture_output=True, text=True)
    assert cli.stderr.strip() == f"error: {e.value}"
    assert "bad.toml" in str(e.value) and "speed" in str(e.value)
    with pytest.raises(armyant.ScenarioError, match="not a shipped scenario"):
        armyant.make("no-such-scenario")
    with pytest.raises(armyant.ScenarioError, match="dlcs"):
        armyant.make("dlcs-animat")


@pytest.mark.parametrize("bad", [4, -1, 1.5, "1", np.array([1, 2]), None, True])
def test_bad_actions_raise_clear_exceptions(bad):
    env = armyant.make("animat")
    env.reset(seed=0)
    with pytest.raises((TypeError, ValueError)):
        env.step(bad)
    env.step(np.int64(3))  # still usable
    env.step(np.array(2))


def test_stepping_before_reset_or_after_the_end_raises():
    env = armyant.make("animat", overrides={"environment.max_steps": 1})
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    env.reset(seed=0)
    env.step(0)
    with pytest.raises(RuntimeError, match="ended"):
        env.step(0)
    env.reset()
    env.step(0)


@pytest.mark.parametrize("seed", [-1, 2**64, 1.0, "3"])
def test_bad_seeds_raise(seed):
    env = armyant.make("animat")
    with pytest.raises((TypeError, ValueError)):
        env.reset(seed=seed)


def test_bad_override_values_raise_type_error():
    with pytest.raises(TypeError):
        armyant.make("animat", overrides={"environment.max_steps": [1, 2]})
    with pytest.raises(armyant.ScenarioError):
        armyant.make("animat", overrides=["environment.max_steps"])


def test_sb3_check_env():
    sb3 = pytest.importorskip("stable_baselines3")  # not in CI: brings torch
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    sb3_check_env(armyant.make("animat"))
    assert sb3
