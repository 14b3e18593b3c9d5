"""Pydantic models of an experiment file.

Shape checks live here; checks that need the plant's interface (signal names, linkage
shapes against expanded controller lists) live in :mod:`hpct.config.semantic`. The base
model and shared field types are in :mod:`hpct.config.base`, the reference signals in
:mod:`hpct.config.references` (imported here too: the loader reads the names of union
members, which pydantic puts in error locations, from this module's namespace).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import (
    Field,
    ValidationInfo,
    field_validator,
    model_validator,
)

from hpct.config.base import NAME, DriveConfig, Name, Strict, TimeWindow
from hpct.config.errors import FieldError
from hpct.config.gait import Gait
from hpct.config.limits import MAX_SEED
from hpct.config.references import (  # noqa: F401
    Move,
    MoveRef,
    Reference,
    Sine,
    SineRef,
    Steps,
    Waypoints,
)
from hpct.config.sequence import Sequence
from hpct.suggest import did_you_mean
from hpct.timestep import substeps

# --------------------------------------------------------------------------- plant


class PlantConfig(Strict):
    backend: str = Field(description="physics backend: linear, pymunk or pybullet")
    model: str = Field(description="plant model of that backend (see `hpct list`)")
    params: dict[str, Any] = Field(default_factory=dict, description="plant parameters")


class Timing(Strict):
    physics_dt: float | None = Field(None, gt=0, description="physics step, s")
    control_dt: float | None = Field(None, gt=0, description="control tick, s")
    duration: float = Field(gt=0, description="simulated time, s")

    @field_validator("control_dt")
    @classmethod
    def _whole_multiple(cls, control_dt: float | None, info: ValidationInfo) -> float | None:
        physics_dt = info.data.get("physics_dt")
        if physics_dt is not None and control_dt is not None:
            substeps(control_dt, physics_dt)
        return control_dt


# --------------------------------------------------------------------------- controllers

Perception = str | dict[str, float]


class GainsConfig(Strict):
    """PID settings; a level's ``defaults`` and each controller use the same fields."""

    kp: float | None = Field(None, description="proportional gain")
    ki: float | None = Field(None, description="integral gain (per s)")
    kd: float | None = Field(None, description="derivative gain (s), on the measurement")
    d_filter: float | None = Field(None, ge=0, description="derivative low-pass time constant, s")
    p_filter: float | None = Field(
        None, ge=0, description="perception low-pass time constant, s: the controller "
        "controls its perception through a first-order filter (0 or unset: none)")
    rate_blend: float | None = Field(
        None, gt=0, description="with `rate_of`: the time constant, s, below which "
        "(in time scale) the perceived rate follows `rate_of`'s rate of change instead of "
        "the perceived signal")
    limit: float | tuple[float, float] | None = Field(
        None, description="output limit: symmetric magnitude or [low, high]"
    )
    i_limit: float | None = Field(None, gt=0, description="clamp on |ki * integral|")
    bias: float | None = Field(None, description="constant added to the output")
    feedforward: float | None = Field(
        None, description="adds feedforward x reference to the output (a reference "
        "feed-forward: the loop then only corrects what the reference alone gets wrong)",
    )
    settle_band: float | None = Field(
        None, gt=0, description="absolute settling band (default 2 % of each reference change)"
    )

    @field_validator("limit")
    @classmethod
    def _limit_order(cls, v: Any) -> Any:
        if isinstance(v, tuple) and v[0] >= v[1]:
            raise ValueError(f"limit [low, high] needs low < high, got {list(v)}")
        if isinstance(v, float | int) and not isinstance(v, tuple) and v <= 0:
            raise ValueError("a symmetric limit must be positive")
        return v


class Controller(GainsConfig):
    name: str | None = Field(None, description="unique within the experiment")
    perceive: Perception | None = Field(
        None, description="a signal, a kinematic function, or {signal: weight, ...}"
    )
    each: str | None = Field(
        None,
        description="glob over the plant's signals; expands into one controller per match. "
        "Templates {signal}, {stem} (signal minus last part), {id} (stem with _ for .), "
        "{sid} (signal with _ for .) "
        "may be used in name, perceive and actuator",
    )
    actuator: str | None = Field(None, description="bottom level: the plant input it drives")
    rate_of: str | None = Field(
        None, description="a signal whose rate of change corrects the perception at low "
        "frequencies (a complementary filter with time constant `rate_blend`): a joint-rate "
        "controller given `{stem}.angle` perceives the rate sensor's fast changes and the "
        "encoder's slow ones (templates as for `perceive`)")
    drives: list[DriveConfig] = Field(
        default_factory=list, description="outputs routed to lower-level parameters"
    )

    @model_validator(mode="after")
    def _needs_perception(self) -> Controller:
        if self.perceive is None and self.each is None:
            raise ValueError("a controller needs `perceive` (or `each` to expand a group)")
        if self.each is None and self.name is None:
            raise ValueError("a controller needs a `name`")
        if self.name is not None and self.each is None and "{" not in self.name:
            import re

            if not re.match(NAME, self.name):
                raise FieldError("name", f"controller name {self.name!r} must be letters, "
                                 "digits and _ (not starting with a digit)")
        return self


