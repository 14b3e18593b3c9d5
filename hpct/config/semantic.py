"""Checks that need the plant's interface, and the resolved form the core runs.

Works from the plant's :class:`~hpct.backends.base.PlantSpec` only: no engine is imported.
:func:`resolve` checks the plant, its parameters and the timing here, and calls one module
per concept for the rest: :mod:`~hpct.config.levels` (controllers and actuators),
:mod:`~hpct.config.linkages`, :mod:`~hpct.config.drives`, :mod:`~hpct.config.disturbances`
and :mod:`~hpct.config.claims` (``expect:``); the result's types are in
:mod:`~hpct.config.resolved`.
"""

from __future__ import annotations

import os

from pydantic import ValidationError

from hpct.backends.base import Interface
from hpct.backends.registry import UnknownPlant, backends, get_spec
from hpct.config import limits
from hpct.config.claims import TOP_KEYS, check_expectations, metric_problem
from hpct.config.disturbances import check_disturbances, check_leg_removals
from hpct.config.drives import check_drives
from hpct.config.errors import Issue, SemanticError
from hpct.config.levels import check_actuators, resolve_levels
from hpct.config.linkages import check_linkages
from hpct.config.models import ExperimentConfig
from hpct.config.resolved import ControllerSpec, Drive, LevelSpec, Resolved
from hpct.metrics import CONTROLLER_KEYS
from hpct.suggest import did_you_mean
from hpct.timestep import substeps

__all__ = ["CONTROLLER_KEYS", "TOP_KEYS", "ControllerSpec", "Drive", "LevelSpec", "Resolved",
           "metric_problem", "resolve"]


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
    try:
        substeps(control_dt, physics_dt)
    except ValueError as exc:
        issues.append(Issue(("timing", "control_dt"), str(exc)))
    if model.timing.duration < control_dt:
        issues.append(Issue(("timing", "duration"), "duration is shorter than one control tick"))

    levels = resolve_levels(model, interface, issues)
    _check_size(model, levels, interface, physics_dt, control_dt, issues)
    level_of = {c.name: i for i, lv in enumerate(levels) for c in lv.controllers}
    check_actuators(model, levels, interface, issues)
    check_linkages(model, levels, interface, issues)
    check_drives(model, levels, issues)
    for name in model.references:
        if name not in level_of:
            issues.append(Issue(("references", name), f"no controller named {name!r}"
                                f"{did_you_mean(name, list(level_of))}"))
    check_disturbances(model, interface, issues)
    check_leg_removals(model, interface, issues)
    check_expectations(model, level_of, interface, issues)
    _check_delay_above(getattr(params, "randomise", None), levels, issues)
    if issues:
        raise SemanticError(issues)
    return Resolved(model, spec, params, interface, levels, physics_dt, control_dt,
                    dict(model.references), source, level_of)


def _check_delay_above(randomise: object, levels: list[LevelSpec],
                       issues: list[Issue]) -> None:
    """``plant.params.randomise.delay_above`` names a level with a level above it."""
    name = getattr(randomise, "delay_above", None)
    if name is None:
        return
    names = [lv.name for lv in levels]
    loc = ("plant", "params", "randomise", "delay_above")
    if name not in names:
        issues.append(Issue(loc, f"no level named {name!r}" + (
            did_you_mean(name, names) or f"; levels: {', '.join(names)}")))
    elif names.index(name) == 0:
        issues.append(Issue(loc, f"{name!r} is the top level: no level is above it for the "
                            "delays to enter (leave delay_above out for the whole hierarchy)"))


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
