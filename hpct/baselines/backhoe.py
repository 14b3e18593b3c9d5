"""HPCT vs resolved-rate control on the pymunk arm: the same plant, lower loops and traverse.

The HPCT side runs a config as it is: the top-level outputs reach the joint-rate
controllers through the Jacobian, ``r = J.T @ o`` (rows normalised). The resolved-rate side
runs the same config, with the same joint-rate controllers, physics, references, seed and
metrics, but routes the top-level outputs through the pseudo-inverse of the same
(unnormalised) Jacobian, ``r = pinv(J) @ o``, so each top-level output is a demanded rate
of its own perception; its top-level gains are its own (:data:`RR_GAINS`), since ``J.T``
and ``pinv(J)`` scale the outputs differently. Jacobian noise and ``frozen`` apply to J
before the inversion. Both sides are runs of :class:`hpct.experiment.Experiment`; every
number of :func:`compare` is a metric of one of those runs.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hpct import packaged
from hpct.baselines import Step, stepped
from hpct.control.linkage import JacobianLinkage
from hpct.experiment import Experiment, Result

TITLE = ("Arm traverses (configs/backhoe*.yaml, arm6.yaml): HPCT (Jacobian-transpose "
         "linkage) vs resolved rate (pseudo-inverse), same plant and joint-rate loops")
CONFIGS = packaged.folder("configs")
NOISE = "levels.joint_rate.linkage.noise={scale: 0.3}"
FROZEN = "levels.joint_rate.linkage.frozen=true"
# top-level (kp, ki) of the resolved-rate side: task errors decay at about kp per second
RR_GAINS = {"reach": (40.0, 120.0), "lift": (40.0, 120.0), "tilt": (40.0, 120.0),
            "equalise": (40.0, 120.0)}


@dataclass(frozen=True)
class Scenario:
    name: str
    config: str  # file name under configs/
    overrides: tuple[str, ...] = ()


SCENARIOS = (
    Scenario("backhoe", "backhoe.yaml"),
    Scenario("backhoe, J noise 30 %", "backhoe.yaml", (NOISE,)),
    Scenario("vertical dipper", "backhoe_vertical_dipper.yaml"),
    Scenario("vertical dipper, frozen J", "backhoe_vertical_dipper.yaml", (FROZEN,)),
    Scenario("4 joints", "backhoe4.yaml"),
    Scenario("6 joints", "arm6.yaml"),
)
QUICK = ("backhoe",)


class PinvLinkage:
    """``pinv(J).T`` of a jacobian linkage (the ``(n_upper, n_lower)`` convention)."""

    def __init__(self, inner: JacobianLinkage) -> None:
        self.inner = inner
        self.matrix: np.ndarray = np.zeros_like(inner.matrix)
        self._evaluations = -1

    def update(self, tick: int) -> None:
        self.inner.update(tick)
        if self.inner.evaluations != self._evaluations:
            self.matrix = np.linalg.pinv(self.inner.matrix).T
            self._evaluations = self.inner.evaluations


class ResolvedRate(Experiment):
    """The experiment with every jacobian linkage replaced by its pseudo-inverse."""

    def build_hierarchy(self, plant: Any, noise_rng: np.random.Generator) -> Any:
        hierarchy = super().build_hierarchy(plant, noise_rng)
        for level in hierarchy.levels:
            if isinstance(level.linkage, JacobianLinkage):
                level.linkage.normalize = "none"
                level.linkage = PinvLinkage(level.linkage)  # type: ignore[assignment]
        return hierarchy


def rr_overrides(config: Path) -> list[str]:
    """``--set`` overrides giving the top-level controllers the resolved-rate gains."""
    import hpct

    top = hpct.load(config).resolved.levels[0]  # resolved: the config may extend another
    out = []
    for c in top.controllers:
        kp, ki = RR_GAINS[c.name if c.name in RR_GAINS else "equalise"]
        out += [f"levels.{top.name}.controllers.{c.name}.kp={kp}",
                f"levels.{top.name}.controllers.{c.name}.ki={ki}"]
    return out


def run(scenario: Scenario, controller: str) -> tuple[list[str], Result]:
    """One run: (the overrides used, its result). controller: "HPCT" or "resolved rate"."""
    import hpct

    path = CONFIGS / scenario.config
    overrides = list(scenario.overrides)
    if controller == "HPCT":
        return overrides, hpct.load(path, overrides=overrides).run()
    overrides = rr_overrides(path) + overrides
    base = hpct.load(path, overrides=overrides)
    return overrides, ResolvedRate(base.resolved, base.seed).run()


def row(scenario: Scenario, controller: str) -> dict[str, object]:
    overrides, result = run(scenario, controller)
    m = result.metrics
    plant = m["plant"]

    def scaled(key: str, factor: float) -> float | None:
        value = plant.get(key)
        return None if value is None else float(value) * factor

    return {
        "scenario": scenario.name,
        "controller": controller,
        "status": m["status"],
        "path dev mm": scaled("path_max_deviation", 1000.0),
        "path rms mm": scaled("path_rms_deviation", 1000.0),
        "tilt err deg": plant.get("tilt_max_error_deg"),
        "equalise err deg": plant.get("equalise_max_error_deg"),
        "reach final mm": 1000.0 * float(m["controllers"]["reach"]["final_error"])
        if m["status"] == "ok" else None,
        "peak torque frac": plant.get("max_torque_fraction"),
        "config": f"configs/{scenario.config}",
        "overrides": "; ".join(overrides),
    }


def runs(quick: bool = False) -> int:
    """How many runs :func:`compare` makes."""
    return 2 * sum(1 for s in SCENARIOS if not quick or s.name in QUICK)


def compare(quick: bool = False, step: Step | None = None) -> list[dict[str, object]]:
    """Both controllers on every scenario (``quick``: the plain backhoe traverse only);
    ``step`` is called after each run."""
    chosen = [s for s in SCENARIOS if not quick or s.name in QUICK]
    return [stepped(row(s, c), step) for s in chosen for c in ("HPCT", "resolved rate")]
