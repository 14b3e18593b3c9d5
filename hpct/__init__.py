"""hpct: hierarchical perceptual control, declared in YAML, run on real physics engines.

The Python API (see ``docs/python.md``; every name is imported on first use):

- ``hpct.load(path_or_name, overrides, seed)``: a config file (or packaged config) as a
  runnable :class:`~hpct.experiment.Experiment`; ``.run()`` gives a
  :class:`~hpct.experiment.Result` (metrics, rollout).
- ``hpct.Config(plant=hpct.Plant(...), timing=hpct.Timing(...), levels=[hpct.Level(...)])``:
  the config models built in code (checked as a file is; ``config.to_yaml(path)``).
- ``hpct.Simulation(config, seed=...)``: a run stepped by hand.
- ``hpct.Policy(config)``: a hierarchy as a Gymnasium policy (``hpct.gym``, ``hpct[gym]``).
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

# public name -> (module, attribute)
_LAZY = {
    "Config": ("hpct.config.models", "ExperimentConfig"),
    "Plant": ("hpct.config.models", "PlantConfig"),
    "Timing": ("hpct.config.models", "Timing"),
    "Level": ("hpct.config.models", "LevelConfig"),
    "Controller": ("hpct.config.models", "Controller"),
    "Gains": ("hpct.config.models", "GainsConfig"),
    "Linkage": ("hpct.config.models", "Linkage"),
    "Noise": ("hpct.config.models", "NoiseConfig"),
    "Drive": ("hpct.config.models", "DriveConfig"),
    "Gait": ("hpct.config.models", "Gait"),
    "Steps": ("hpct.config.models", "Steps"),
    "Waypoints": ("hpct.config.models", "Waypoints"),
    "Sine": ("hpct.config.models", "Sine"),
    "SineRef": ("hpct.config.models", "SineRef"),
    "Move": ("hpct.config.models", "Move"),
    "MoveRef": ("hpct.config.models", "MoveRef"),
    "Disturbance": ("hpct.config.models", "DisturbanceConfig"),
    "RandomKicks": ("hpct.config.models", "RandomKicks"),
    "Claim": ("hpct.config.models", "Expectation"),
    "Metrics": ("hpct.config.models", "MetricsConfig"),
    "ConfigError": ("hpct.config.errors", "ConfigError"),
    "Experiment": ("hpct.experiment", "Experiment"),
    "Result": ("hpct.experiment", "Result"),
    "Simulation": ("hpct.experiment", "Simulation"),  # which also lets it take files
    "Tick": ("hpct.tick", "Tick"),
    "Policy": ("hpct.gym.policy", "Policy"),
}

__all__ = ["__version__", "load", *_LAZY]


def __getattr__(name: str) -> Any:
    if name not in _LAZY:
        raise AttributeError(f"module 'hpct' has no attribute {name!r}")
    import importlib

    module, attr = _LAZY[name]
    value = getattr(importlib.import_module(module), attr)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)


def load(path, overrides=None, seed=None, *, text=None):  # type: ignore[no-untyped-def]
    """Load and validate an experiment file; see :func:`hpct.experiment.load`."""
    from hpct.experiment import load as _load

    return _load(path, overrides=overrides, seed=seed, text=text)
