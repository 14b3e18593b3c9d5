"""Checks that need the plant's interface, and the resolved form the core runs.

Works from the plant's :class:`~hpct.backends.base.PlantSpec` only: no engine is imported.
"""

from __future__ import annotations

import fnmatch
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import ValidationError

from hpct.backends.base import Interface, PlantParams, PlantSpec
from hpct.backends.registry import UnknownPlant, backends, did_you_mean, get_spec
from hpct.config import limits
from hpct.config.errors import Issue, Loc, SemanticError
from hpct.config.models import (
    Controller,
    ExperimentConfig,
    GainsConfig,
    LevelConfig,
    Linkage,
    Reference,
)
from hpct.control.gait import (
    TRAVEL_ORDERED,
    GaitSettings,
    channel_names,
    channel_perceptions,
    travel_orders,
)
from hpct.control.gait import default_min_support as gait_min_support
from hpct.control.gait import offsets as gait_offsets
from hpct.control.patterns import ControllerInfo, PatternError, generate

CONTROLLER_KEYS = ("rms_error", "max_abs_error", "final_error", "settling_time",
                   "settling_times", "settling_time_max", "final_perception")
TOP_KEYS = ("status", "sim_time", "steps", "wall_time", "seed", "diverged_at", "interrupted_at",
            "reason", "passed")
DRIVABLE = ("bias", "bias_rate", "kp", "ki", "kd", "reference")


@dataclass
class Drive:
    gain: float
    mode: str
    param: str  # one of DRIVABLE, or "linkage"
    controller: int = -1  # index in the level below (for parameters)
    entry: tuple[int, int] = (-1, -1)  # (upper, lower) in the level below's linkage


@dataclass
class ControllerSpec:
    name: str
    perception: dict[str, float]
    kp: float
    ki: float
    kd: float
    d_filter: float
    low: float
    high: float
    i_limit: float
    bias: float
    settle_band: float | None
    actuator: str | None
    drives: list[Drive]
    loc: Loc
    feedforward: float = 0.0


@dataclass
class LevelSpec:
    name: str
    controllers: list[ControllerSpec]
    linkage: Linkage | None
    matrix: np.ndarray | None  # static linkage before noise; None for jacobian / top
    loc: Loc
    gait: GaitSettings | None = None
    jacobian_rows: list[int] = field(default_factory=list)  # rows evaluated from the plant

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.controllers]


@dataclass
class Resolved:
    """An experiment with every name checked and every default filled in."""

    model: ExperimentConfig
    spec: PlantSpec
    params: PlantParams
    interface: Interface
    levels: list[LevelSpec]
    physics_dt: float
    control_dt: float
    references: dict[str, Reference]
    source: str = ""
    controller_level: dict[str, int] = field(default_factory=dict)

    @property
    def substeps(self) -> int:
        return round(self.control_dt / self.physics_dt)


def resolve(model: ExperimentConfig, source: str = "") -> Resolved:
    issues: list[Issue] = []
    try:
        spec = get_spec(model.plant.backend, model.plant.model)
    except UnknownPlant as exc:
        field_ = "model" if model.plant.backend in backends() else "backend"
        raise SemanticError([Issue(("plant", field_), str(exc))]) from None
    try:
        params = spec.params.model_validate(
            model.plant.params, context={"base_dir": os.path.dirname(os.path.abspath(source))
                                         if source else None})
    except ValidationError as exc:
        out = []
        for err in exc.errors():
            loc = ("plant", "params", *err["loc"])
            moved = spec.params.unknown_parameter(err["loc"]) \
                if err["type"] == "extra_forbidden" else None
            if moved is not None:
                msg = moved
            elif err["type"] == "extra_forbidden":
                key = str(err["loc"][-1])
                msg = f"{spec.key} has no parameter {key!r}" + (
                    did_you_mean(key, list(spec.params.model_fields))
                    or f"; parameters: {', '.join(spec.params.model_fields)}")
            else:
                msg = str(err["msg"]).removeprefix("Value error, ")
            out.append(Issue(loc, msg))
        raise SemanticError(out) from None
    interface = spec.describe(params)

    physics_dt = model.timing.physics_dt or spec.default_physics_dt or 0.001
    control_dt = model.timing.control_dt or physics_dt
    ratio = control_dt / physics_dt
    if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
        issues.append(Issue(("timing", "control_dt"),
                            f"control_dt ({control_dt}) must be a whole multiple of "
                            f"physics_dt ({physics_dt})"))
    if model.timing.duration < control_dt:
        issues.append(Issue(("timing", "duration"), "duration is shorter than one control tick"))

    levels = _resolve_levels(model, interface, issues)
    _check_size(model, levels, interface, physics_dt, control_dt, issues)
    level_of = {c.name: i for i, lv in enumerate(levels) for c in lv.controllers}
    _check_actuators(model, levels, interface, issues)
    _check_linkages(model, levels, interface, issues)
    _check_drives(model, levels, issues)
    for name in model.references:
        if name not in level_of:
            issues.append(Issue(("references", name), f"no controller named {name!r}"
                                f"{did_you_mean(name, list(level_of))}"))
    _check_disturbances(model, interface, issues)
    _check_leg_removals(model, interface, issues)
    _check_expectations(model, level_of, interface, issues)
    if issues:
        raise SemanticError(issues)
    return Resolved(model, spec, params, interface, levels, physics_dt, control_dt,
                    dict(model.references), source, level_of)


