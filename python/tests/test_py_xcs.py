"""armyant.XCSClassifier: the scikit-learn estimator conventions."""

import itertools
import pickle

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.model_selection import KFold, cross_val_score
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import FunctionTransformer

import armyant


def multiplexer(k):
    """Every input of the (k + 2^k)-bit multiplexer with its class."""
    bits = k + 2**k
    X = np.array(list(itertools.product([0, 1], repeat=bits)), dtype=np.uint8)
    addr = X[:, :k] @ (1 << np.arange(k - 1, -1, -1))
    y = X[np.arange(len(X)), k + addr]
    return X, y


def test_learns_the_6_multiplexer():
    X, y = multiplexer(2)
    clf = armyant.XCSClassifier(n_iter=20_000, random_state=1).fit(X, y)
    assert clf.score(X, y) == 1.0
    assert clf.n_features_in_ == 6 and list(clf.classes_) == [0, 1]


def test_string_labels_and_population_records():
    X, y = multiplexer(2)
    labels = np.array(["off", "on"])[y]
    clf = armyant.XCSClassifier(n_iter=20_000, random_state=2).fit(X, labels)
    assert set(clf.predict(X)) <= {"off", "on"}
    assert clf.score(X, labels) == 1.0
    pop = clf.population_
    assert pop and set(pop[0]) >= {"condition", "action", "numerosity", "prediction", "error", "fitness"}
    assert all(len(c["condition"]) == 6 for c in pop)


def test_get_set_params_and_clone():
    clf = armyant.XCSClassifier(n=800, p_hash=0.6, selection="tournament", tau=0.4)
    p = clf.get_params()
    assert p["n"] == 800 and p["p_hash"] == 0.6 and p["selection"] == "tournament"
    clf.set_params(n=1000, beta=0.1)
    assert clf.get_params()["n"] == 1000 and clf.beta == 0.1
    c = clone(clf)
    assert c.get_params() == clf.get_params() and c is not clf
    assert not hasattr(c, "classes_")


def test_same_random_state_same_model_and_fit_restarts():
    X, y = multiplexer(2)
    a = armyant.XCSClassifier(n_iter=3000, random_state=5).fit(X, y)
    b = armyant.XCSClassifier(n_iter=3000, random_state=5).fit(X, y)
    assert a.population_json() == b.population_json()
    a.fit(X, y)  # a second fit starts from scratch
    assert a.population_json() == b.population_json()


def test_partial_fit_continues():
    X, y = multiplexer(2)
    clf = armyant.XCSClassifier(n_iter=2000, random_state=0)
    clf.partial_fit(X, y, classes=[0, 1])
    t = clf._core.time
    clf.partial_fit(X, y)
    assert clf._core.time == 2 * t


def test_pipeline_and_cross_val_score():
    X, y = multiplexer(2)
    pipe = Pipeline([
        ("bits", FunctionTransformer(lambda a: (np.asarray(a) > 0.5).astype(np.uint8))),
        ("xcs", armyant.XCSClassifier(n_iter=20_000, random_state=0)),
    ])
    # shuffled folds: X is in address order, and a fold of one address is unlearnable
    scores = cross_val_score(pipe, X.astype(float), y, cv=KFold(4, shuffle=True, random_state=0))
    assert scores.shape == (4,) and scores.mean() > 0.9


def test_pickle_round_trip_predicts_identically_and_continues_identically():
    X, y = multiplexer(3)
    clf = armyant.XCSClassifier(n_iter=5000, random_state=3, n=800).fit(X, y)
    back = pickle.loads(pickle.dumps(clf))
    assert np.array_equal(back.predict(X), clf.predict(X))
    assert np.array_equal(back.prediction_array(X), clf.prediction_array(X), equal_nan=True)
    assert back.get_params() == clf.get_params()
    clf.partial_fit(X, y)
    back.partial_fit(X, y)
    assert back.population_json() == clf.population_json()


