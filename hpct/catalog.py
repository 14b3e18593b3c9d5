"""What `hpct list` shows: every plant's interface at its default parameters."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel

from hpct.backends.registry import all_specs
from hpct.control.patterns import names as pattern_names


def _params(params: BaseModel, hidden: tuple[str, ...] = (), prefix: str = ""
            ) -> dict[str, dict[str, Any]]:
    """Each parameter's default and description; a group of parameters (a nested model,
    as the legged plant's ``body`` or ``terrain``) as its members, ``group.name``."""
    out: dict[str, dict[str, Any]] = {}
    for name, f in type(params).model_fields.items():
        if name in hidden:  # inherited, unused
            continue
        value = getattr(params, name)
        if isinstance(value, BaseModel):
            out |= _params(value, prefix=f"{prefix}{name}.")
        else:
            out[prefix + name] = {"default": value, "description": f.description or ""}
    return out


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
            "params": _params(params, getattr(spec.params, "hidden_params", ())),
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