def _check_size(model: ExperimentConfig, levels: list[LevelSpec], interface: Interface,
                physics_dt: float, control_dt: float, issues: list[Issue]) -> None:
    """Physics steps, control ticks and the rollout's bytes, before any is allocated."""
    duration = model.timing.duration
    steps = duration / physics_dt
    if steps > limits.MAX_PHYSICS_STEPS:
        where = "physics_dt" if model.timing.physics_dt is not None else "duration"
        issues.append(Issue(("timing", where), f"{duration:g} s at physics_dt {physics_dt:g} s "
                            f"is {steps:.3g} physics steps (limit {limits.MAX_PHYSICS_STEPS:.3g}):"
                            " raise timing.physics_dt or shorten timing.duration"))
    ticks = duration / control_dt
    n = sum(len(lv.controllers) for lv in levels)
    actuators = len(interface.actuators)
    columns = 1 + 4 * n + actuators + len(interface.records)  # + the reference table
    size = ticks * columns * 8.0
    if ticks > limits.MAX_TICKS or size > limits.MAX_ROLLOUT_BYTES:
        issues.append(Issue(("timing", "duration"), f"{duration:g} s at control_dt "
                            f"{control_dt:g} s is {ticks:.3g} control ticks, a rollout of "
                            f"about {limits.size_text(size)} (limits: "
                            f"{limits.MAX_TICKS:.3g} ticks, "
                            f"{limits.size_text(limits.MAX_ROLLOUT_BYTES)}): shorten "
                            "timing.duration or raise timing.control_dt"))


# ----------------------------------------------------------------- controllers


def _expand(ctrl: Controller, interface: Interface) -> list[tuple[Controller, dict[str, str]]]:
    if ctrl.each is None:
        return [(ctrl, {})]
    out = []
    for signal in interface.readable:
        if fnmatch.fnmatchcase(signal, ctrl.each):
            stem = signal.rsplit(".", 1)[0] if "." in signal else signal
            out.append((ctrl, {"signal": signal, "stem": stem, "id": stem.replace(".", "_"),
                               "sid": signal.replace(".", "_")}))
    return out


def _fill(template: str, values: dict[str, str]) -> str:
    for key, value in values.items():
        template = template.replace("{" + key + "}", value)
    return template


def _gain(ctrl: Controller, defaults: GainsConfig, name: str) -> Any:
    value = getattr(ctrl, name)
    return getattr(defaults, name) if value is None else value