class NoiseConfig(Strict):
    """Seeded perturbation of a linkage's entries."""

    replace: int | None = Field(
        None, ge=0, description="replace this many random entries by uniform(-1, 1)"
    )
    scale: float | None = Field(
        None, ge=0, description="multiply every entry by uniform(1 - scale, 1 + scale)"
    )
    additive: float | None = Field(None, ge=0, description="add normal(0, additive)")
    resample: bool = Field(False, description="draw new factors at every jacobian update")


class Linkage(Strict):
    """How the level above's outputs become this level's references.

    ``r_lower = L.T @ o_upper + own references``, with L of shape (n_upper, n_lower):
    row i says where upper controller i sends its output (the paper's 6 x 12 convention).
    """

    kind: Literal["identity", "matrix", "pattern", "jacobian"] = Field(
        description="identity, a matrix, a named pattern or the plant's jacobian")
    matrix: list[list[float]] | dict[str, dict[str, float]] | None = Field(
        None, description="rows per upper controller, or {upper: {lower: weight}}"
    )
    pattern: str | None = Field(None, description="generator name (see `hpct list`)")
    options: dict[str, Any] = Field(default_factory=dict, description="pattern options")
    update_every: int = Field(1, ge=1, description="jacobian: ticks between evaluations")
    normalize: Literal["none", "rows", "max"] = Field(
        "none", description="jacobian: scale rows to unit max-abs, or the whole matrix"
    )
    frozen: bool = Field(False, description="jacobian: evaluate once at the start only")
    jacobian_rows: str | None = Field(
        None, description="pattern or matrix linkage: upper controllers whose perception "
        "matches this glob (e.g. 'leg*.foot.*') take their rows from the plant's jacobian "
        "instead, re-evaluated every update_every ticks",
    )
    velocity_rows: str | None = Field(
        None, description="pattern linkage over a legged robot's joint-rate controllers: "
        "upper controllers matching this glob that perceive one of the body's velocities "
        "over its feet (body.ground_vx, ground_vy, ground_yaw_rate) or coordinates over "
        "them (body.height, pitch, roll, yaw, surge, sway) take as their rows, every "
        "update_every ticks, the joint rates that move the body at a unit rate of that "
        "perception (1 m/s, or 1 rad/s about the body's centre) over feet that stay where "
        "they are: each leg's foot velocity that motion needs, through the damped inverse "
        "of the leg's jacobian (resolved rate). Their outputs are then body velocities "
        "(m/s, rad/s); the paper's 1/0/-1 rows approximate them at the standing pose",
    )
    velocity_damping: float = Field(
        0.05, ge=0, description="velocity_rows: damping of the inverse, m (damped least "
        "squares: bounded joint rates where a leg nears a singular pose)",
    )
    noise: NoiseConfig | None = Field(None, description="seeded noise on the entries")

    @model_validator(mode="before")
    @classmethod
    def _shorthand(cls, v: Any) -> Any:
        if v == "identity" or v == "jacobian":
            return {"kind": v}
        if isinstance(v, str):
            hint = did_you_mean(v, ["identity", "jacobian"])
            raise ValueError(f"unknown linkage {v!r}{hint}; a linkage is identity, jacobian, "
                             "a matrix (rows per upper controller) or a mapping with one of "
                             "kind, matrix, pattern, jacobian")
        if isinstance(v, list):
            return {"kind": "matrix", "matrix": v}
        if isinstance(v, dict) and "kind" not in v:
            for key in ("matrix", "pattern"):
                if key in v:
                    return {"kind": key, **v}
            if "jacobian" in v:
                rest = {k: x for k, x in v.items() if k != "jacobian"}
                extra = v["jacobian"] if isinstance(v["jacobian"], dict) else {}
                return {"kind": "jacobian", **extra, **rest}
        return v

    @model_validator(mode="after")
    def _fields_for_kind(self) -> Linkage:
        if self.kind == "matrix" and self.matrix is None:
            raise ValueError("a matrix linkage needs `matrix`")
        if self.kind == "pattern" and not self.pattern:
            raise ValueError("a pattern linkage needs `pattern`")
        if isinstance(self.matrix, list):
            widths = {len(row) for row in self.matrix}
            if len(widths) > 1:
                raise ValueError(f"matrix rows have different lengths {sorted(widths)}")
        return self


class LevelConfig(Strict):
    name: Name = Field(description="unique level name")
    defaults: GainsConfig = Field(default_factory=GainsConfig,
                                  description="gains its controllers inherit")
    controllers: list[Controller] = Field(
        default_factory=list, description="at least one, unless the level is a `gait` or "
        "has a `sequence`"
    )
    gait: Gait | None = Field(None, description="make this level a stepping sequencer")
    sequence: Sequence | None = Field(
        None, description="states that set channels (controllers after the level's own) "
        "and move on when a perception crosses a threshold")
    linkage: Linkage | None = Field(
        None, description="from the level above (required on every level but the top)"
    )

    @model_validator(mode="after")
    def _has_controllers(self) -> LevelConfig:
        if self.gait is None and self.sequence is None and not self.controllers:
            raise ValueError("a level needs at least one controller")
        if self.gait is not None and self.sequence is not None:
            raise ValueError("a level is a gait or has a sequence, not both")
        if self.gait is not None and self.controllers:
            raise ValueError("a gait level generates its controllers: remove `controllers`")
        return self