def test_save_and_load_population(tmp_path):
    X, y = multiplexer(2)
    clf = armyant.XCSClassifier(n_iter=20_000, random_state=4).fit(X, y)
    path = tmp_path / "pop.json"
    clf.save_population(path)
    other = armyant.XCSClassifier(n_iter=10, random_state=9).fit(X, y)
    other.load_population(path)
    assert np.array_equal(other.predict(X), clf.predict(X))


def test_bad_input_raises():
    X, y = multiplexer(2)
    with pytest.raises(ValueError, match="0 or 1"):
        armyant.XCSClassifier(n_iter=10).fit(X * 2, y)
    with pytest.raises(ValueError):
        armyant.XCSClassifier(n_iter=10).fit(X, y[:-1])
    with pytest.raises(ValueError, match="2 classes"):
        armyant.XCSClassifier(n_iter=10).fit(X, np.zeros(len(X)))
    with pytest.raises(ValueError, match="n_iter"):
        armyant.XCSClassifier(n_iter=-1).fit(X, y)
    with pytest.raises(ValueError, match="selection"):
        armyant.XCSClassifier(n_iter=10, selection="best").fit(X, y)
    clf = armyant.XCSClassifier(n_iter=10).fit(X, y)
    with pytest.raises(ValueError, match="features"):
        clf.predict(X[:, :5])
    with pytest.raises(ValueError, match="not among classes_"):
        clf.partial_fit(X, y + 5)
    from sklearn.exceptions import NotFittedError

    with pytest.raises(NotFittedError):
        armyant.XCSClassifier().predict(X)


class Corridor:
    """A Gymnasium corridor: Discrete(8) cells, actions 0 left / 1 right,
    reward 1 on reaching cell 7 (terminated), truncated after 30 steps."""

    def __init__(self):
        import gymnasium

        self.observation_space = gymnasium.spaces.Discrete(8)
        self.action_space = gymnasium.spaces.Discrete(2)
        self._rng = np.random.default_rng(0)

    def reset(self, seed=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self.s, self.t = int(self._rng.integers(0, 7)), 0
        return self.s, {}

    def step(self, a):
        self.s = max(0, self.s - 1) if a == 0 else self.s + 1
        self.t += 1
        if self.s == 7:
            return self.s, 1.0, True, False, {}
        return self.s, 0.0, False, self.t >= 30, {}


def test_multi_step_xcs_learns_a_corridor():
    agent = armyant.XCS(random_state=1, n=200, p_hash=0.0, gamma=0.71)
    agent.learn(Corridor(), episodes=400, seed=0)
    assert [agent.predict(s) for s in range(7)] == [1] * 7
    assert agent.population_


def test_multi_step_xcs_refuses_other_spaces_and_bad_bits():
    import gymnasium

    with pytest.raises(TypeError, match="MultiBinary or Discrete"):
        armyant.XCS().learn(gymnasium.make("CartPole-v1"), episodes=1)
    from armyant._native import XcsCore

    core = XcsCore("{}", 3, 2, 0)
    with pytest.raises(ValueError, match="bits"):
        core.act([0, 1], True)
    with pytest.raises(ValueError):
        core.reward(1.0)  # no action pending


def test_qlcs_table_learns_the_corridor():
    lcs = armyant.LCS(credit={"type": "qlcs", "alpha": 0.5, "gamma": 0.9, "convention": "reward"},
                      table=True, random_state=0, initial_strength=0.0,
                      selection={"type": "epsilon_greedy", "epsilon": 0.2})
    lcs.learn(Corridor(), episodes=300, seed=0)
    assert [lcs.predict(s) for s in range(7)] == [1] * 7
    assert lcs.value(6, 1) > lcs.value(6, 0)


def test_lcs_bad_settings_raise():
    with pytest.raises(ValueError, match="credit"):
        armyant.LCS(credit={"type": "nope"}).learn(Corridor(), episodes=1)
    with pytest.raises(ValueError, match="unknown LCS parameter"):
        armyant.LCS(speed=3).learn(Corridor(), episodes=1)