def _resolve_levels(model: ExperimentConfig, interface: Interface,
                    issues: list[Issue]) -> list[LevelSpec]:
    readable = set(interface.readable)
    seen_levels: set[str] = set()
    seen: dict[str, Loc] = {}
    levels = []
    for li, level in enumerate(model.levels):
        lloc: Loc = ("levels", li)
        if level.name in seen_levels:
            issues.append(Issue((*lloc, "name"), f"duplicate level name {level.name!r}"))
        seen_levels.add(level.name)
        ctrls: list[ControllerSpec] = []
        gait = None
        if level.gait is not None:
            gait, ctrls = _gait_level(level, lloc, interface, readable, issues)
            for c in ctrls:
                seen[c.name] = c.loc
        for ci, ctrl in enumerate(level.controllers):
            cloc: Loc = (*lloc, "controllers", ci)
            expanded = _expand(ctrl, interface)
            if not expanded:
                issues.append(Issue((*cloc, "each"), f"pattern {ctrl.each!r} matches no signal "
                                    f"of {model.plant.backend}:{model.plant.model}"))
            for raw, values in expanded:
                spec = _controller(raw, values, level, cloc, readable, issues)
                if spec.name in seen:
                    issues.append(Issue((*cloc, "name"), f"duplicate controller name "
                                        f"{spec.name!r}"))
                seen[spec.name] = cloc
                ctrls.append(spec)
        levels.append(LevelSpec(level.name, ctrls, level.linkage, None, lloc, gait))
    return levels


def _gait_level(level: LevelConfig, loc: Loc, interface: Interface, readable: set[str],
                issues: list[Issue]) -> tuple[GaitSettings | None, list[ControllerSpec]]:
    """The generated channels of a gait level and its settings."""
    g = level.gait
    assert g is not None
    gloc: Loc = (*loc, "gait")
    legs = sum(1 for s in interface.signals if s.endswith(".contact") and s.startswith("leg"))
    if legs == 0:
        issues.append(Issue(gloc, "a gait level needs a legged plant with foot contact "
                            "signals leg<i>.contact"))
        return None, []
    offsets = list(g.offsets) if g.offsets is not None else gait_offsets(g.pattern or "", legs,
                                                                              g.duty)
    if len(offsets) != legs:
        issues.append(Issue((*gloc, "offsets"), f"{len(offsets)} phase offsets for a plant "
                            f"with {legs} legs"))
        return None, []
    min_support = g.min_support if g.min_support is not None else gait_min_support(offsets)
    if min_support > legs - 1:
        issues.append(Issue((*gloc, "min_support"), f"min_support {min_support} leaves no leg "
                            f"free to step ({legs} legs)"))
    regroup = g.leg_loss == "regroup"
    settings = GaitSettings(tuple(offsets), g.period, g.duty, g.step_height, min_support,
                            g.start, g.touchdown_after, g.descend_speed, g.reach, g.turn,
                            g.swing, g.seek, g.shift, g.shift_lead, g.reseat_after, regroup,
                            g.recover, g.timed_swing, g.seek_standing, g.search_depth,
                            tuple(travel_orders(g.pattern, legs, g.duty).items())
                            if g.pattern in TRAVEL_ORDERED and g.order == "travel" else None,
                            rehome=g.rehome, stance_inward=g.stance_inward)
    ctrls = []
    lead = g.turn == "rotate"
    shift = g.shift > 0.0 or g.rehome is not None
    for name, signal in zip(channel_names(legs, lead, shift, regroup),
                            channel_perceptions(legs, lead, shift, regroup),
                            strict=True):
        if signal not in readable:
            issues.append(Issue(gloc, f"a gait level needs the plant signal {signal!r}"))
        ctrls.append(ControllerSpec(
            name=name, perception={signal: 1.0}, kp=0.0, ki=0.0, kd=0.0, d_filter=0.0,
            low=-np.inf, high=np.inf, i_limit=np.inf, bias=0.0, settle_band=None,
            actuator=None, drives=[], loc=gloc))
    return settings, ctrls


