"""XCS (armyant-xcs, Butz & Wilson 2001) as a scikit-learn classifier."""

import json

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.multiclass import unique_labels
from sklearn.utils.validation import check_is_fitted, validate_data

from armyant._native import LcsCore, XcsCore

# The estimator parameters that are XcsParams fields, with their defaults
# (crates/armyant-xcs/src/params.rs).
_XCS_FIELDS = (
    "n", "beta", "alpha", "epsilon_0", "nu", "gamma", "theta_ga", "chi", "mu",
    "theta_del", "delta", "theta_sub", "p_hash", "p_i", "epsilon_i", "f_i",
    "theta_mna", "do_ga_subsumption", "do_action_set_subsumption",
    "fitness_reduction", "error_before_prediction", "error_reduction",
)


class XCSClassifier(ClassifierMixin, BaseEstimator):
    """XCS on bit features as a single-step classifier.

    Each training problem is a row drawn uniformly (with replacement) from
    ``X``; XCS explores an action (a class) and is rewarded ``reward`` when
    it is the row's class, else 0. ``fit`` runs ``n_iter`` problems from a
    fresh population; ``partial_fit`` runs ``n_iter`` more on the current
    one. ``predict`` takes the best action of the prediction array (ties to
    the lower class index; a row no classifier matches gets the most
    frequent training class) and changes nothing.

    ``X`` must hold 0/1. The parameters named as in Butz & Wilson (2001)
    are ``XcsParams``'s; ``selection`` is ``"roulette"`` or
    ``"tournament"`` (with ``tau``), ``crossover`` ``"two_point"`` or
    ``"uniform"``. ``population_`` lists the macro-classifiers as records;
    ``save_population`` / ``load_population`` use armyant's JSON format
    (``armyant-xcs population v1``), and pickling goes through it together
    with the exact state of the random stream.
    """

    def __init__(
        self,
        n_iter=10_000,
        reward=1.0,
        random_state=0,
        n=400,
        beta=0.2,
        alpha=0.1,
        epsilon_0=0.01,
        nu=5.0,
        gamma=0.71,
        theta_ga=25,
        chi=0.8,
        mu=0.04,
        theta_del=20,
        delta=0.1,
        theta_sub=20,
        p_hash=0.33,
        p_i=0.0,
        epsilon_i=0.0,
        f_i=0.01,
        theta_mna=0,
        do_ga_subsumption=True,
        do_action_set_subsumption=True,
        selection="roulette",
        tau=0.4,
        crossover="two_point",
        fitness_reduction=0.1,
        error_before_prediction=True,
        error_reduction=1.0,
    ):
        self.n_iter = n_iter
        self.reward = reward
        self.random_state = random_state
        self.n = n
        self.beta = beta
        self.alpha = alpha
        self.epsilon_0 = epsilon_0
        self.nu = nu
        self.gamma = gamma
        self.theta_ga = theta_ga
        self.chi = chi
        self.mu = mu
        self.theta_del = theta_del
        self.delta = delta
        self.theta_sub = theta_sub
        self.p_hash = p_hash
        self.p_i = p_i
        self.epsilon_i = epsilon_i
        self.f_i = f_i
        self.theta_mna = theta_mna
        self.do_ga_subsumption = do_ga_subsumption
        self.do_action_set_subsumption = do_action_set_subsumption
        self.selection = selection
        self.tau = tau
        self.crossover = crossover
        self.fitness_reduction = fitness_reduction
        self.error_before_prediction = error_before_prediction
        self.error_reduction = error_reduction

    # -- engine --------------------------------------------------------------

    def _params_json(self):
        ints = ("n", "theta_ga", "theta_del", "theta_sub", "theta_mna")
        bools = ("do_ga_subsumption", "do_action_set_subsumption", "error_before_prediction")
        p = {}
        for k in _XCS_FIELDS:
            v = getattr(self, k)
            try:
                p[k] = int(v) if k in ints else bool(v) if k in bools else float(v)
            except (TypeError, ValueError):
                raise ValueError(f"XCS parameter {k} must be a number, got {v!r}") from None
        if any(getattr(self, k) < 0 for k in ints):
            raise ValueError(f"XCS parameters {', '.join(ints)} must be non-negative")
        if self.selection == "roulette":
            p["selection"] = "Roulette"
        elif self.selection == "tournament":
            p["selection"] = {"Tournament": {"tau": float(self.tau)}}
        else:
            raise ValueError(f"selection must be 'roulette' or 'tournament', got {self.selection!r}")
        crossovers = {"two_point": "TwoPoint", "uniform": "Uniform"}
        if self.crossover not in crossovers:
            raise ValueError(f"crossover must be 'two_point' or 'uniform', got {self.crossover!r}")
        p["crossover"] = crossovers[self.crossover]
        return json.dumps(p)

    def _seed(self):
        rs = self.random_state
        if rs is None:
            return int(np.random.SeedSequence().generate_state(1, dtype=np.uint64)[0])
        if isinstance(rs, (bool, np.bool_)) or not isinstance(rs, (int, np.integer)):
            raise ValueError(f"random_state must be an int or None, got {rs!r}")
        if rs < 0:
            raise ValueError(f"random_state must be non-negative, got {rs}")
        return int(rs)

    @staticmethod
    def _bits(X):
        X = np.asarray(X)
        if X.size and not np.isin(X, (0, 1)).all():
            raise ValueError("XCSClassifier needs binary features: every value of X must be 0 or 1")
        return np.ascontiguousarray(X, dtype=np.uint8)

    def _check_n_iter(self):
        if isinstance(self.n_iter, bool) or not isinstance(self.n_iter, (int, np.integer)) or self.n_iter < 0:
            raise ValueError(f"n_iter must be a non-negative int, got {self.n_iter!r}")
        return int(self.n_iter)

    def _encode(self, y):
        idx = np.searchsorted(self.classes_, y)
        idx = np.clip(idx, 0, len(self.classes_) - 1)
        if not np.all(self.classes_[idx] == y):
            unknown = np.setdiff1d(y, self.classes_)
            raise ValueError(f"y has labels {unknown.tolist()} not among classes_ {self.classes_.tolist()}")
        return np.ascontiguousarray(idx, dtype=np.int64)

    def _start(self, X, classes):
        self.classes_ = np.asarray(classes)
        if len(self.classes_) < 2:
            raise ValueError("XCSClassifier needs at least 2 classes")
        self._core = XcsCore(self._params_json(), X.shape[1], len(self.classes_), self._seed())
        self._counts = np.zeros(len(self.classes_), dtype=np.int64)

    def _train(self, X, y):
        n = self._check_n_iter()
        Xb = self._bits(X)
        yi = self._encode(y)
        np.add.at(self._counts, yi, 1)
        self._core.train(Xb, yi, n, float(self.reward))
        return self

    # -- scikit-learn API ------------------------------------------------------

    def fit(self, X, y):
        X, y = validate_data(self, X, y, dtype=None)
        self._start(X, unique_labels(y))
        return self._train(X, y)

    def partial_fit(self, X, y, classes=None):
        first = not hasattr(self, "_core")
        X, y = validate_data(self, X, y, dtype=None, reset=first)
        if first:
            self._start(X, unique_labels(y) if classes is None else unique_labels(classes))
        return self._train(X, y)

    def prediction_array(self, X):
        """XCS's prediction array for each row: shape (n_samples, n_classes),
        NaN where no classifier matches with that class."""
        check_is_fitted(self, "_core")
        X = validate_data(self, X, dtype=None, reset=False)
        return self._core.predictions(self._bits(X))

    def predict(self, X):
        pa = self.prediction_array(X)
        masked = np.where(np.isnan(pa), -np.inf, pa)
        idx = np.argmax(masked, axis=1)
        none = np.isneginf(masked).all(axis=1)
        idx[none] = int(np.argmax(self._counts))
        return self.classes_[idx]

    # -- the population ---------------------------------------------------------

    @property
    def population_(self):
        """The macro-classifiers: condition, action (class index),
        numerosity, prediction, error, fitness, experience, time_stamp,
        action_set_size."""
        check_is_fitted(self, "_core")
        return json.loads(self._core.to_json())["classifiers"]

    def population_json(self):
        check_is_fitted(self, "_core")
        return self._core.to_json()

    def save_population(self, path):
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.population_json())

    def load_population(self, path):
        """Replaces the population with a saved one (same bits and classes)."""
        check_is_fitted(self, "_core")
        with open(path, encoding="utf-8") as f:
            self._core.load_json(f.read())
        return self

    # -- pickling through the JSON population -------------------------------

    def __getstate__(self):
        state = self.__dict__.copy()
        core = state.pop("_core", None)
        if core is not None:
            state["_population_json"] = core.to_json()
            state["_rng_state"] = core.rng_state()
        return state

    def __setstate__(self, state):
        state = dict(state)
        pop = state.pop("_population_json", None)
        rng = state.pop("_rng_state", None)
        self.__dict__.update(state)
        if pop is not None:
            self._core = XcsCore(self._params_json(), self.n_features_in_, len(self.classes_), 0)
            self._core.load_json(pop)
            self._core.set_rng_state(*rng)