# --------------------------------------------------------------------------- disturbances


class RandomKicks(Strict):
    every: float = Field(gt=0, description="seconds between kicks")
    magnitude: float = Field(gt=0, description="size of each kick (norm of the vector)")
    axes: list[int] = Field(default_factory=lambda: [0], description="vector components used")
    start: float = Field(0.0, ge=0, description="no kick before this time, s")
    until: float | None = Field(None, description="no kick after this time, s (null: to the end)")


class DisturbanceConfig(Strict):
    kind: str = Field(description="impulse, velocity, force, displace, remove_leg, ...")
    target: str = Field(description="body or element the plant names")
    at: float | None = Field(None, ge=0, description="time of the event, s")
    value: float | list[float] | None = Field(
        None, description="size of the event, a number or a vector, in the kind's unit")
    duration: float | None = Field(None, gt=0, description="force: how long it is held")
    random: RandomKicks | None = Field(None, description="seeded kicks instead of one event")

    @model_validator(mode="after")
    def _when(self) -> DisturbanceConfig:
        if (self.at is None) == (self.random is None):
            raise ValueError("a disturbance needs exactly one of `at` or `random`")
        if self.random is None and self.value is None and self.kind != "remove_leg":
            raise ValueError("a disturbance at a time needs a `value`")
        return self


# --------------------------------------------------------------------------- claims


class Expectation(Strict):
    metric: str = Field(description="dotted path into the metrics, e.g. plant.fell")
    lt: float | None = Field(None, description="holds if the metric is below this")
    le: float | None = Field(None, description="holds if the metric is at most this")
    gt: float | None = Field(None, description="holds if the metric is above this")
    ge: float | None = Field(None, description="holds if the metric is at least this")
    eq: float | bool | str | None = Field(None, description="holds if the metric equals this")
    ne: float | bool | str | None = Field(None, description="holds if the metric differs from this")
    window: TimeWindow | None = Field(
        None, description="controllers.* and the plant's task metrics recomputed over "
        "[t0, t1) (t1 null: to the end)"
    )

    @model_validator(mode="after")
    def _has_test(self) -> Expectation:
        ops = [k for k in ("lt", "le", "gt", "ge", "eq", "ne") if k in self.model_fields_set]
        if not ops:
            raise ValueError("an expectation needs one of lt, le, gt, ge, eq, ne")
        return self


# --------------------------------------------------------------------------- metrics


class MetricsConfig(Strict):
    plant_window: TimeWindow | None = Field(
        None, description="[t0, t1) (t1 null: to the end) over which the plant's task "
        "metrics (`hpct list` names them) are taken; default the whole run. An expect: "
        "window overrides it for that claim; controllers.* metrics stay whole-run"
    )


# --------------------------------------------------------------------------- experiment


class ExperimentConfig(Strict):
    """A whole experiment: what a config file holds (``hpct.Config`` in code).

    Built in code, it is also checked against its plant's interface (signal, actuator
    and controller names, linkage shapes), as ``hpct validate`` checks a file."""

    def __init__(self, /, **data: Any) -> None:
        super().__init__(**data)
        if Strict.code is not None:
            Strict.code.resolve_in_code(self)

    __init__.__pydantic_base_init__ = True  # type: ignore[attr-defined]

    def to_yaml(self, path: str | Path | None = None) -> str:
        """This config as YAML text; with ``path``, written there too. Loading the text
        gives an equal config."""
        return str(Strict.code.to_yaml(self, path))

    def _repr_html_(self) -> str:
        """In a notebook: the hierarchy diagram (graphviz), or its text view."""
        from hpct.display import html

        return html("config", self)

    name: Name = Field(description="the experiment's name")
    description: str = Field("", description="what it shows; `hpct list --configs` prints its "
                             "first sentence")
    seed: int = Field(0, ge=0, le=MAX_SEED, description="0 .. 2^63-1")
    plant: PlantConfig = Field(description="the plant: backend, model and parameters")
    timing: Timing = Field(description="physics step, control tick and duration")
    levels: list[LevelConfig] = Field(min_length=1, description="top level first")
    actuators: dict[str, str] = Field(
        default_factory=dict, description="plant input -> bottom-level controller"
    )
    references: dict[str, Reference] = Field(
        default_factory=dict, description="controller -> reference signal (default 0)"
    )
    disturbances: list[DisturbanceConfig] = Field(
        default_factory=list, description="events applied to the plant during the run")
    metrics: MetricsConfig = Field(
        default_factory=MetricsConfig, description="how the run's metrics are taken"
    )
    expect: list[Expectation] = Field(
        default_factory=list, description="claims on the metrics: `hpct run` exits 1 if one fails")