def _controller(ctrl: Controller, values: dict[str, str], level: LevelConfig, loc: Loc,
                readable: set[str], issues: list[Issue]) -> ControllerSpec:
    d = level.defaults
    name = _fill(ctrl.name or "{id}", values)
    if ctrl.perceive is None:
        perception = {values["signal"]: 1.0}
    elif isinstance(ctrl.perceive, str):
        perception = {_fill(ctrl.perceive, values): 1.0}
    else:
        perception = {_fill(k, values): float(w) for k, w in ctrl.perceive.items()}
    for signal in perception:
        if signal not in readable:
            where = (*loc, "perceive") if isinstance(ctrl.perceive, str) or ctrl.perceive is None \
                else (*loc, "perceive", signal)
            issues.append(Issue(where, f"the plant has no signal {signal!r}"
                                f"{did_you_mean(signal, sorted(readable))}"))
    kp, ki, kd = (_gain(ctrl, d, g) for g in ("kp", "ki", "kd"))
    if kp is None and ki is None and kd is None:
        issues.append(Issue(loc, f"controller {name!r} has no gain: set kp, ki or kd "
                            "(here or in the level's defaults)"))
    limit = _gain(ctrl, d, "limit")
    if limit is None:
        low, high = -np.inf, np.inf
    elif isinstance(limit, tuple):
        low, high = float(limit[0]), float(limit[1])
    else:
        low, high = -float(limit), float(limit)
    i_limit = _gain(ctrl, d, "i_limit")
    return ControllerSpec(
        name=name, perception=perception, kp=float(kp or 0.0), ki=float(ki or 0.0),
        kd=float(kd or 0.0), d_filter=float(_gain(ctrl, d, "d_filter") or 0.0), low=low,
        high=high, i_limit=float(i_limit) if i_limit is not None else np.inf,
        bias=float(_gain(ctrl, d, "bias") or 0.0), settle_band=_gain(ctrl, d, "settle_band"),
        actuator=_fill(ctrl.actuator, values) if ctrl.actuator else None,
        drives=[], loc=loc, feedforward=float(_gain(ctrl, d, "feedforward") or 0.0),
    )


def _check_actuators(model: ExperimentConfig, levels: list[LevelSpec], interface: Interface,
                     issues: list[Issue]) -> None:
    bottom = levels[-1]
    by_name = {c.name: c for c in bottom.controllers}
    for actuator, ctrl_name in model.actuators.items():
        loc: Loc = ("actuators", actuator)
        if ctrl_name not in by_name:
            others = [c.name for lv in levels[:-1] for c in lv.controllers]
            why = " (only bottom-level controllers drive actuators)" if ctrl_name in others \
                else did_you_mean(ctrl_name, list(by_name))
            issues.append(Issue(loc, f"no bottom-level controller {ctrl_name!r}{why}"))
            continue
        if by_name[ctrl_name].actuator not in (None, actuator):
            issues.append(Issue(loc, f"controller {ctrl_name!r} already drives "
                                f"{by_name[ctrl_name].actuator!r}"))
        by_name[ctrl_name].actuator = actuator
    used: dict[str, str] = {}
    for lv in levels[:-1]:
        for c in lv.controllers:
            if c.actuator:
                issues.append(Issue((*c.loc, "actuator"), f"{c.name!r} is not on the bottom "
                                    "level; only the bottom level drives actuators"))
    for c in bottom.controllers:
        if c.actuator is None:
            issues.append(Issue(c.loc, f"bottom-level controller {c.name!r} drives no actuator "
                                "(give it `actuator:` or list it under `actuators:`)"))
        elif c.actuator not in interface.actuators:
            issues.append(Issue((*c.loc, "actuator"), f"the plant has no actuator "
                                f"{c.actuator!r}{did_you_mean(c.actuator, interface.actuators)}"))
        elif c.actuator in used:
            issues.append(Issue((*c.loc, "actuator"), f"actuator {c.actuator!r} is driven by "
                                f"both {used[c.actuator]!r} and {c.name!r}"))
        else:
            used[c.actuator] = c.name


# ----------------------------------------------------------------- linkages


def _info(level: LevelSpec) -> list[ControllerInfo]:
    return [ControllerInfo(c.name, dict(c.perception)) for c in level.controllers]