def _obs_bits(space):
    """A function observation -> 0/1 bits for a MultiBinary or Discrete space."""
    from gymnasium import spaces

    if isinstance(space, spaces.MultiBinary):
        n = int(np.prod(space.shape))
        return n, lambda o: np.asarray(o, dtype=np.uint8).reshape(-1).tolist()
    if isinstance(space, spaces.Discrete):
        n = max(1, int(space.n - 1).bit_length())
        return n, lambda o: [(int(o) - int(space.start)) >> (n - 1 - i) & 1 for i in range(n)]
    raise TypeError(f"armyant.XCS needs MultiBinary or Discrete observations, not {space}")


def _discrete_env(env, who):
    """``env``'s observation bits and encoder (see ``_obs_bits``), its number
    of actions and first action; a ``TypeError`` naming ``armyant.<who>``
    unless the action space is ``Discrete``."""
    from gymnasium import spaces

    if not isinstance(env.action_space, spaces.Discrete):
        raise TypeError(f"armyant.{who} needs a Discrete action space, not {env.action_space}")
    bits, encode = _obs_bits(env.observation_space)
    return bits, encode, int(env.action_space.n), int(env.action_space.start)


def _episodes(core, env, episodes, seed, max_steps, encode, to_env, close):
    """Runs ``episodes`` exploring episodes of ``core`` on ``env`` (``seed``
    seeds the first reset): ``to_env`` maps the core's action to the env's,
    every reward goes to the core, and ``close(terminated)`` ends an episode
    that terminated, was truncated or reached ``max_steps``. Returns each
    episode's return."""
    returns = []
    for e in range(int(episodes)):
        obs, _ = env.reset(seed=None if seed is None or e > 0 else seed)
        total, steps = 0.0, 0
        while True:
            a = core.act(encode(obs), True)
            obs, r, terminated, truncated, _ = env.step(to_env(a))
            core.reward(float(r))
            total += r
            steps += 1
            if terminated or truncated or (max_steps is not None and steps >= max_steps):
                close(terminated)
                break
        returns.append(total)
    return returns


