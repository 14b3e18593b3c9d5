"""Disturbances checked against what the plant can deliver: kinds, targets, times,
and the legs a run of remove_leg events leaves attached.
"""

from __future__ import annotations

from hpct.backends.base import Interface
from hpct.config import limits
from hpct.config.errors import Issue, Loc
from hpct.config.models import ExperimentConfig
from hpct.suggest import did_you_mean


def check_disturbances(model: ExperimentConfig, interface: Interface, issues: list[Issue]) -> None:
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


def check_leg_removals(model: ExperimentConfig, interface: Interface, issues: list[Issue]) -> None:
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