def _check_linkages(model: ExperimentConfig, levels: list[LevelSpec], interface: Interface,
                    issues: list[Issue]) -> None:
    if levels[0].linkage is not None:
        issues.append(Issue(("levels", 0, "linkage"), "the top level has no level above it: "
                            "remove `linkage` (its references come from `references:`)"))
    for li in range(1, len(levels)):
        upper, lower = levels[li - 1], levels[li]
        loc: Loc = ("levels", li, "linkage")
        link = lower.linkage
        if link is None:
            issues.append(Issue(("levels", li), f"level {lower.name!r} needs a `linkage` from "
                                f"level {upper.name!r}"))
            continue
        shape = (len(upper.controllers), len(lower.controllers))
        if link.jacobian_rows is not None and link.kind != "pattern":
            issues.append(Issue((*loc, "jacobian_rows"), "jacobian_rows goes with a "
                                "pattern linkage"))
        if link.kind == "identity":
            if shape[0] != shape[1]:
                issues.append(Issue(loc, f"identity linkage needs equal counts; {upper.name!r} "
                                    f"has {shape[0]} controllers, {lower.name!r} has {shape[1]}"))
            else:
                lower.matrix = np.eye(shape[0])
        elif link.kind == "matrix":
            lower.matrix = _matrix(link, upper, lower, loc, issues)
        elif link.kind == "pattern":
            rows = _jacobian_rows(link, upper, lower, interface, loc, issues)
            static = [i for i in range(shape[0]) if i not in rows]
            try:
                part = generate(link.pattern or "", [_info(upper)[i] for i in static],
                                _info(lower), link.options, interface)
                lower.matrix = np.zeros(shape)
                lower.matrix[static] = part
            except (PatternError, ImportError) as exc:
                issues.append(Issue((*loc, "pattern"), str(exc)))
        else:
            _check_jacobian(upper, lower, interface, loc, issues)
        if link.noise and link.noise.replace and link.noise.replace > shape[0] * shape[1]:
            issues.append(Issue((*loc, "noise", "replace"), f"cannot replace {link.noise.replace}"
                                f" entries of a {shape[0]}x{shape[1]} matrix"))


def _jacobian_rows(link: Linkage, upper: LevelSpec, lower: LevelSpec, interface: Interface,
                   loc: Loc, issues: list[Issue]) -> list[int]:
    """Rows of ``jacobian_rows`` (upper controllers whose perception matches the glob)."""
    if link.jacobian_rows is None:
        return []
    rows = [i for i, c in enumerate(upper.controllers)
            if all(fnmatch.fnmatchcase(sig, link.jacobian_rows) for sig in c.perception)]
    if not rows:
        issues.append(Issue((*loc, "jacobian_rows"), f"{link.jacobian_rows!r} matches no "
                            f"controller of level {upper.name!r}"))
    sub = LevelSpec(upper.name, [upper.controllers[i] for i in rows], None, None, upper.loc)
    _check_jacobian(sub, lower, interface, loc, issues)
    lower.jacobian_rows = rows
    return rows


def _matrix(link: Linkage, upper: LevelSpec, lower: LevelSpec, loc: Loc,
            issues: list[Issue]) -> np.ndarray | None:
    shape = (len(upper.controllers), len(lower.controllers))
    if isinstance(link.matrix, list):
        got = (len(link.matrix), len(link.matrix[0]) if link.matrix else 0)
        if got != shape:
            issues.append(Issue((*loc, "matrix"), f"matrix is {got[0]}x{got[1]} but must be "
                                f"{shape[0]}x{shape[1]} (rows: the {shape[0]} controllers of "
                                f"{upper.name!r}; columns: the {shape[1]} of {lower.name!r})"))
            return None
        return np.array(link.matrix, dtype=float)
    out = np.zeros(shape)
    up, lo = upper.names, lower.names
    for u, row in (link.matrix or {}).items():
        if u not in up:
            issues.append(Issue((*loc, "matrix", u), f"{u!r} is not a controller of level "
                                f"{upper.name!r}{did_you_mean(u, up)}"))
            continue
        for lname, w in row.items():
            if lname not in lo:
                issues.append(Issue((*loc, "matrix", u, lname), f"{lname!r} is not a controller "
                                    f"of level {lower.name!r}{did_you_mean(lname, lo)}"))
                continue
            out[up.index(u), lo.index(lname)] = w
    return out


def _check_jacobian(upper: LevelSpec, lower: LevelSpec, interface: Interface, loc: Loc,
                    issues: list[Issue]) -> None:
    kin = set(interface.kinematics)
    if not kin:
        issues.append(Issue(loc, "this plant provides no kinematic functions for a jacobian "
                            "linkage"))
        return
    for c in upper.controllers:
        bad = [s for s in c.perception if s not in kin]
        if bad:
            issues.append(Issue((*c.loc, "perceive"), f"jacobian linkage: {bad[0]!r} is not a "
                                "kinematic function (kinematics: "
                                f"{', '.join(interface.kinematics)})"))
    rates = set(interface.joint_rates)
    for c in lower.controllers:
        if len(c.perception) != 1 or next(iter(c.perception)) not in rates:
            issues.append(Issue((*c.loc, "perceive"), f"jacobian linkage: {c.name!r} must "
                                "perceive exactly one joint rate "
                                f"({', '.join(interface.joint_rates)})"))


