"""Named plants, found by ``backend`` and ``model`` without importing physics engines.

Plants come from three places: the built-in table below (``module:ATTRIBUTE`` of each
module-level :class:`PlantSpec`), :func:`register` calls, and the ``hpct.plants`` entry
points of installed packages (each names a spec: ``spring = "my_plants.spring:SPEC"``;
see docs/plants.md). A spec's module must not import its engine at import time (the plant
class imports it when built). Each spec is checked when it is registered or first looked
up, so a bad one fails at ``hpct validate`` with a message, not at its first run.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
import re
import sys
from typing import Any

from hpct.backends.base import Plant, PlantParams, PlantSpec
from hpct.plugins import EntryPoints
from hpct.suggest import did_you_mean  # also importable from here, as before

ENTRY_POINT_GROUP = "hpct.plants"
_plugins = EntryPoints(ENTRY_POINT_GROUP, lambda ep: register(ep.load()))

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
    "pybullet": {"legged": "hpct.backends.legged.plant:SPEC",
                 "urdf": "hpct.backends.legged.plant:URDF_SPEC"},
}

# backend -> "module:FUNCTION" (model -> PlantSpec, ValueError for a bad name) and the
# models `hpct list` shows: a family of plants that takes any model of its backend (a
# gymnasium env id); the function is engine-free, like a spec's module
_FAMILIES: dict[str, tuple[str, tuple[str, ...]]] = {
    "gymnasium": ("hpct.backends.gymnasium:spec", (
        "CartPole-v1", "MountainCarContinuous-v0", "LunarLanderContinuous-v3",
        "LunarLander-v3", "BipedalWalker-v3", "Ant-v5")),
}

_BUILTIN_MODULES = frozenset(ref.partition(":")[0] for entries in _ENTRIES.values()
                             for ref in entries.values()) | frozenset(
    ref.partition(":")[0] for ref, _ in _FAMILIES.values())

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*")
_FACTORY = re.compile(r"[A-Za-z_][\w.]*:[A-Za-z_][\w.]*")

_builtin: dict[tuple[str, str], PlantSpec[Any]] = {}  # loaded built-in specs
_registered: dict[tuple[str, str], PlantSpec[Any]] = {}  # register() and entry points


class UnknownPlant(LookupError):
    """Raised with a message that names the closest known backend or model."""


class InvalidPlant(UnknownPlant):
    """A plant spec that cannot be registered, or whose class cannot be built (an
    UnknownPlant, so that config validation reports it where it reports a missing plant)."""


def _load(ref: str) -> object:
    module, _, attr = ref.partition(":")
    obj: object = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


# ------------------------------------------------------------------ checking and registering


def check_spec(spec: object) -> None:
    """Raise :class:`InvalidPlant` unless ``spec`` is a usable :class:`PlantSpec`: names,
    a parameter model whose defaults validate, and a ``module:Class`` factory that exists
    (looked up without importing an engine: the class is checked only if its module is
    already imported, otherwise only that the module can be found)."""
    if not isinstance(spec, PlantSpec):
        raise InvalidPlant(f"{spec!r} is not a PlantSpec")
    for what, name in (("backend", spec.backend), ("model", spec.model)):
        if not isinstance(name, str) or not _NAME.fullmatch(name):
            raise InvalidPlant(f"plant {what} {name!r} must be a name (letters, digits, _ -)")
    key = spec.key
    if not (isinstance(spec.params, type) and issubclass(spec.params, PlantParams)):
        raise InvalidPlant(f"{key}: params must be a PlantParams subclass")
    try:
        spec.params()
    except Exception as exc:  # whatever fails, the plant author has to fix it
        raise InvalidPlant(f"{key}: every parameter needs a valid default ({exc})") from None
    if not callable(spec.describe):
        raise InvalidPlant(f"{key}: describe must be a function of the parameters")
    if not isinstance(spec.factory, str) or not _FACTORY.fullmatch(spec.factory):
        raise InvalidPlant(f"{key}: factory {spec.factory!r} must be 'module:Class'")
    module, _, _ = spec.factory.partition(":")
    if module in sys.modules:
        plant_class(spec)
    else:
        try:
            found = importlib.util.find_spec(module)
        except (ImportError, ValueError):
            found = None
        if found is None:
            raise InvalidPlant(f"{key}: factory module {module!r} not found")


def register(spec: PlantSpec[Any], *, replace: bool = False) -> PlantSpec[Any]:
    """Add a plant (checked with :func:`check_spec`) so configs can name it; returns it.

    A built-in plant cannot be replaced; another registered one only with ``replace``."""
    check_spec(spec)
    key = (spec.backend, spec.model)
    if spec.model in _ENTRIES.get(spec.backend, {}) or spec.backend in _FAMILIES:
        raise InvalidPlant(f"{spec.key} is a built-in plant")
    if spec.factory.partition(":")[0] in _BUILTIN_MODULES:
        raise InvalidPlant(f"{spec.key}: factory {spec.factory!r} is a built-in plant's module "
                           "(subclass its class in a module of your own)")
    old = _registered.get(key)
    if old is not None and old is not spec and not replace:
        raise InvalidPlant(f"{spec.key} is already registered (factory {old.factory})")
    _registered[key] = spec
    return spec


def unregister(backend: str, model: str) -> None:
    """Remove a plant added with :func:`register` (no error if it is not there)."""
    _registered.pop((backend, model), None)


def broken_entry_points() -> dict[str, str]:
    """Entry points of ``hpct.plants`` that could not be registered, with the reason."""
    _plugins.discover()
    return dict(_plugins.broken)


# ------------------------------------------------------------------ looking up


def _keys() -> dict[str, list[str]]:
    _plugins.discover()
    out = {b: list(ms) for b, ms in _ENTRIES.items()}
    out.update({b: list(shown) for b, (_, shown) in _FAMILIES.items()})
    for backend, model in _registered:
        out.setdefault(backend, []).append(model)
    return out


def backends() -> list[str]:
    return sorted(_keys())


def models(backend: str) -> list[str]:
    return sorted(_keys().get(backend, []))


def get_spec(backend: str, model: str) -> PlantSpec[Any]:
    ref = _ENTRIES.get(backend, {}).get(model)
    if ref is not None:
        spec = _builtin.get((backend, model))
        if spec is None:
            loaded = _load(ref)
            check_spec(loaded)
            assert isinstance(loaded, PlantSpec)
            spec = _builtin[(backend, model)] = loaded
        return spec
    if backend in _FAMILIES:
        return _family_spec(backend, model)
    _plugins.discover()
    found = _registered.get((backend, model))
    if found is not None:
        return found
    broken = "".join(f"; entry point {n!r} failed: {why}" for n, why in _plugins.broken.items())
    if backend not in backends():
        raise UnknownPlant(
            f"unknown backend {backend!r}{did_you_mean(backend, backends())}; "
            f"known: {', '.join(backends())}{broken}"
        )
    raise UnknownPlant(
        f"backend {backend!r} has no model {model!r}"
        f"{did_you_mean(model, models(backend))}; known: {', '.join(models(backend))}{broken}"
    )


def _family_spec(backend: str, model: str) -> PlantSpec[Any]:
    spec = _builtin.get((backend, model))
    if spec is None:
        try:
            made = _load(_FAMILIES[backend][0])(model)  # type: ignore[operator]
        except ValueError as exc:
            raise UnknownPlant(str(exc)) from None
        assert isinstance(made, PlantSpec)
        spec = _builtin[(backend, model)] = made
    return spec


def all_specs() -> list[PlantSpec[Any]]:
    """Every plant: built-in, registered and from entry points."""
    return [get_spec(b, m) for b in backends() for m in models(b)]


def plant_class(spec: PlantSpec[Any]) -> type[Plant[Any]]:
    """Import the plant's simulation class (and with it, its engine)."""
    try:
        cls = _load(spec.factory)
    except (ImportError, AttributeError) as exc:
        raise InvalidPlant(f"{spec.key}: factory {spec.factory!r} cannot be loaded: {exc}") from exc
    if not (isinstance(cls, type) and issubclass(cls, Plant)):
        raise InvalidPlant(f"{spec.key}: factory {spec.factory!r} is not a Plant subclass")
    if cls.default_spec is None and spec.backend not in _FAMILIES \
            and spec.factory == f"{cls.__module__}:{cls.__qualname__}":
        cls.default_spec = spec  # a class of one spec knows it, built directly or not
    return cls


def make_plant(spec: PlantSpec[Any], params: PlantParams, physics_dt: float, *,
               gui: bool = False) -> Plant[Any]:
    """The plant of ``spec``, built with these parameters (its engine imported now). A
    class of one spec is built as ``cls(params, physics_dt, gui=gui)`` (a plug-in's
    ``__init__`` need not take ``spec``); a family's class is handed ``spec=``."""
    cls = plant_class(spec)
    if cls.default_spec is spec:
        return cls(params, physics_dt, gui=gui)
    return cls(params, physics_dt, spec=spec, gui=gui)
