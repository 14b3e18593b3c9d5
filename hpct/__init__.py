"""hpct: hierarchical perceptual control, declared in YAML, run on real physics engines."""

from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["__version__", "load"]


def load(path, overrides=None, seed=None, *, text=None):  # type: ignore[no-untyped-def]
    """Load and validate an experiment file; see :func:`hpct.experiment.load`."""
    from hpct.experiment import load as _load

    return _load(path, overrides=overrides, seed=seed, text=text)
