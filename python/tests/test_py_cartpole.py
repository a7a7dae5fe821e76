"""Cart-pole (discrete and continuous force) as Gymnasium envs."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import armyant


@pytest.mark.parametrize("env_id", ["armyant/CartPole-v0", "armyant/CartPoleContinuous-v0"])
def test_check_env(env_id):
    check_env(gymnasium.make(env_id).unwrapped)


def test_dynamics_match_gymnasium_cartpole_v1_from_the_same_state():
    """Same start state, same pushes: armyant's CartPole-v1 dynamics equal
    Gymnasium's own (float64 here, float32 there: equal to 1e-5)."""
    ours = armyant.CartPoleEnv()
    obs, _ = ours.reset(seed=4)
    theirs = gymnasium.make("CartPole-v1").unwrapped
    theirs.reset(seed=0)
    theirs.state = np.array(obs, dtype=np.float64)
    for t in range(30):
        a = t % 2 if t > 10 else 1
        o1, r1, te1, tr1, _ = ours.step(a)
        o2, r2, te2, tr2, _ = theirs.step(a)
        assert np.allclose(o1, o2, atol=1e-5), t
        assert (r1, te1, tr1) == (r2, te2, tr2), t
        if te1:
            break


def test_terminated_when_the_pole_falls_truncated_at_max_steps():
    env = armyant.CartPoleEnv()
    env.reset(seed=1)
    te = tr = False
    steps = 0
    while not (te or tr):
        _, r, te, tr, info = env.step(1)  # always push right: the pole falls
        steps += 1
    assert te and not tr and steps < 100
    with pytest.raises(RuntimeError, match="ended"):
        env.step(1)
    env = armyant.CartPoleEnv(overrides={"qprs.max_steps": 3})
    env.reset(seed=1)
    out = [env.step(t % 2) for t in range(3)]
    assert [o[3] for o in out] == [False, False, True] and not any(o[2] for o in out)


def test_bad_actions_raise():
    env = armyant.CartPoleEnv()
    env.reset(seed=0)
    for bad in (2, -1, 0.5, "1"):
        with pytest.raises((TypeError, ValueError)):
            env.step(bad)
    cont = armyant.CartPoleEnv(continuous=True)
    cont.reset(seed=0)
    for bad in (np.array([np.nan]), "x", np.zeros(2)):
        with pytest.raises((TypeError, ValueError)):
            cont.step(bad)
    cont.step(np.array([3.5], dtype=np.float32))
    with pytest.raises(armyant.ScenarioError, match="qprs"):
        armyant.CartPoleEnv(scenario="animat")
