"""The plant contract: what every physics backend offers the control loop.

A plant is described twice. Its :class:`PlantSpec` is light metadata (parameter model,
signal and actuator names) that validation uses without importing any physics engine.
Its :class:`Plant` subclass is the simulation itself; it is imported only to run. The
spec names its class (``factory``); whoever builds the plant hands it its spec
(:func:`hpct.backends.registry.make_plant`), so a plant declares the pair once.
docs/plants.md has the contract and a worked example.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Generic, TypeVar

import numpy as np
from pydantic import BaseModel, ConfigDict, field_validator

MAX_MAGNITUDE = 1e100  # a plant parameter's number: beyond it, squares and products overflow


class PlantParams(BaseModel):
    """Base of every plant's parameter model: unknown keys are errors, numbers finite and
    at most :data:`MAX_MAGNITUDE` in size (1e300 would overflow the engines' arithmetic)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @field_validator("*", mode="after")
    @classmethod
    def _not_huge(cls, value: Any) -> Any:
        for x in value if isinstance(value, list | tuple) else (value,):
            if isinstance(x, float) and abs(x) > MAX_MAGNITUDE:
                raise ValueError(f"{x:g} is beyond the {MAX_MAGNITUDE:g} a plant parameter "
                                 "may have")
        return value

    @classmethod
    def unknown_parameter(cls, loc: tuple[str | int, ...]) -> str | None:
        """The message for a key at ``loc`` (under ``plant.params``) that the model does
        not have, or None for the usual one (a plant whose parameters moved says where)."""
        return None


P = TypeVar("P", bound=PlantParams)


@dataclass(frozen=True)
class Interface:
    """Names a plant exposes for one set of parameters.

    signals: readable names (``cart.x``); kinematics: readable names that are functions
    of the joint coordinates and support :meth:`Plant.jacobian`; joints: the coordinates
    those jacobians are taken with respect to, and joint_rates the signal of each one's
    rate (how a ``jacobian`` linkage finds the column of a joint-rate controller);
    velocities: readable names of the body's velocity that :meth:`Plant.body_rates` can
    produce through the joints (a linkage's ``velocity_rows``);
    disturbances: kind -> target -> vector size.

    Metrics are reported under ``plant.`` from two sources. metrics: the keys
    :meth:`Plant.metrics` returns, what only the plant sees while stepping (a fall, a
    contact, a removed leg), always over the whole run. task_metrics: the keys the spec's
    ``task_metrics(trace)`` returns from the recorded run, where the references are
    visible; they honour the config's ``metrics.plant_window`` and ``expect:`` windows.
    records: the readable signals the run records every control tick for them.
    """

    signals: tuple[str, ...]
    actuators: tuple[str, ...]
    kinematics: tuple[str, ...] = ()
    velocities: tuple[str, ...] = ()
    joints: tuple[str, ...] = ()
    joint_rates: tuple[str, ...] = ()
    disturbances: Mapping[str, Mapping[str, int]] = field(default_factory=dict)
    metrics: tuple[str, ...] = ()
    task_metrics: tuple[str, ...] = ()
    records: tuple[str, ...] = ()
    # legged plants: () -> (kinematics, standing joint angles, joints per leg), what the
    # ``kinematic`` linkage pattern is computed from (see hpct.control.kinematic_pattern)
    stance: Callable[[], tuple[Any, list[float], int]] | None = None

    @property
    def readable(self) -> tuple[str, ...]:
        return self.signals + tuple(k for k in self.kinematics if k not in self.signals)

    @property
    def all_metrics(self) -> tuple[str, ...]:
        """Every key reported under ``plant.``: the plant's own, then the task metrics."""
        return self.metrics + self.task_metrics


Window = tuple[float, float | None]


def window_mask(time: np.ndarray, window: Window | None) -> np.ndarray:
    """Ticks inside the half-open window [t0, t1) (t1 None: to the end; None: all).

    Half-open, so that a change at t1 belongs to the next window and consecutive windows
    share no tick. Times within 1e-12 s of an edge count as on it.
    """
    mask = np.ones(time.size, dtype=bool)
    if window is not None:
        mask &= time >= window[0] - 1e-12
        if window[1] is not None:
            mask &= time < window[1] - 1e-12
    return mask


@dataclass(frozen=True)
class ControllerTrace:
    """One controller over a trace: its perception's weights, perception and reference."""

    perceive: Mapping[str, float]
    perception: np.ndarray
    reference: np.ndarray


@dataclass(frozen=True)
class TaskTrace:
    """What a task-metric function gets: the recorded run over one window.

    Every array has one entry per control tick inside the window, sampled at the start of
    the tick (the state the controllers saw at ``time``). signals: each name in
    ``interface.records``; references: signal -> reference of the topmost controller
    whose perception is exactly that signal with weight 1 (absent when none is);
    controllers: every controller by name; commands: actuator -> command written.
    """

    time: np.ndarray
    signals: Mapping[str, np.ndarray]
    references: Mapping[str, np.ndarray]
    controllers: Mapping[str, ControllerTrace]
    commands: Mapping[str, np.ndarray]
    params: PlantParams
    control_dt: float

    def __len__(self) -> int:
        return int(self.time.size)

    def window(self, window: Window | None) -> TaskTrace:
        """The same trace restricted to the half-open window (see :func:`window_mask`)."""
        if window is None:
            return self
        m = window_mask(self.time, window)
        return TaskTrace(
            self.time[m], {k: v[m] for k, v in self.signals.items()},
            {k: v[m] for k, v in self.references.items()},
            {k: ControllerTrace(c.perceive, c.perception[m], c.reference[m])
             for k, c in self.controllers.items()},
            {k: v[m] for k, v in self.commands.items()}, self.params, self.control_dt)


# Summaries for task-metric functions: a plain float, or None when there is no sample
# (an empty window, or a reference the config does not have).


def rms(x: np.ndarray | None) -> float | None:
    return None if x is None or x.size == 0 else float(np.sqrt(np.mean(np.square(x))))


def max_abs(x: np.ndarray | None) -> float | None:
    return None if x is None or x.size == 0 else float(np.max(np.abs(x)))


def mean(x: np.ndarray | None) -> float | None:
    return None if x is None or x.size == 0 else float(np.mean(x))


def minimum(x: np.ndarray | None) -> float | None:
    return None if x is None or x.size == 0 else float(np.min(x))


def maximum(x: np.ndarray | None) -> float | None:
    return None if x is None or x.size == 0 else float(np.max(x))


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
    # engine-free: the recorded run (one window of it) -> exactly interface.task_metrics
    task_metrics: Callable[[TaskTrace], dict[str, Any]] | None = None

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
    """A plant could not be built or driven (a bug or an impossible parameter set).

    ``loc``: the config's data path the problem is about (default ``plant.params``)."""

    def __init__(self, message: str,
                 loc: tuple[str | int, ...] = ("plant", "params")) -> None:
        super().__init__(message)
        self.loc = loc


class PlantDiverged(Exception):
    """The simulation left its valid range; the run ends with ``status: diverged``."""


class EpisodeEnded(Exception):
    """The plant's episode is over (an env's ``terminated`` or ``truncated``), raised by
    :meth:`Plant.after_tick`: the run ends with that status, the tick it ended on kept."""

    def __init__(self, status: str, reason: str) -> None:
        super().__init__(reason)
        self.status = status


class Plant(ABC, Generic[P]):
    """A simulated plant stepped at a fixed ``physics_dt``; ``P`` is its parameter model.

    ``spec`` is the registered :class:`PlantSpec` it is built for, handed over by whoever
    builds it (:func:`hpct.backends.registry.make_plant`; one class may serve several
    specs, as the gymnasium backend's serves every env id), else the class's
    ``default_spec``. Subclasses build their world
    in :meth:`reset` (or restore one built before, only where the run is then bit for bit
    a fresh build's: :mod:`hpct.backends.legged.world`) and keep actuator commands applied
    on every :meth:`step` until the next :meth:`write`.
    """

    # the spec a class is built for when none is handed over (a built-in plant's module
    # sets it beside its spec, so ``CartPole(CartPoleParams(), 0.001)`` works)
    default_spec: ClassVar[PlantSpec[Any] | None] = None
    # the plant opens its engine's window when built with ``gui=True`` (``hpct run --gui``)
    has_window: ClassVar[bool] = False

    def __init__(self, params: P, physics_dt: float, *, spec: PlantSpec[P] | None = None,
                 gui: bool = False) -> None:
        if spec is None:
            spec = type(self).default_spec
            cls = type(self)
            if spec is None or spec.factory != f"{cls.__module__}:{cls.__qualname__}":
                raise PlantError(f"{cls.__qualname__} has no spec of its own: build it with "
                                 "hpct.backends.registry.make_plant(spec, params, physics_dt)")
        self.spec: PlantSpec[P] = spec
        if not isinstance(params, self.spec.params):
            raise PlantError(f"{self.spec.key} takes {self.spec.params.__name__}, "
                             f"got {type(params).__name__}")
        self.params: P = params
        self.physics_dt = physics_dt
        self.gui = gui
        self.interface = self.spec.describe(params)
        self.time = 0.0
        # the kinds of disturbance the coming run delivers, set before reset by whoever
        # schedules them (an Experiment): a plant may build for them (a fresh world)
        self.scheduled: frozenset[str] = frozenset()
        # the run's own seed, set before reset by an Experiment (reset gets the plant's
        # stream of it): a plant whose engine takes a seed of its own may use it as given
        self.run_seed: int | None = None

    @abstractmethod
    def reset(self, seed: int) -> None:
        """The world in its initial state (built from scratch, or restored exactly);
        ``seed`` drives any randomness of the plant."""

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

    def body_rates(self, perceptions: Sequence[str], wrt: Sequence[str],
                   damping: float) -> np.ndarray:
        """The rate of each joint of ``wrt`` that moves the body at a unit rate of each of
        ``perceptions`` (names of ``interface.velocities``), shape (len(p), len(wrt)): the
        rows of a linkage's ``velocity_rows``."""
        raise PlantError(f"{self.spec.key} cannot move its body through its joints")

    def kinematics_at(self, perceptions: Sequence[str], offset: np.ndarray) -> np.ndarray:
        """Kinematic functions ``perceptions`` evaluated with the joint coordinates moved
        by ``offset`` (one entry per ``interface.joints``) from the current state, which is
        left untouched: the functions :meth:`jacobian` differentiates."""
        raise PlantError(f"{self.spec.key} has no kinematic functions")

    def after_tick(self) -> None:
        """Called once per control tick after stepping: update the plant's own metrics,
        raise :class:`PlantDiverged` if the state is out of bounds."""

    def metrics(self) -> dict[str, Any]:
        """What the plant measured while stepping (JSON-serialisable), exactly the keys
        ``interface.metrics``; reported under ``plant`` with the task metrics."""
        return {}

    def render(self, size: tuple[int, int] | None = None,
               markers: Mapping[str, float] | None = None) -> np.ndarray:
        """An RGB frame (H, W, 3) uint8 of the current state, ``size`` = (width, height)
        (None: the plant's own size). ``markers``: references by perceived signal; the
        plant draws those that have a place in its world (a target position, a path)."""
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
