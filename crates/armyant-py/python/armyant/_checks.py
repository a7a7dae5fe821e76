"""Input checks shared by the environments: clear Python exceptions."""

import numbers

import numpy as np

_U64 = 2**64


def seed(s):
    """A reset seed: None or an int in [0, 2**64)."""
    if s is None:
        return None
    if isinstance(s, (bool, np.bool_)) or not isinstance(s, numbers.Integral):
        raise TypeError(f"seed must be an int in [0, 2**64) or None, not {type(s).__name__}")
    s = int(s)
    if not 0 <= s < _U64:
        raise ValueError(f"seed must be in [0, 2**64), got {s}")
    return s


def discrete_action(a, n):
    """One Discrete(n) action: an int or a 0-d integer array."""
    if isinstance(a, np.ndarray):
        if a.shape != ():
            raise ValueError(f"action must be a scalar in Discrete({n}), got an array of shape {a.shape}")
        a = a[()]
    if isinstance(a, (bool, np.bool_)) or not isinstance(a, numbers.Integral):
        raise TypeError(f"action must be an int in Discrete({n}), not {type(a).__name__} {a!r}")
    a = int(a)
    if not 0 <= a < n:
        raise ValueError(f"action {a} is outside Discrete({n})")
    return a


def discrete_actions(actions, num_envs, n):
    """A batch of Discrete(n) actions as a contiguous int64 array of shape (num_envs,)."""
    a = np.asarray(actions)
    if a.shape != (num_envs,):
        raise ValueError(f"actions must have shape ({num_envs},), got {a.shape}")
    if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.integer):
        raise TypeError(f"actions must be integers in Discrete({n}), got dtype {a.dtype}")
    a = np.ascontiguousarray(a, dtype=np.int64)
    bad = (a < 0) | (a >= n)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"action {int(a[i])} of environment {i} is outside Discrete({n})")
    return a
