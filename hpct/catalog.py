"""What `hpct list` shows: every plant's interface at its default parameters."""

from __future__ import annotations

from typing import Any

from hpct.backends.registry import all_specs
from hpct.control.patterns import names as pattern_names


def catalog() -> dict[str, Any]:
    plants = []
    for spec in all_specs():
        params = spec.params()
        iface = spec.describe(params)
        plants.append({
            "backend": spec.backend,
            "model": spec.model,
            "summary": spec.summary,
            "linear": spec.linear,
            "params": {
                name: {"default": getattr(params, name), "description": f.description or ""}
                for name, f in spec.params.model_fields.items()
                if name not in getattr(spec.params, "hidden_params", ())  # inherited, unused
            },
            "signals": list(iface.signals),
            "actuators": list(iface.actuators),
            "kinematics": list(iface.kinematics),
            "joints": list(iface.joints),
            "metrics": list(iface.metrics),
            "task_metrics": list(iface.task_metrics),
            "records": list(iface.records),
            "disturbances": {k: list(v) for k, v in iface.disturbances.items()},
        })
    return {"plants": plants, "patterns": pattern_names()}
