"""The ``expect:`` claims: every metric named must be one a run of this config reports
(the top-level keys, ``controllers.NAME.KEY`` of :data:`hpct.metrics.CONTROLLER_KEYS`,
and the plant's metrics).
"""

from __future__ import annotations

from hpct.backends.base import Interface
from hpct.config.errors import Issue, Loc
from hpct.config.models import ExperimentConfig
from hpct.metrics import CONTROLLER_KEYS
from hpct.suggest import did_you_mean

# the scalars hpct.experiment writes at the top of a run's metrics (a layer above this
# one; tests/test_metric_keys.py checks every one a run reports is here)
TOP_KEYS = ("status", "sim_time", "steps", "wall_time", "seed", "diverged_at", "interrupted_at",
            "terminated_at", "truncated_at", "reason", "passed")


def check_expectations(model: ExperimentConfig, level_of: dict[str, int], interface: Interface,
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
