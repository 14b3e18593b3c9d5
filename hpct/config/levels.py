"""The levels of a config resolved against the plant's interface: each controller
expanded (``each:``), its perception and gains filled in, a gait level's generated
channels, and the actuators each controller writes.
"""

from __future__ import annotations

import fnmatch
from typing import Any

import numpy as np

from hpct.backends.base import Interface
from hpct.config.errors import Issue, Loc
from hpct.config.gait import settings as gait_settings
from hpct.config.models import Controller, ExperimentConfig, GainsConfig, LevelConfig
from hpct.config.resolved import ControllerSpec, LevelSpec
from hpct.config.sequence import Channel, Sequence
from hpct.config.sequence import settings as sequence_settings
from hpct.control.gait import (
    GaitSettings,
    UnknownGaitPattern,
    channel_names,
    channel_perceptions,
)
from hpct.control.gait import default_min_support as gait_min_support
from hpct.control.gait import offsets as gait_offsets
from hpct.suggest import did_you_mean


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


def resolve_levels(model: ExperimentConfig, interface: Interface,
                    issues: list[Issue]) -> list[LevelSpec]:
    readable = set(interface.readable)
    seen_levels: dict[str, Loc] = {}
    seen: dict[str, Loc] = {}
    levels = []
    for li, level in enumerate(model.levels):
        lloc: Loc = ("levels", li)
        if level.name in seen_levels:
            issues.append(Issue((*lloc, "name"), f"duplicate level name {level.name!r}",
                                ((*seen_levels[level.name], "name"),)))
        seen_levels.setdefault(level.name, lloc)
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
                                        f"{spec.name!r}", ((*seen[spec.name], "name"),)))
                seen[spec.name] = cloc
                ctrls.append(spec)
        sequence = None
        if level.sequence is not None:
            sequence = sequence_settings(level.sequence, len(ctrls))
            ctrls += _channels(level.sequence, lloc, seen, readable, issues)
        levels.append(LevelSpec(level.name, ctrls, level.linkage, None, lloc, gait,
                                sequence=sequence))
    return levels


def _channels(seq: Sequence, loc: Loc, seen: dict[str, Loc], readable: set[str],
              issues: list[Issue]) -> list[ControllerSpec]:
    """A sequence's channels as controllers (after the level's own)."""
    out = []
    for ci, ch in enumerate(seq.channels):
        cloc: Loc = (*loc, "sequence", "channels", ci)
        if ch.name in seen:
            issues.append(Issue((*cloc, "name"), f"duplicate controller name {ch.name!r}",
                                ((*seen[ch.name], "name"),)))
        seen[ch.name] = cloc
        out.append(_channel(ch, cloc, readable, issues))
    return out


def _channel(ch: Channel, loc: Loc, readable: set[str], issues: list[Issue]) -> ControllerSpec:
    """A sequence's channel as a controller: its perception, no gains of its own."""
    raw = ch.perceive if ch.perceive is not None else {}
    perception = {raw: 1.0} if isinstance(raw, str) else {k: float(w) for k, w in raw.items()}
    for signal in perception:
        if signal not in readable:
            where = (*loc, "perceive") if isinstance(raw, str) else (*loc, "perceive", signal)
            issues.append(Issue(where, f"the plant has no signal {signal!r}"
                                f"{did_you_mean(signal, sorted(readable))}"))
    return ControllerSpec(
        name=ch.name, perception=perception, kp=0.0, ki=0.0, kd=0.0, d_filter=0.0,
        low=-np.inf, high=np.inf, i_limit=np.inf, bias=0.0, settle_band=None,
        actuator=None, drives=[], loc=loc)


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
    try:
        offsets = list(g.offsets) if g.offsets is not None \
            else gait_offsets(g.pattern or "", legs, g.duty)
    except UnknownGaitPattern as exc:
        issues.append(Issue((*gloc, "pattern"), str(exc)))
        return None, []
    if len(offsets) != legs:
        issues.append(Issue((*gloc, "offsets"), f"{len(offsets)} phase offsets for a plant "
                            f"with {legs} legs"))
        return None, []
    min_support = g.min_support if g.min_support is not None else gait_min_support(offsets)
    if min_support > legs - 1:
        issues.append(Issue((*gloc, "min_support"), f"min_support {min_support} leaves no leg "
                            f"free to step ({legs} legs)"))
    try:
        settings = gait_settings(g, offsets, min_support, legs)
    except UnknownGaitPattern as exc:
        issues.append(Issue((*gloc, "pattern"), str(exc)))
        return None, []
    regroup = settings.recovery.regroup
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
        p_filter=float(_gain(ctrl, d, "p_filter") or 0.0),
        **_rate_blend(ctrl, values, d, loc, readable, issues),
    )


def _rate_blend(ctrl: Controller, values: dict[str, str], d: GainsConfig, loc: Loc,
                readable: set[str], issues: list[Issue]) -> dict[str, Any]:
    """``rate_of`` (filled in, a readable signal) and its ``rate_blend``, which it needs."""
    if ctrl.rate_of is None:
        return {}
    signal = _fill(ctrl.rate_of, values)
    if signal not in readable:
        issues.append(Issue((*loc, "rate_of"), f"the plant has no signal {signal!r}"
                            f"{did_you_mean(signal, sorted(readable))}"))
    blend = _gain(ctrl, d, "rate_blend")
    if blend is None:
        issues.append(Issue((*loc, "rate_of"), "rate_of needs rate_blend: the time "
                            "constant, s, of the blend (here or in the level's defaults)"))
        blend = 0.0
    return {"rate_of": signal, "rate_blend": float(blend)}


def check_actuators(model: ExperimentConfig, levels: list[LevelSpec], interface: Interface,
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
