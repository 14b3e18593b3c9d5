"""The ``legged`` linkage pattern: six body controllers over the joint-rate controllers of
N legs, entries 1, 0 or -1, uniform in the number of leg pairs.

Rows are recognised by the upper controllers' perceptions (the signal's last part, e.g.
``body.height`` -> height; the controller's name as a fallback), columns by the lower
controllers' perceptions ``leg<i>.<yaw|pitch|knee>.rate``, so neither order matters.
Leg ``2k`` is the left and ``2k + 1`` the right leg of pair ``k``, pair 0 at the front;
joint signs follow :mod:`hpct.backends.legged.procedural` (pitch up lifts the foot, knee up
swings the foot outward, yaw counter-clockwise from above). The intuition per row:

* height: to rise, push every thigh down (pitch -1) and open every knee (+1) so the
  shins stay upright;
* pitch (nose down positive): shorten the front legs and lengthen the rear ones (pitch
  +1 / -1, knees the opposite); middle pairs of an odd number of pairs take no part;
* roll (left side up positive): lengthen the left legs, shorten the right (pitch -1 / +1);
* yaw (counter-clockwise positive): swing every shoulder clockwise (yaw -1); with the
  ``yaw_knees`` option w, also move the front and rear feet along the radius as a turn
  about the body centre needs (front left in, front right out, rear left out, rear right
  in: knee -w on the left front and right rear legs, +w on the others);
* surge (forward positive): swing the feet backward (left yaw +1, right yaw -1);
* sway (leftward positive): draw the left feet in and push the right feet out (left knee
  -1, right knee +1);
* load (a controller perceiving ``leg<i>.load_excess``, one per leg): as height, on leg
  i alone (to shed load, that leg is shortened).

Options: ``knees`` (default true) adds the knee terms of the height and pitch rows;
``legs`` fixes the number of legs instead of inferring it from the lower controllers;
``yaw_knees`` (default 0) weights the knee terms of the yaw row (0.5 matches the default
legged robot: a foot 0.25 m fore or aft of the centre, shin 0.26 m, shoulder 0.16 m from
its foot).
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from hpct.control.patterns import ControllerInfo, PatternError

ROWS = ("height", "pitch", "roll", "yaw", "surge", "sway")
JOINT_RE = re.compile(r"(?:^|\.)leg(\d+)\.(yaw|pitch|knee)(?:\.|$)")
LEG_RE = re.compile(r"(?:^|\.)leg(\d+)\.")  # any leg's signal (any robot's joint names)
LOAD_RE = re.compile(r"^leg(\d+)\.load_excess$")  # a per-leg load row


def _main_signal(info: ControllerInfo) -> str:
    if not info.perception:
        return info.name
    return max(info.perception.items(), key=lambda kv: abs(kv[1]))[0]


def _row_kind(info: ControllerInfo) -> str:
    for candidate in (_main_signal(info).rsplit(".", 1)[-1], info.name):
        if candidate in ROWS:
            return candidate
    raise PatternError(
        f"legged pattern: cannot tell which body degree of freedom controller "
        f"{info.name!r} controls (perceive one of body.{{{','.join(ROWS)}}})"
    )


def _column(info: ControllerInfo) -> tuple[int, str]:
    m = JOINT_RE.search(_main_signal(info))
    if m is None:
        raise PatternError(
            f"legged pattern: lower controller {info.name!r} does not perceive a "
            "leg<i>.<yaw|pitch|knee> rate"
        )
    return int(m.group(1)), m.group(2)


def entry(kind: str, leg: int, joint: str, pairs: int, knees: bool = True,
          yaw_knees: float = 0.0) -> float:
    """Weight from body controller ``kind`` to ``joint`` of ``leg``."""
    side = 1.0 if leg % 2 == 0 else -1.0
    pair = leg // 2
    front = float(np.sign((pairs - 1) / 2.0 - pair))  # +1 front half, -1 rear, 0 middle
    if kind == "height":
        return {"pitch": -1.0, "knee": 1.0 if knees else 0.0}.get(joint, 0.0)
    if kind == "pitch":
        return {"pitch": front, "knee": -front if knees else 0.0}.get(joint, 0.0)
    if kind == "roll":
        return -side if joint == "pitch" else 0.0
    if kind == "yaw":
        if joint == "knee":
            return -side * front * yaw_knees if yaw_knees else 0.0
        return -1.0 if joint == "yaw" else 0.0
    if kind == "surge":
        return side if joint == "yaw" else 0.0
    if kind == "sway":
        return -side if joint == "knee" else 0.0
    raise PatternError(f"legged pattern: unknown row {kind!r}")


def legged(upper: list[ControllerInfo], lower: list[ControllerInfo],
           options: dict[str, Any]) -> np.ndarray:
    """The (len(upper), len(lower)) body-to-joint matrix."""
    unknown = set(options) - {"knees", "legs", "yaw_knees"}
    if unknown:
        raise PatternError(f"legged pattern: unknown options {sorted(unknown)}")
    loads = [LOAD_RE.match(_main_signal(u)) for u in upper]
    kinds = ["load" if m else _row_kind(u) for u, m in zip(upper, loads, strict=True)]
    cols = [_column(c) for c in lower]
    legs = int(options.get("legs", max(leg for leg, _ in cols) + 1))
    if legs % 2:
        legs += 1  # the highest-numbered leg's partner has no controller
    knees = bool(options.get("knees", True))
    yaw_knees = float(options.get("yaw_knees", 0.0))
    out = np.zeros((len(upper), len(lower)))
    for i, kind in enumerate(kinds):
        m = loads[i]
        for j, (leg, joint) in enumerate(cols):
            if m is not None:  # as height, on its own leg only
                out[i, j] = entry("height", leg, joint, legs // 2, knees) \
                    if leg == int(m.group(1)) else 0.0
            else:
                out[i, j] = entry(kind, leg, joint, legs // 2, knees, yaw_knees)
    return out
