"""Rates, not angles: the standing quadruped with a wrong kinematic model, two ways.

The HPCT side is ``configs/quadruped.yaml``: body controllers demand joint *rates* through
the fixed ``legged`` linkage; pitch, roll, yaw, surge and sway are perceived through the
robot's kinematic model, height by a range sensor. The conventional side is
``configs/quadruped_ik.yaml``: joint-*angle* controllers whose references are the inverse
kinematics of the demanded body pose (0.30 m high, level, each foot under its knee),
computed with the robot's kinematic model, above the same PI joint-rate loops.

Both get the same wrong model: the plant parameter ``body.kinematic_errors`` scales the thigh
and shin lengths the model assumes, per leg (the real links stay as they are), and the IK
side solves with the same wrong lengths. The errors are :data:`PATTERNS` times 10 % or
20 %: every link longer, every link shorter, or mixed (front thighs long and rear thighs
short, left shins long and right shins short). Every number of :func:`compare` is a
metric of one run through :func:`hpct.load`, over :data:`WINDOW` (the stance held): the
body height's RMS and largest error against 0.30 m (``body.height`` is the range
sensor's, the truth on flat ground), the largest world tilt (the simulator's truth) and
the largest tilt the robot perceives relative to its feet.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

from hpct import packaged
from hpct.baselines import Step, stepped

TITLE = ("Quadruped standing with a wrong kinematic model (link lengths x (1 + e)): HPCT "
         "rate hierarchy vs joint-angle references from inverse kinematics")
CONFIGS = packaged.folder("configs")
HPCT_CONFIG = CONFIGS / "quadruped.yaml"
IK_CONFIG = CONFIGS / "quadruped_ik.yaml"
HEIGHT = 0.30  # m, the demanded body height (both configs' reference)
WINDOW = (4.0, None)  # s: the stance held, after both have risen (IK settles at 2.7 s)
# per leg (thigh sign, shin sign); legs 0/1 front left/right, 2/3 rear left/right
PATTERNS: dict[str, tuple[tuple[int, int], ...]] = {
    "longer": ((1, 1), (1, 1), (1, 1), (1, 1)),
    "shorter": ((-1, -1), (-1, -1), (-1, -1), (-1, -1)),
    "mixed": ((1, 1), (1, -1), (-1, 1), (-1, -1)),
}
SIZES = (0.1, 0.2)
QUICK = (("longer", 0.1), ("mixed", 0.1))


@dataclass(frozen=True)
class Case:
    """One wrong model: a pattern of signs times a size."""

    pattern: str
    size: float

    @property
    def label(self) -> str:
        return "exact" if self.size == 0 else f"{self.pattern} {self.size:.0%}"

    def errors(self) -> list[list[float]]:
        signs = PATTERNS[self.pattern]
        return [[self.size * t, self.size * s] for t, s in signs]


def cases(quick: bool = False) -> list[Case]:
    """The exact model, then every pattern at every size (``quick``: one)."""
    chosen = QUICK if quick else tuple((p, s) for s in SIZES for p in PATTERNS)
    return [Case("longer", 0.0), *(Case(p, s) for p, s in chosen)]


def leg_ik(reach: float, z: float, thigh: float, shin: float) -> tuple[float, float]:
    """(pitch, knee) putting the foot at ``reach`` outward and ``z`` (body frame, z up) from
    the hip, for a model with these link lengths; knee bent down (negative)."""
    c = (reach * reach + z * z - thigh * thigh - shin * shin) / (2.0 * thigh * shin)
    knee = -math.acos(max(-1.0, min(1.0, c)))
    pitch = math.atan2(z, reach) - math.atan2(shin * math.sin(knee), thigh + shin * math.cos(knee))
    return pitch, knee


def ik_references(case: Case) -> dict[str, float]:
    """Joint-angle references of the IK config for this model: each foot where the real
    stance at ``HEIGHT`` puts it (under the knee, level body), solved with the model's
    lengths."""
    import hpct
    from hpct.backends.legged.body import BuiltinBody
    from hpct.backends.legged.procedural import stance_for_height

    body = hpct.load(IK_CONFIG).resolved.params.body
    assert isinstance(body, BuiltinBody)
    geom = body.geometry
    pitch0, _ = stance_for_height(geom, HEIGHT)
    reach = geom.thigh_length * math.cos(pitch0)  # shin vertical: the foot under the knee
    z = -(HEIGHT - geom.foot_radius)
    refs: dict[str, float] = {}
    for leg, (e1, e2) in enumerate(case.errors()):
        pitch, knee = leg_ik(reach, z, geom.thigh_length * (1 + e1), geom.shin_length * (1 + e2))
        refs |= {f"leg{leg}_yaw_angle": 0.0, f"leg{leg}_pitch_angle": pitch,
                 f"leg{leg}_knee_angle": knee}
    return refs


def overrides(controller: str, case: Case) -> list[str]:
    """The ``--set`` overrides of one row: the wrong model, and for IK its references."""
    out = [f"plant.params.body.kinematic_errors={json.dumps(case.errors())}",
           f"metrics.plant_window={json.dumps(list(WINDOW))}"]
    if controller == "IK angles":
        out += [f"references.{name}={value!r}" for name, value in ik_references(case).items()]
    return out


def run(controller: str, case: Case) -> dict[str, Any]:
    """One row: run the config of ``controller`` with this model; the row's numbers."""
    import hpct

    config = HPCT_CONFIG if controller == "HPCT rates" else IK_CONFIG
    result = hpct.load(config, overrides=overrides(controller, case)).run()
    plant = result.metrics["plant"]
    return {
        "model": case.label,
        "controller": controller,
        "status": result.status,
        "fell": plant["fell"],
        "height rms mm": _mm(plant["height_rms_error"]),
        "height max mm": _mm(plant["max_height_error"]),
        "world tilt deg": plant["max_world_tilt_deg"],
        "perceived tilt deg": plant["max_rel_tilt_deg"],
    }


def _mm(value: float | None) -> float | None:
    return None if value is None else 1000.0 * value


def runs(quick: bool = False) -> int:
    """How many runs :func:`compare` makes."""
    return 2 * len(cases(quick))


def compare(quick: bool = False, step: Step | None = None) -> list[dict[str, object]]:
    """Two rows (HPCT, IK) per wrong model; each number measured from a run; ``step`` is
    called after each run."""
    return [stepped(run(name, case), step) for case in cases(quick)
            for name in ("HPCT rates", "IK angles")]
