"""The ``kinematic`` linkage pattern: body controllers over the joint-rate controllers of
any legged plant, computed from the plant's kinematics at its standing pose instead of
written by hand.

The paper chose the ``legged`` pattern's 1/0/-1 entries by physical intuition. Here each
row is worked out from two derivatives at the standing pose (the plant's
``Interface.stance``: its kinematics, the standing joint angles, the joints per leg):

* the *coordinated* motion of a body degree of freedom: the joint rates that move the
  body in that degree of freedom alone while every foot stays where it is on the ground.
  The feet then move in the body frame by one rigid motion t (a twist: rotation w,
  translation v, each foot by ``w x foot + v``); the twist for a unit change of the one
  degree of freedom is ``M^-1 e_k``, where ``M`` maps a twist to the change of the six
  body perceptions, and each leg's joint rates follow from its foot jacobian
  (least squares: ``pinv(J_foot) (w x foot + v)``);
* the *direct* derivative ``d(body dof)/d(joint)`` (the body perceptions' jacobian).

A row listed in ``coordinated`` (default ``[height, pitch]``) takes the coordinated
motion; any other row keeps only the joints whose direct derivative has the same sign as
their coordinated rate (the joints that move the degree of freedom by themselves). In
both, a joint whose rate is under ``threshold`` (default 0.6) of the largest of its leg in
that row is 0 (as is any under a millionth of the row's largest: rounding), and
``values: sign`` (default) keeps the sign of the others, ``values: normalised`` their
value over the row's largest, ``values: rates`` the rates themselves (with every row
coordinated and threshold 0, an output of 1 then asks for that degree of freedom to change
at 1 unit/s: the controller's gain is its bandwidth). On the built-in robot this
reproduces the hand-written ``legged`` pattern with ``knees: true`` exactly
(``coordinated: []`` gives ``knees: false``; see tests/test_urdf.py).

Rows are recognised as in the ``legged`` pattern (``body.<height|pitch|roll|yaw|surge|
sway>``), columns by the joint each lower controller's rate signal belongs to
(``Interface.joint_rates``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from hpct.control.legged_pattern import ROWS, _main_signal, _row_kind
from hpct.control.patterns import ControllerInfo, PatternError

OPTIONS = {"coordinated", "threshold", "values"}
TINY = 1e-6  # relative size below which a derivative counts as zero


def motions(kin: Any, q0: list[float], jpl: int, legs: int) -> tuple[np.ndarray, np.ndarray]:
    """(coordinated, direct): (6, legs * jpl) each, rows in :data:`ROWS` order."""
    q = np.asarray(q0, dtype=float)
    feet = np.array([kin.foot(q0, leg) for leg in range(legs)])
    inv = [np.linalg.pinv(np.asarray(kin.foot_jacobian(q0, leg), dtype=float))
           for leg in range(legs)]

    def joint_rates(twist: np.ndarray) -> np.ndarray:
        moves = np.cross(twist[:3], feet) + twist[3:]
        return np.concatenate([inv[leg] @ moves[leg] for leg in range(legs)])

    def pose_change(dq: np.ndarray, h: float = 1e-6) -> np.ndarray:
        plus = np.asarray(kin.pose((q + h * dq).tolist()))
        minus = np.asarray(kin.pose((q - h * dq).tolist()))
        return (plus - minus) / (2 * h)

    m = np.stack([pose_change(joint_rates(e)) for e in np.eye(6)], axis=1)
    try:
        twists = np.linalg.solve(m, np.eye(6))
    except np.linalg.LinAlgError:
        raise PatternError("kinematic pattern: the body pose cannot be moved one degree "
                           "of freedom at a time from this stance (singular legs)") from None
    coordinated = np.stack([joint_rates(twists[:, k]) for k in range(6)])
    direct = np.stack([pose_change(e) for e in np.eye(legs * jpl)], axis=1)
    return coordinated, direct


def matrix(coordinated: np.ndarray, direct: np.ndarray, jpl: int, rows: list[str],
           coordinated_rows: set[str], threshold: float, values: str) -> np.ndarray:
    """The (6, joints) pattern from the two motions (rows in :data:`ROWS` order)."""
    out = np.zeros_like(coordinated)
    for k, kind in enumerate(rows):
        row = coordinated[k].copy()
        if kind not in coordinated_rows:
            d = direct[k]
            significant = np.abs(d) > TINY * max(float(np.abs(d).max()), 1e-12)
            row = np.where(significant & (np.sign(d) == np.sign(row)), row, 0.0)
        top = float(np.abs(row).max())
        if top <= 0:
            continue
        blocks = np.abs(row).reshape(-1, jpl)
        leg_top = blocks.max(axis=1, keepdims=True)
        keep = (leg_top > TINY * top) & (blocks >= threshold * leg_top) & (blocks > TINY * top)
        row = np.where(keep.ravel(), row, 0.0)
        out[k] = {"sign": np.sign(row), "normalised": row / top, "rates": row}[values]
    return out


def kinematic(upper: list[ControllerInfo], lower: list[ControllerInfo],
              options: dict[str, Any], interface: Any) -> np.ndarray:
    """The (len(upper), len(lower)) body-to-joint matrix."""
    unknown = set(options) - OPTIONS
    if unknown:
        raise PatternError(f"kinematic pattern: unknown options {sorted(unknown)}; options: "
                           f"{', '.join(sorted(OPTIONS))}")
    stance = getattr(interface, "stance", None)
    if stance is None:
        raise PatternError("kinematic pattern: this plant has no standing-pose kinematics "
                           "(a legged plant has)")
    coordinated_rows = options.get("coordinated", ["height", "pitch"])
    if not isinstance(coordinated_rows, list) or not all(
            isinstance(row, str) and row in ROWS for row in coordinated_rows):
        raise PatternError(f"kinematic pattern: coordinated must be a list of "
                           f"{', '.join(ROWS)}")
    threshold = options.get("threshold", 0.6)
    if not isinstance(threshold, int | float) or not 0 <= threshold <= 1:
        raise PatternError("kinematic pattern: threshold must be a number in [0, 1]")
    values = options.get("values", "sign")
    if values not in ("sign", "normalised", "rates"):
        raise PatternError("kinematic pattern: values must be sign, normalised or rates")
    kinds = [_row_kind(u) for u in upper]
    joint_of = dict(zip(interface.joint_rates, interface.joints, strict=True))
    cols = []
    for c in lower:
        joint = joint_of.get(_main_signal(c))
        if joint is None:
            raise PatternError(f"kinematic pattern: lower controller {c.name!r} does not "
                               "perceive a joint rate")
        cols.append(interface.joints.index(joint))
    kin, q0, jpl = stance()
    legs = len(q0) // jpl
    coordinated, direct = motions(kin, q0, jpl, legs)
    full = matrix(coordinated, direct, jpl, list(ROWS), set(coordinated_rows), float(threshold),
                  values)
    return full[[ROWS.index(k) for k in kinds]][:, cols]
