"""The native vector env against gymnasium.vector.SyncVectorEnv."""

import gymnasium
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import armyant
from armyant.vector import AnimatVectorEnv

OVERRIDES = {"environment.max_steps": 40}  # many episodes end inside 1,000 steps


def test_make_vec_vector_entry_point_gives_the_native_env():
    envs = gymnasium.make_vec("armyant/Animat-v0", num_envs=3, vectorization_mode="vector_entry_point")
    assert isinstance(envs.unwrapped, AnimatVectorEnv)
    assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs, _ = envs.reset(seed=5)
    assert obs.shape == (3, 4) and obs.dtype == np.int8
    assert envs.single_action_space == gymnasium.spaces.Discrete(4)


@pytest.mark.parametrize("scenario", ["animat", "animat-lab"])
def test_1000_steps_equal_to_sync_vector_env(scenario):
    n = 8
    native = gymnasium.make_vec(
        "armyant/Animat-v0", num_envs=n, vectorization_mode="vector_entry_point",
        scenario=scenario, overrides=OVERRIDES,
    )
    sync = SyncVectorEnv([lambda: armyant.make(scenario, overrides=OVERRIDES) for _ in range(n)])
    assert sync.metadata["autoreset_mode"] == native.metadata["autoreset_mode"]
    o1, _ = native.reset(seed=100)
    o2, _ = sync.reset(seed=100)
    assert np.array_equal(o1, o2)
    rng = np.random.default_rng(0)
    ends = 0
    for t in range(1000):
        a = rng.integers(0, 4, size=n)
        o1, r1, te1, tr1, _ = native.step(a)
        o2, r2, te2, tr2, _ = sync.step(a)
        assert np.array_equal(o1, o2), t
        assert np.array_equal(r1, r2), t
        assert np.array_equal(te1, te2), t
        assert np.array_equal(tr1, tr2), t
        ends += int(te1.sum() + tr1.sum())
    assert ends > 100  # autoreset was exercised
    # the per-world counters agree with the sub-envs'
    steps, crashes, _ = native.unwrapped._core.stats()
    assert steps == [e.unwrapped._core.info()["steps"] for e in sync.envs]


def test_a_list_of_seeds_seeds_each_world():
    v = AnimatVectorEnv(num_envs=2)
    o, _ = v.reset(seed=[9, 4])
    singles = [armyant.make("animat").reset(seed=s)[0] for s in (9, 4)]
    assert np.array_equal(o, np.stack(singles))


def test_copy_false_returns_the_preallocated_buffers():
    v = AnimatVectorEnv(num_envs=4, copy=False)
    o, _ = v.reset(seed=0)
    o2, r, _, _, _ = v.step(np.zeros(4, dtype=np.int64))
    assert o2 is o and r is v.step(np.zeros(4, dtype=np.int64))[1]


@pytest.mark.parametrize(
    "bad,exc",
    [
        (np.zeros(3, dtype=np.int64), ValueError),
        (np.zeros((4, 1), dtype=np.int64), ValueError),
        (np.zeros(4, dtype=np.float64), TypeError),
        (np.array([0, 1, 2, 4]), ValueError),
        (np.array([0, -1, 2, 3]), ValueError),
        (np.zeros(4, dtype=bool), TypeError),
    ],
)
def test_bad_actions_raise(bad, exc):
    v = AnimatVectorEnv(num_envs=4)
    v.reset(seed=0)
    with pytest.raises(exc):
        v.step(bad)
    v.step(np.arange(4))


def test_step_before_reset_and_bad_construction_raise():
    v = AnimatVectorEnv(num_envs=2)
    with pytest.raises(RuntimeError, match="reset"):
        v.step(np.zeros(2, dtype=np.int64))
    with pytest.raises(ValueError):
        AnimatVectorEnv(num_envs=0)
    with pytest.raises(armyant.ScenarioError):
        AnimatVectorEnv(num_envs=2, overrides={"environment.step_size": -1.0})


def test_same_step_autoreset_equals_single_envs_reset_at_once():
    """SB3's convention: a world that ends is reset in the same step, its
    last observation in info["terminal_observation"]. Each world equals a
    single env with seed s + i that is reset as soon as it ends."""
    from armyant.sb3 import SameStepAnimatVec

    n = 6
    same = SameStepAnimatVec(n, overrides=OVERRIDES)
    same.seed(3)
    obs = same.reset()
    singles = [armyant.make("animat", overrides=OVERRIDES) for _ in range(n)]
    ref = np.stack([e.reset(seed=3 + i)[0] for i, e in enumerate(singles)])
    assert np.array_equal(obs, ref)
    rng = np.random.default_rng(1)
    ended = 0
    for _ in range(300):
        a = rng.integers(0, 4, size=n)
        obs, rewards, dones, infos = same.step(a)
        assert rewards.dtype == np.float32
        for i, e in enumerate(singles):
            o, r, te, tr, _ = e.step(int(a[i]))
            assert np.float32(r) == rewards[i] and dones[i] == (te or tr)
            if te or tr:
                assert np.array_equal(infos[i]["terminal_observation"], o)
                assert infos[i]["TimeLimit.truncated"] == (tr and not te)
                o, _ = e.reset()
                ended += 1
            else:
                assert "terminal_observation" not in infos[i]
            assert np.array_equal(obs[i], o)
    assert ended > 20


def test_sb3_vec_env_check():
    pytest.importorskip("stable_baselines3")  # not in CI: brings torch
    from armyant.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env(4, seed=0)
    obs = venv.reset()
    assert obs.shape == (4, 4)
    obs, rewards, dones, infos = venv.step(np.zeros(4, dtype=np.int64))
    assert rewards.shape == (4,) and len(infos) == 4


def test_evaluate_policy_scores_the_hand_coded_rules_and_a_policy_that_stands_still():
    from armyant.sb3 import evaluate_policy

    def rules(obs):
        s3, s2, s1, s0 = (int(b) for b in obs)
        if s3:
            return 1
        if s2:
            return 2
        if s1 and s0:
            return 3
        return 2 if s1 or not s0 else 1

    goal_rate, payoff = evaluate_policy(rules, seeds=range(5))
    assert goal_rate == 1.0 and payoff > 0
    still_rate, still_payoff = evaluate_policy(lambda o: 0, seeds=range(3),
                                               overrides={"environment.max_steps": 20})
    assert still_rate == 0.0 and still_payoff < 0
