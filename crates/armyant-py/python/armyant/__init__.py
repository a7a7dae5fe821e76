"""armyant from Python.

Gymnasium environments of the seeds' tasks built from armyant scenarios
(validated exactly as ``armyant validate``), a native vector environment
stepped in Rust, and XCS as a scikit-learn estimator.

>>> import armyant, gymnasium
>>> env = gymnasium.make("armyant/Animat-v0")          # or armyant.make("animat")
>>> obs, info = env.reset(seed=1)
"""

from armyant._native import ScenarioError, shipped
from armyant._native import validate as _validate
from armyant._overrides import to_sets as _to_sets
from armyant.runs import Run, load_run, run

__all__ = [
    "ScenarioError",
    "AnimatEnv",
    "AnimatVectorEnv",
    "CartPoleEnv",
    "LabmateEnv",
    "DockingEnv",
    "XCSClassifier",
    "XCS",
    "LCS",
    "make",
    "validate",
    "shipped",
    "run",
    "load_run",
    "Run",
]


def validate(scenario, overrides=None):
    """Loads and checks a scenario as ``armyant validate --set ...`` does;
    returns the resolved TOML. Raises :class:`ScenarioError` with the CLI's
    message."""
    return _validate(str(scenario), _to_sets(overrides))


def make(name_or_path="animat", overrides=None, **kwargs):
    """The single-agent environment of a scenario (a shipped name such as
    ``"animat"`` / ``"animat-lab"``, or a path to a scenario file), with
    ``overrides`` as a dict ``{"environment.max_steps": 200}`` or a list of
    ``"key.path=value"`` strings."""
    from armyant.envs import AnimatEnv

    return AnimatEnv(scenario=str(name_or_path), overrides=overrides, **kwargs)


# Lazy attributes: gymnasium and scikit-learn are imported only when used.
_LAZY = {
    "AnimatEnv": "armyant.envs",
    "DockingEnv": "armyant.envs",
    "LabmateEnv": "armyant.envs",
    "CartPoleEnv": "armyant.envs",
    "CaveEnv": "armyant.envs",
    "CourseEnv": "armyant.envs",
    "AnimatVectorEnv": "armyant.vector",
    "XCSClassifier": "armyant.sklearn",
    "XCS": "armyant.sklearn",
    "LCS": "armyant.sklearn",
}


def __getattr__(name):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'armyant' has no attribute {name!r}")
    import importlib

    return getattr(importlib.import_module(module), name)


def _register():
    try:
        import gymnasium
    except ImportError:  # pragma: no cover - gymnasium is a dependency
        return
    for env_id, scenario in (
        ("armyant/Animat-v0", "animat"),
        ("armyant/AnimatLab-v0", "animat-lab"),
    ):
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id,
                entry_point="armyant.envs:AnimatEnv",
                vector_entry_point="armyant.vector:AnimatVectorEnv",
                kwargs={"scenario": scenario},
            )
    if "armyant/Docking-v0" not in gymnasium.registry:
        gymnasium.register(id="armyant/Docking-v0", entry_point="armyant.envs:DockingEnv",
                           kwargs={"scenario": "docking"})
    if "armyant/Labmate-v0" not in gymnasium.registry:
        gymnasium.register(id="armyant/Labmate-v0", entry_point="armyant.envs:LabmateEnv",
                           kwargs={"scenario": "labmate-ideal"})
    if "armyant/Cave-v0" not in gymnasium.registry:
        gymnasium.register(id="armyant/Cave-v0", entry_point="armyant.envs:CaveEnv",
                           kwargs={"scenario": "ssx-fuzzy"})
    for env_id, scenario in (("armyant/CourseCalvin-v0", "course-calvin"), ("armyant/CourseBob-v0", "course-bob")):
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="armyant.envs:CourseEnv", kwargs={"scenario": scenario})
    for env_id, continuous in (("armyant/CartPole-v0", False), ("armyant/CartPoleContinuous-v0", True)):
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id,
                entry_point="armyant.envs:CartPoleEnv",
                kwargs={"scenario": "cartpole-qprs", "continuous": continuous},
            )


_register()