class XCS:
    """Multi-step XCS (armyant-xcs; Butz & Wilson 2001) for a Gymnasium env
    with ``MultiBinary`` or ``Discrete`` observations (a Discrete state is
    coded in binary) and a ``Discrete`` action space.

    ``learn(env, episodes)`` runs explore episodes: every step a random
    action of the prediction array, the discounted update
    ``r + γ·max PA`` of the previous action set, the niche GA; a
    ``terminated`` episode updates its last action set with the last
    reward alone, a ``truncated`` one drops that update (the state was not
    terminal). ``predict(obs)`` is the greedy action (exploit, no
    learning). Parameters as :class:`XCSClassifier`'s (``gamma`` matters
    here); ``random_state`` seeds XCS's stream, ``learn(seed=s)`` the env.
    """

    def __init__(self, random_state=0, **params):
        self.random_state = random_state
        self.params = params
        self._core = None

    def _build(self, env):
        self._bits, self._encode, self._actions, self._start = _discrete_env(env, "XCS")
        est = XCSClassifier(random_state=self.random_state, **self.params)
        self._core = XcsCore(est._params_json(), self._bits, self._actions, est._seed())

    def learn(self, env, episodes, seed=None, max_steps=None):
        """Explore episodes; returns each episode's return."""
        if self._core is None:
            self._build(env)
        core = self._core

        def close(terminated):
            if terminated:
                core.end_episode()
            else:  # truncated: the last state was not terminal, drop its update
                core.interrupt_episode()

        return _episodes(core, env, episodes, seed, max_steps, self._encode,
                         lambda a: a + self._start, close)

    def predict(self, obs):
        """The greedy action for one observation (changes nothing)."""
        if self._core is None:
            raise RuntimeError("call learn() first")
        x = np.asarray([self._encode(obs)], dtype=np.uint8)
        pa = self._core.predictions(x)[0]
        if np.isnan(pa).all():
            return self._start
        return int(np.nanargmax(pa)) + self._start

    @property
    def population_(self):
        if self._core is None:
            raise RuntimeError("call learn() first")
        return json.loads(self._core.to_json())["classifiers"]

    def save_population(self, path):
        """Writes the population in armyant-xcs's JSON format (what
        ``armyant robot animat --xcs PATH`` runs on a robot)."""
        if self._core is None:
            raise RuntimeError("call learn() first")
        with open(path, "w", encoding="utf-8") as f:
            f.write(self._core.to_json())

    def load_population(self, path, env):
        """Replaces the population with a saved one for ``env``'s spaces."""
        if self._core is None:
            self._build(env)
        with open(path, encoding="utf-8") as f:
            self._core.load_json(f.read())


