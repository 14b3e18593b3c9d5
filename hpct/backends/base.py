"""The plant contract: what every physics backend offers the control loop.

A plant is described twice. Its :class:`PlantSpec` is light metadata (parameter model,
signal and actuator names) that validation uses without importing any physics engine.
Its :class:`Plant` subclass is the simulation itself; it is imported only to run. The
spec names its class (``factory``); the class finds its spec through the registry, so a
plant declares the pair once. docs/plants.md has the contract and a worked example.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

import numpy as np
from pydantic import BaseModel, ConfigDict


class PlantParams(BaseModel):
    """Base of every plant's parameter model: unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True)


P = TypeVar("P", bound=PlantParams)


@dataclass(frozen=True)
class Interface:
    """Names a plant exposes for one set of parameters.

    signals: readable names (``cart.x``); kinematics: readable names that are functions
    of the joint coordinates and support :meth:`Plant.jacobian`; joints: the coordinates
    those jacobians are taken with respect to, and joint_rates the signal of each one's
    rate (how a ``jacobian`` linkage finds the column of a joint-rate controller);
    disturbances: kind -> target -> vector size; metrics: keys reported under ``plant.``.
    """

    signals: tuple[str, ...]
    actuators: tuple[str, ...]
    kinematics: tuple[str, ...] = ()
    joints: tuple[str, ...] = ()
    joint_rates: tuple[str, ...] = ()
    disturbances: Mapping[str, Mapping[str, int]] = field(default_factory=dict)
    metrics: tuple[str, ...] = ()

    @property
    def readable(self) -> tuple[str, ...]:
        return self.signals + tuple(k for k in self.kinematics if k not in self.signals)


@dataclass(frozen=True)
class PlantSpec(Generic[P]):
    """Registry entry: everything known about a plant without building it."""

    backend: str
    model: str
    summary: str
    params: type[P]
    describe: Callable[[P], Interface]
    factory: str  # "module:Class" of the Plant subclass, imported only when built
    linear: bool = False
    default_physics_dt: float | None = None

    @property
    def key(self) -> str:
        return f"{self.backend}:{self.model}"


@dataclass(frozen=True)
class Disturbance:
    """One event delivered to a plant at the current time.

    kind: ``impulse`` (N s), ``velocity`` (m/s change), ``force`` (N, held until the next
    ``force`` event on the same target; zeros release it), ``displace`` (state offset),
    ``remove_leg`` and any kind a plant declares. value has the size the interface gives.
    """

    kind: str
    target: str
    value: np.ndarray


class PlantError(Exception):
    """A plant could not be built or driven (a bug or an impossible parameter set)."""


class PlantDiverged(Exception):
    """The simulation left its valid range; the run ends with ``status: diverged``."""


class Plant(ABC, Generic[P]):
    """A simulated plant stepped at a fixed ``physics_dt``; ``P`` is its parameter model.

    ``spec`` is the registered :class:`PlantSpec` whose ``factory`` names this class (found
    on construction; a class serves one spec). Subclasses build their world in
    :meth:`reset` (rebuild, never restore) and keep actuator commands applied on every
    :meth:`step` until the next :meth:`write`.
    """

    def __init__(self, params: P, physics_dt: float, *, gui: bool = False) -> None:
        from hpct.backends.registry import spec_for

        self.spec: PlantSpec[P] = spec_for(type(self))
        if not isinstance(params, self.spec.params):
            raise PlantError(f"{self.spec.key} takes {self.spec.params.__name__}, "
                             f"got {type(params).__name__}")
        self.params: P = params
        self.physics_dt = physics_dt
        self.gui = gui
        self.interface = self.spec.describe(params)
        self.time = 0.0

    @abstractmethod
    def reset(self, seed: int) -> None:
        """Build the world from scratch; ``seed`` drives any randomness of the plant."""

    @abstractmethod
    def step(self) -> None:
        """Advance one physics step and ``self.time`` by ``physics_dt``."""

    @abstractmethod
    def read(self, names: Sequence[str]) -> np.ndarray:
        """Current values of readable names, in order. Called with the same tuple each tick."""

    @abstractmethod
    def write(self, names: Sequence[str], values: np.ndarray) -> None:
        """Set actuator commands (held until the next call)."""

    def disturb(self, event: Disturbance) -> None:
        raise PlantError(f"{self.spec.key} does not support disturbance {event.kind!r}")

    def jacobian(self, perceptions: Sequence[str], wrt: Sequence[str]) -> np.ndarray:
        """d(perception i)/d(coordinate j) at the current state, shape (len(p), len(wrt)).

        Plants whose interface lists ``kinematics`` implement this and
        :meth:`kinematics_at`; it is the derivative of ``kinematics_at`` at offset 0."""
        raise PlantError(f"{self.spec.key} has no kinematic jacobian")

    def kinematics_at(self, perceptions: Sequence[str], offset: np.ndarray) -> np.ndarray:
        """Kinematic functions ``perceptions`` evaluated with the joint coordinates moved
        by ``offset`` (one entry per ``interface.joints``) from the current state, which is
        left untouched: the functions :meth:`jacobian` differentiates."""
        raise PlantError(f"{self.spec.key} has no kinematic functions")

    def after_tick(self) -> None:
        """Called once per control tick after stepping: update metrics, raise
        :class:`PlantDiverged` if the state is out of bounds."""

    def metrics(self) -> dict[str, Any]:
        """Plant-specific metrics (JSON-serialisable), reported under ``plant``."""
        return {}

    def render(self) -> np.ndarray:
        """An RGB frame (H, W, 3) uint8 of the current state."""
        raise PlantError(f"{self.spec.key} cannot render")

    def close(self) -> None:
        """Release engine resources."""

    # Linear plants also provide state-space matrices for ``hpct analyze``.
    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[str, ...]]:
        """(A, B, C, signal names) with x' = A x + B u and signals = C x."""
        raise PlantError(f"{self.spec.key} is not linear")


class NameIndex:
    """Positions of names in a fixed list, computed once per tuple of names.

    ``read`` and ``write`` are called with the same tuple every tick; this turns it into
    an index array on the first call and raises :class:`PlantError` for unknown names.
    ``on_new(names, index)``, if given, runs once for each new tuple (a plant's setup for
    what it has been asked for).
    """

    def __init__(self, names: Sequence[str], owner: str, what: str,
                 on_new: Callable[[tuple[str, ...], np.ndarray], None] | None = None) -> None:
        self._position = {name: i for i, name in enumerate(names)}
        self._owner, self._what = owner, what
        self._on_new = on_new
        self._cache: dict[tuple[str, ...], np.ndarray] = {}

    def __call__(self, names: Sequence[str]) -> np.ndarray:
        key = tuple(names)
        index = self._cache.get(key)
        if index is None:
            try:
                index = np.array([self._position[n] for n in key], dtype=int)
            except KeyError as exc:
                raise PlantError(f"{self._owner} has no {self._what} {exc.args[0]!r}") from None
            self._cache[key] = index
            if self._on_new is not None:
                self._on_new(key, index)
        return index


def check_finite(values: np.ndarray, what: str) -> None:
    """Raise PlantDiverged if any value is NaN or infinite."""
    if not np.all(np.isfinite(values)):
        raise PlantDiverged(f"non-finite {what}")
