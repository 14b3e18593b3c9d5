"""Named plants, found by ``backend`` and ``model`` without importing physics engines.

Each entry points at a module-level :class:`PlantSpec`; the spec's module must not
import its engine at import time (the plant class imports it when built).
"""

from __future__ import annotations

import difflib
import importlib
from functools import cache

from hpct.backends.base import Plant, PlantSpec

# backend -> model -> "module:ATTRIBUTE" of the PlantSpec
_ENTRIES: dict[str, dict[str, str]] = {
    "linear": {
        "point_mass": "hpct.backends.linear:POINT_MASS",
        "two_leg": "hpct.backends.linear:TWO_LEG",
    },
    "pymunk": {
        "arm": "hpct.backends.pymunk_arm:SPEC",
        "biped2d": "hpct.backends.pymunk_biped:SPEC",
        "cartpole": "hpct.backends.pymunk_cartpole:CARTPOLE",
    },
    "pybullet": {"legged": "hpct.backends.pybullet_legged:SPEC"},
}


class UnknownPlant(LookupError):
    """Raised with a message that names the closest known backend or model."""


def _load(ref: str) -> object:
    module, _, attr = ref.partition(":")
    return getattr(importlib.import_module(module), attr)


def did_you_mean(word: str, choices: list[str] | tuple[str, ...]) -> str:
    """' (did you mean 'x'?)' for the closest choice, or '' if none is close."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def backends() -> list[str]:
    return sorted(_ENTRIES)


def models(backend: str) -> list[str]:
    return sorted(_ENTRIES.get(backend, {}))


@cache
def get_spec(backend: str, model: str) -> PlantSpec:
    if backend not in _ENTRIES:
        raise UnknownPlant(
            f"unknown backend {backend!r}{did_you_mean(backend, backends())}; "
            f"known: {', '.join(backends())}"
        )
    if model not in _ENTRIES[backend]:
        raise UnknownPlant(
            f"backend {backend!r} has no model {model!r}"
            f"{did_you_mean(model, models(backend))}; known: {', '.join(models(backend))}"
        )
    spec = _load(_ENTRIES[backend][model])
    assert isinstance(spec, PlantSpec)
    return spec


def all_specs() -> list[PlantSpec]:
    return [get_spec(b, m) for b in backends() for m in models(b)]


def plant_class(spec: PlantSpec) -> type[Plant]:
    """Import the plant's simulation class (and with it, its engine)."""
    cls = _load(spec.factory)
    assert isinstance(cls, type) and issubclass(cls, Plant)
    return cls