class LCS:
    """The strength-based classifier system or QLCS (armyant-lcs
    ``LcsLearner``) over a Gymnasium env with ``MultiBinary`` or ``Discrete``
    observations and a ``Discrete`` action space (``2**k`` actions are
    coded in ``k`` action bits; actions beyond ``n`` are clipped to the
    space).

    ``credit``: a dict as in scenario files, e.g. ``{"type":
    "reward_distribution", "w_pen": 0.0}``, ``{"type": "bucket_brigade",
    "head_tax": 0.0, "bid_tax": 0.0}`` or ``{"type": "qlcs", "alpha": 0.2,
    "gamma": 0.9, "convention": "reward"}``; ``discovery``: ``{"type":
    "none"}`` or ``{"type": "ga", "period": 50, "crossover": 0.5,
    "mutation": 0.1}``. ``table=True`` starts from the complete rule table
    (one rule per input–action pair), else from ``population`` random
    rules. Other keyword arguments are ``LcsParams`` fields
    (``population``, ``bid_coefficient``, ``initial_strength``,
    ``selection={"type": "roulette"}``, ...). An episode that ends either
    way calls the learner's ``end_episode``.
    """

    def __init__(self, credit=None, discovery=None, table=False, random_state=0, **params):
        self.credit = credit if credit is not None else {"type": "reward_distribution", "w_pen": 0.0}
        self.discovery = discovery if discovery is not None else {"type": "none"}
        self.table = bool(table)
        self.random_state = random_state
        self.params = params
        self._core = None

    def _build(self, env):
        self._bits, self._encode, self._n, self._start = _discrete_env(env, "LCS")
        action_bits = max(1, (self._n - 1).bit_length())
        seed = XCSClassifier(random_state=self.random_state)._seed()
        self._core = LcsCore(self._bits, action_bits, json.dumps(self.params), json.dumps(self.credit),
                             json.dumps(self.discovery), self.table, seed)

    def _action(self, a):
        return min(int(a), self._n - 1) + self._start

    def learn(self, env, episodes, seed=None, max_steps=None):
        """Learning episodes; returns each episode's return."""
        if self._core is None:
            self._build(env)
        core = self._core
        return _episodes(core, env, episodes, seed, max_steps, self._encode, self._action,
                         lambda _terminated: core.end_episode())

    def value(self, obs, action):
        """The learner's value of ``action`` in ``obs`` (None if no rule covers it)."""
        if self._core is None:
            raise RuntimeError("call learn() first")
        return self._core.value(self._encode(obs), int(action) - self._start)

    def predict(self, obs):
        """The action of highest value (for QLCS with ``convention="cost"``, lowest)."""
        vals = [self.value(obs, a + self._start) for a in range(self._n)]
        known = [(v, a) for a, v in enumerate(vals) if v is not None]
        if not known:
            return self._start
        cost = self.credit.get("type") == "qlcs" and self.credit.get("convention", "cost") == "cost"
        v, a = (min if cost else max)(known, key=lambda t: (t[0], -t[1]))
        return a + self._start