# ----------------------------------------------------------------- drives


def _check_drives(model: ExperimentConfig, levels: list[LevelSpec], issues: list[Issue]) -> None:
    for li, level in enumerate(levels):
        raw_level = model.levels[li]
        if level.gait is not None:
            continue  # generated channels drive nothing themselves
        for c in level.controllers:
            raw = raw_level.controllers[c.loc[-1]]  # type: ignore[index]
            for di, d in enumerate(raw.drives):
                dloc: Loc = (*c.loc, "drives", di, "target")
                if li + 1 >= len(levels):
                    issues.append(Issue(dloc, "the bottom level has no level below to drive"))
                    continue
                below = levels[li + 1]
                drive = _drive_target(d.target, below, levels[li + 2] if li + 2 < len(levels)
                                      else None, dloc, issues)
                if drive is not None:
                    drive.gain, drive.mode = d.gain, d.mode
                    c.drives.append(drive)


def _drive_target(target: str, below: LevelSpec, under: LevelSpec | None, loc: Loc,
                  issues: list[Issue]) -> Drive | None:
    parts = target.split(".")
    if parts[0] == "linkage":
        if under is None or len(parts) != 3:
            issues.append(Issue(loc, "`linkage.UPPER.LOWER` names an entry of the linkage "
                                f"below level {below.name!r}" + ("" if under else
                                                                 " (there is none)")))
            return None
        link = under.linkage
        if link is None or link.kind == "jacobian":
            issues.append(Issue(loc, f"the linkage into {under.name!r} cannot be driven "
                                "(it is missing or a jacobian)"))
            return None
        if parts[1] not in below.names or parts[2] not in under.names:
            bad, pool = (parts[1], below.names) if parts[1] not in below.names else \
                (parts[2], under.names)
            issues.append(Issue(loc, f"no controller {bad!r}{did_you_mean(bad, pool)}"))
            return None
        return Drive(1.0, "add", "linkage",
                     entry=(below.names.index(parts[1]), under.names.index(parts[2])))
    if len(parts) != 2 or parts[1] not in DRIVABLE:
        issues.append(Issue(loc, f"target must be CONTROLLER.PARAM with PARAM one of "
                            f"{', '.join(DRIVABLE)}, or linkage.UPPER.LOWER"))
        return None
    if parts[0] not in below.names:
        issues.append(Issue(loc, f"{parts[0]!r} is not a controller of the level below "
                            f"({below.name!r}){did_you_mean(parts[0], below.names)}"))
        return None
    return Drive(1.0, "add", parts[1], controller=below.names.index(parts[0]))


# ----------------------------------------------------------------- disturbances and claims


def _check_disturbances(model: ExperimentConfig, interface: Interface, issues: list[Issue]) -> None:
    kinds = interface.disturbances
    for i, d in enumerate(model.disturbances):
        loc: Loc = ("disturbances", i)
        if d.kind not in kinds:
            issues.append(Issue((*loc, "kind"), f"the plant has no disturbance {d.kind!r}"
                                f"{did_you_mean(d.kind, list(kinds))}; kinds: "
                                f"{', '.join(kinds) or 'none'}"))
            continue
        targets = kinds[d.kind]
        if d.target not in targets:
            issues.append(Issue((*loc, "target"), f"{d.kind} has no target {d.target!r}"
                                f"{did_you_mean(d.target, list(targets))}; targets: "
                                f"{', '.join(targets)}"))
            continue
        size = targets[d.target]
        if d.value is not None:
            n = 1 if isinstance(d.value, float | int) else len(d.value)
            if n != size:
                issues.append(Issue((*loc, "value"), f"{d.kind} on {d.target!r} takes "
                                    f"{size} value(s), got {n}"))
        if d.random is not None:
            bad = [a for a in d.random.axes if not 0 <= a < size]
            if bad:
                issues.append(Issue((*loc, "random", "axes"), f"axis {bad[0]} out of range for "
                                    f"a {size}-vector"))
        if d.random is not None:
            end = model.timing.duration if d.random.until is None \
                else min(d.random.until, model.timing.duration)
            events = max(0.0, end - d.random.start) / d.random.every + 1
            if events > limits.MAX_EVENTS:
                issues.append(Issue((*loc, "random", "every"), f"a kick every "
                                    f"{d.random.every:g} s is {events:.3g} events (limit "
                                    f"{limits.MAX_EVENTS:.3g}): raise random.every"))
        when = d.at if d.at is not None else (d.random.start if d.random else 0.0)
        if when > model.timing.duration:
            issues.append(Issue((*loc, "at" if d.at is not None else "random"),
                                f"time {when} is after the end of the run "
                                f"({model.timing.duration} s)"))


