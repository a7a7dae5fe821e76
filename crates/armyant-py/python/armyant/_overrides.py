"""Overrides as the CLI's ``--set key.path=value`` strings."""

import json
import math
import numbers


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        f = float(v)
        if not math.isfinite(f):
            return {math.inf: "inf", -math.inf: "-inf"}.get(f, "nan")
        return repr(f)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string
    raise TypeError(
        f"override value {v!r} of type {type(v).__name__}: use a bool, number or str "
        "(or a 'key.path=value' string with TOML syntax)"
    )


def to_sets(overrides):
    """``None`` | ``{"key.path": value}`` | ``["key.path=value", ...]`` →
    ``["key.path=value", ...]``."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        out = []
        for k, v in overrides.items():
            if not isinstance(k, str):
                raise TypeError(f"override key {k!r} must be a str such as 'environment.max_steps'")
            out.append(f"{k}={_toml_value(v)}")
        return out
    if isinstance(overrides, str):
        return [overrides]
    out = []
    for s in overrides:
        if not isinstance(s, str):
            raise TypeError(f"override {s!r} must be a 'key.path=value' str")
        out.append(s)
    return out
