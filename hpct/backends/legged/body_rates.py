"""Joint rates that move a legged robot's body over feet that stay where they are: the
rows of a linkage's ``velocity_rows`` (resolved rate).

A foot fixed on the ground moves in the body frame by ``-(v + w x r)`` when the body moves
at ``v`` and turns at ``w`` (the odometry of :mod:`hpct.backends.legged.sensing` fits ``v``
and the yaw part of ``w`` to exactly that). For a unit rate of one perception (its twist:
``TWISTS``), each leg's foot velocity is known, and the leg's joint rates that produce it
are its foot jacobian's damped inverse applied to it, ``J^T (J J^T + d^2 I)^-1 u``
(damped least squares; with ``d`` 0 and three joints, ``J^-1 u``). The damping ``d`` (m)
keeps the rates bounded where a leg nears a singular pose (stretched, or folded over its
hip). Rotations are about the body's
origin, the point whose velocity ``body.ground_vx`` and ``ground_vy`` report.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from hpct.backends.base import PlantError

# the body's motion each perception measures, as a unit twist (vx, vy, vz, wx, wy, wz) in
# the body frame: the odometry's velocities, the pose's coordinates over the feet
# (hpct.backends.legged.interface; pitch is nose down, roll left side up)
TWISTS = {
    "body.ground_vx": (1, 0, 0, 0, 0, 0), "body.surge": (1, 0, 0, 0, 0, 0),
    "body.ground_vy": (0, 1, 0, 0, 0, 0), "body.sway": (0, 1, 0, 0, 0, 0),
    "body.height": (0, 0, 1, 0, 0, 0),
    "body.roll": (0, 0, 0, 1, 0, 0),
    "body.pitch": (0, 0, 0, 0, 1, 0),
    "body.ground_yaw_rate": (0, 0, 0, 0, 0, 1), "body.yaw": (0, 0, 0, 0, 0, 1),
    "body.gyro_yaw_rate": (0, 0, 0, 0, 0, 1),
}


def unit_foot_velocities(feet: np.ndarray, twists: np.ndarray) -> np.ndarray:
    """Each foot's velocity in the body frame, (len(twists), legs, 3), for each unit body
    twist (vx, vy, vz, wx, wy, wz) over feet fixed on the ground at ``feet`` (legs, 3):
    ``-(v + w x r)``."""
    v, w = twists[:, None, :3], twists[:, None, 3:]
    return -(v + np.cross(w, feet[None, :, :]))


def resolved_rates(jac: np.ndarray, velocities: np.ndarray, damping: float) -> np.ndarray:
    """Joint rates (rows, legs, joints per leg) giving each leg's foot ``velocities``
    (rows, legs, 3) through its jacobian ``jac`` (legs, 3, joints per leg), by damped
    least squares with ``damping`` (m)."""
    jt = jac.transpose(0, 2, 1)
    gram = np.matmul(jac, jt) + damping * damping * np.eye(3)
    return np.matmul(np.matmul(jt, np.linalg.inv(gram))[None], velocities[..., None])[..., 0]


def resolved_rates3(jac: list[float], feet: list[float], twists: list[list[float]],
                    damping: float) -> list[list[float]]:
    """:func:`resolved_rates` of :func:`unit_foot_velocities` for legs of three joints, in
    plain floats (a few legs: several times cheaper than the arrays): ``jac`` the (3, 3)
    blocks row by row and ``feet`` x, y, z per leg, flat; one row per twist, three joint
    rates per leg. The 3 x 3 inverse is the adjugate over the determinant."""
    d2 = damping * damping
    out = [[0.0] * len(feet) for _ in twists]
    for leg in range(len(feet) // 3):
        j0, j1, j2, j3, j4, j5, j6, j7, j8 = jac[9 * leg:9 * leg + 9]
        x, y, z = feet[3 * leg:3 * leg + 3]
        # the gram matrix J J^T + d^2 I (symmetric) and its adjugate
        a, b, c = j0 * j0 + j1 * j1 + j2 * j2 + d2, j0 * j3 + j1 * j4 + j2 * j5, \
            j0 * j6 + j1 * j7 + j2 * j8
        e, f, i = j3 * j3 + j4 * j4 + j5 * j5 + d2, j3 * j6 + j4 * j7 + j5 * j8, \
            j6 * j6 + j7 * j7 + j8 * j8 + d2
        aa, ab, ac = e * i - f * f, c * f - b * i, b * f - c * e
        bb, bc, cc = a * i - c * c, b * c - a * f, a * e - b * b
        det = a * aa + b * ab + c * ac
        for row, (vx, vy, vz, wx, wy, wz) in zip(out, twists, strict=True):
            u0, u1, u2 = -(vx + wy * z - wz * y), -(vy + wz * x - wx * z), \
                -(vz + wx * y - wy * x)
            g0 = (aa * u0 + ab * u1 + ac * u2) / det
            g1 = (ab * u0 + bb * u1 + bc * u2) / det
            g2 = (ac * u0 + bc * u1 + cc * u2) / det
            row[3 * leg] = j0 * g0 + j3 * g1 + j6 * g2
            row[3 * leg + 1] = j1 * g0 + j4 * g1 + j7 * g2
            row[3 * leg + 2] = j2 * g0 + j5 * g1 + j8 * g2
    return out


# each unit twist's (g0, g1, g2): the adjugate (aa ab ac / ab bb bc / ac bc cc) times the
# foot's velocity u = -(v + w x r) over det, with the terms of u's zero components left out
# (the same floats: a sum loses only terms that are exactly zero)
_UNIT = (
    ("-aa / det", "-ab / det", "-ac / det"),  # vx: u = (-1, 0, 0)
    ("-ab / det", "-bb / det", "-bc / det"),  # vy
    ("-ac / det", "-bc / det", "-cc / det"),  # vz
    ("(ab * z - ac * y) / det", "(bb * z - bc * y) / det", "(bc * z - cc * y) / det"),  # wx
    ("(ac * x - aa * z) / det", "(bc * x - ab * z) / det", "(cc * x - ac * z) / det"),  # wy
    ("(aa * y - ab * x) / det", "(ab * y - bb * x) / det", "(ac * y - bc * x) / det"),  # wz
)
_GRAM = """\
    j0, j1, j2, j3, j4, j5, j6, j7, j8 = jac[{j}:{j9}]
    a = j0 * j0 + j1 * j1 + j2 * j2 + d2
    b = j0 * j3 + j1 * j4 + j2 * j5
    c = j0 * j6 + j1 * j7 + j2 * j8
    e = j3 * j3 + j4 * j4 + j5 * j5 + d2
    f = j3 * j6 + j4 * j7 + j5 * j8
    i = j6 * j6 + j7 * j7 + j8 * j8 + d2
    aa = e * i - f * f
    ab = c * f - b * i
    ac = b * f - c * e
    bb = a * i - c * c
    bc = b * c - a * f
    cc = a * e - b * b
    det = a * aa + b * ab + c * ac"""


def unit_rates_source(axes: list[int], place: list[int]) -> str:
    """Python source of ``rates(jac, feet, d2)``: :func:`resolved_rates3` for legs of
    three joints and unit twists (``axes``: each twist's one component of 1, 0-5 for vx,
    vy, vz, wx, wy, wz), written out leg by leg with the zero terms left out (the same
    floats), ``d2`` the damping squared. It returns the rates flat, row by row: joint
    ``j`` of the leg block (3 leg + joint) of twist row ``t`` at ``t * width + place[j]``
    (``place[j]`` -1: not asked for; ``width`` the joints asked for)."""
    width = sum(p >= 0 for p in place)
    lines = ["def rates(jac, feet, d2):"]
    for leg in range(len(place) // 3):
        lines.append(_GRAM.format(j=9 * leg, j9=9 * leg + 9))
        if any(axis >= 3 for axis in axes):
            lines.append(f"    x, y, z = feet[{3 * leg}:{3 * leg + 3}]")
        for row, axis in enumerate(axes):
            lines += [f"    g{k} = {_UNIT[axis][k]}" for k in range(3)]
            for k in range(3):  # J^T g, the leg's joint k
                if place[3 * leg + k] >= 0:
                    lines.append(f"    v{row * width + place[3 * leg + k]} = "
                                 f"j{k} * g0 + j{k + 3} * g1 + j{k + 6} * g2")
    lines.append(f"    return [{', '.join(f'v{n}' for n in range(width * len(axes)))}]")
    return "\n".join(lines) + "\n"


def unit_rates(axes: list[int], place: list[int]
               ) -> Callable[[list[float], list[float], float], list[float]]:
    """The compiled :func:`unit_rates_source`."""
    namespace: dict[str, Any] = {}
    exec(compile(unit_rates_source(axes, place), "<hpct body rates>", "exec"), namespace)
    return namespace["rates"]


class BodyRates:
    """:meth:`body_rates` of :class:`hpct.backends.legged.plant.LeggedPlant` (a part of
    it, which sets the attributes used)."""

    body: Any
    kin: Any
    _fresh: bool
    _want_stepping: bool
    _feet: list[float]
    _jac: list[float] | None
    _list: list[float]
    _jpl: int
    _legs: int
    _rates_plans: dict[tuple[tuple[str, ...], tuple[str, ...]], Any]

    _refresh: Callable[[], None]  # the plant's
    _jacobians: Callable[[], np.ndarray]  # the plant's sensing

    def body_rates(self, perceptions: Sequence[str], wrt: Sequence[str],
                   damping: float) -> np.ndarray:
        """(len(perceptions), len(wrt)): the rate of each joint of ``wrt`` that moves the
        body at a unit rate of each perception (``body.ground_vx``, ``ground_vy`` in m/s,
        ``ground_yaw_rate`` in rad/s) with every foot fixed where it is, at the current
        joint angles (the module docstring has the construction)."""
        if not self._fresh:
            self._refresh()
        key = (tuple(perceptions), tuple(wrt))
        plan = self._rates_plans.get(key)
        if plan is None:
            plan = self._rates_plans[key] = self._rates_plan(*key)
        twists, fast, cols = plan
        q = self._list[6:6 + self._jpl * self._legs]
        feet = self._feet if self._want_stepping else self.kin.legs_at(q, False)[0]
        jac = self._jacobians()  # the tick's, shared with the jacobian rows
        if fast is not None:
            assert self._jac is not None  # its flat floats, made with the array
            return np.array(fast(self._jac, feet, damping * damping)).reshape(
                len(twists), len(cols))
        if self._jpl == 3:
            assert self._jac is not None
            rows = np.array(resolved_rates3(self._jac, feet, twists.tolist(), damping))
        else:
            velocities = unit_foot_velocities(np.reshape(feet, (self._legs, 3)), twists)
            rows = resolved_rates(jac, velocities, damping).reshape(len(twists), -1)
        return rows[:, cols]

    def _rates_plan(self, perceptions: tuple[str, ...], wrt: tuple[str, ...]
                    ) -> tuple[np.ndarray, Any, np.ndarray]:
        """The unit twist of each perception, the rates written out for legs of three
        joints (:func:`unit_rates`; None: other legs, or a joint asked for twice), and
        the flat (leg, joint) index of each joint of ``wrt``."""
        unknown = [p for p in perceptions if p not in TWISTS]
        if unknown:
            raise PlantError(f"body_rates: {unknown[0]!r} is not one of {', '.join(TWISTS)}")
        twists = np.array([TWISTS[p] for p in perceptions], dtype=float)
        cols = [self.body.joints.index(w) for w in wrt]
        fast = None
        if self._jpl == 3 and len(set(cols)) == len(cols):
            place = [-1] * (3 * self._legs)
            for m, col in enumerate(cols):
                place[col] = m
            fast = unit_rates([TWISTS[p].index(1) for p in perceptions], place)
        return twists, fast, np.array(cols, dtype=int)