def _check_leg_removals(model: ExperimentConfig, interface: Interface, issues: list[Issue]) -> None:
    """remove_leg events, in time order, must leave the legs the legged plant keeps
    (MIN_LEGS_ATTACHED) attached."""
    legs = interface.disturbances.get("remove_leg", {})
    if not legs:
        return
    from hpct.backends.legged.events import MIN_LEGS_ATTACHED  # its rule; no engine
    events = sorted((d.at, i, d.target) for i, d in enumerate(model.disturbances)
                    if d.kind == "remove_leg" and d.at is not None and d.target in legs)
    removed: list[str] = []
    for _, i, target in events:
        if target in removed:
            continue
        removed.append(target)
        left = len(legs) - len(removed)
        if left < MIN_LEGS_ATTACHED:
            issues.append(Issue(("disturbances", i, "target"), f"removing {target} leaves "
                                f"{left} of {len(legs)} legs (removed: {', '.join(removed)});"
                                f" at least {MIN_LEGS_ATTACHED} must stay attached"))
            return


def _check_expectations(model: ExperimentConfig, level_of: dict[str, int], interface: Interface,
                        issues: list[Issue]) -> None:
    for i, e in enumerate(model.expect):
        loc: Loc = ("expect", i, "metric")
        parts = e.metric.split(".")
        head = parts[0]
        problem = metric_problem(e.metric, level_of, interface)
        if problem is not None:
            issues.append(Issue(loc, problem))
        elif head == "plant":
            key = ".".join(parts[1:])
            if e.window is not None and key not in interface.task_metrics:
                issues.append(Issue(("expect", i, "window"), f"plant.{key} is measured while "
                                    "stepping, over the whole run; `window` applies to "
                                    "controllers.* and the plant's task metrics ("
                                    f"{', '.join(interface.task_metrics) or 'none'})"))
        if e.window is not None and head not in ("controllers", "plant"):
            issues.append(Issue(("expect", i, "window"), "`window` applies to controllers.* "
                                "and plant.* task metrics only"))


def metric_problem(metric: str, level_of: dict[str, int], interface: Interface) -> str | None:
    """Why ``metric`` names nothing a run of this config reports, or None if it does."""
    parts = metric.split(".")
    head = parts[0]
    if head == "controllers":
        if len(parts) != 3:
            return "use controllers.NAME.KEY"
        if parts[1] not in level_of:
            return f"no controller named {parts[1]!r}{did_you_mean(parts[1], list(level_of))}"
        if parts[2] not in CONTROLLER_KEYS:
            return (f"controllers have no metric {parts[2]!r}"
                    f"{did_you_mean(parts[2], CONTROLLER_KEYS)}; keys: "
                    f"{', '.join(CONTROLLER_KEYS)}")
        return None
    if head == "plant":
        key = ".".join(parts[1:])
        known = interface.all_metrics
        if key not in known:
            return (f"the plant reports no metric {key!r}{did_you_mean(key, known)}; "
                    f"plant metrics: {', '.join(known) or 'none'}")
        return None
    if len(parts) != 1 or head not in TOP_KEYS:
        return (f"unknown metric {metric!r}"
                f"{did_you_mean(head, [*TOP_KEYS, 'controllers', 'plant'])}")
    return None
