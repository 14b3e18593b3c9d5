"""How far a foot can move from its home before a joint reaches its limit (issue 26,
item 2: a gait's ``reach`` from the leg's workspace).

:func:`leg_workspace` moves the foot, in the body frame, from a home position straight
along each of six directions (fore, aft, out, in, up, down) and solves the leg's inverse
kinematics along the way (Newton steps on the robot's own foot jacobian, from the
previous solution, so the leg keeps its knee on the side it started). It stops where a
joint comes within ``margin`` of one of its limits, or where the foot leaves the leg's
reach (the solve no longer converges: the leg is stretched out); the distance to that
point is the workspace in that direction, found to ``tol``. ``out`` is away from the
body's centre line (+y for a left leg), ``in`` toward it.

:class:`Workspace` gives the plant its ``leg_workspace(leg, home=None, margin=0.1)``:
the robot's own kinematic model and joint limits, the home by default where the foot is
at the standing joint angles. Engine-free: it needs no reset.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

DIRECTIONS = {"fore": (1.0, 0.0, 0.0), "aft": (-1.0, 0.0, 0.0), "out": (0.0, 1.0, 0.0),
              "in": (0.0, -1.0, 0.0), "up": (0.0, 0.0, 1.0), "down": (0.0, 0.0, -1.0)}
STEP = 0.005  # m, the march along a direction before the bisection
FARTHEST = 1.0  # m, searched no farther
SOLVE_TOL = 1e-7  # m, a converged foot position
SOLVE_ITERATIONS = 30


@dataclass(frozen=True)
class LegWorkspace:
    """One leg's workspace about a home: per direction the distance (m) the foot can
    move and what stops it (a joint's name and ``lower`` / ``upper``, or ``reach``)."""

    leg: int
    home: tuple[float, float, float]
    angles: tuple[float, ...]  # the leg's joint angles at the home
    distance: dict[str, float]
    binding: dict[str, str]


def solve(kin: Any, q: np.ndarray, leg: int, target: np.ndarray, jpl: int
          ) -> np.ndarray | None:
    """The leg's joint angles (``q`` with its block changed) putting its foot at
    ``target`` (body frame), by Newton steps from ``q``; None if they do not converge."""
    q = q.copy()
    block = slice(jpl * leg, jpl * leg + jpl)
    for _ in range(SOLVE_ITERATIONS):
        err = target - np.array(kin.foot(q, leg))
        if float(np.linalg.norm(err)) < SOLVE_TOL:
            return q
        jac = kin.foot_jacobian(q, leg)
        q[block] += np.linalg.lstsq(jac, err, rcond=None)[0]
    err = target - np.array(kin.foot(q, leg))
    return q if float(np.linalg.norm(err)) < SOLVE_TOL else None


def _stop(q: np.ndarray | None, low: np.ndarray, high: np.ndarray,
          names: Sequence[str]) -> str | None:
    """What stops the foot at these angles (None: nothing)."""
    if q is None:
        return "reach"
    for k, name in enumerate(names):
        if q[k] < low[k]:
            return f"{name} lower"
        if q[k] > high[k]:
            return f"{name} upper"
    return None


def _along(kin: Any, q0: np.ndarray, leg: int, home: np.ndarray, d: np.ndarray,
           limits: tuple[np.ndarray, np.ndarray, Sequence[str]], jpl: int, tol: float
           ) -> tuple[float, str]:
    """The distance along unit ``d`` from ``home`` the foot can go, and what stops it."""
    low, high, names = limits
    block = slice(jpl * leg, jpl * leg + jpl)
    q, ok, s = q0, 0.0, 0.0
    while s < FARTHEST:
        s = min(s + STEP, FARTHEST)
        nxt = solve(kin, q, leg, home + s * d, jpl)
        why = _stop(None if nxt is None else nxt[block], low, high, names)
        if why is not None:
            break
        assert nxt is not None
        q, ok = nxt, s
    else:
        return FARTHEST, "none"
    bad = s
    while bad - ok > tol:  # bisect between the last angles inside and the first outside
        mid = 0.5 * (ok + bad)
        nxt = solve(kin, q, leg, home + mid * d, jpl)
        inside = _stop(None if nxt is None else nxt[block], low, high, names)
        if inside is None:
            assert nxt is not None
            q, ok = nxt, mid
        else:
            bad, why = mid, inside
    return ok, why


def leg_workspace(kin: Any, stand: Sequence[float], limits: np.ndarray,
                  joints: Sequence[str], leg: int, jpl: int,
                  home: Sequence[float] | None = None, margin: float = 0.1,
                  tol: float = 1e-4) -> LegWorkspace:
    """The workspace of ``leg`` about ``home`` (body frame; default: its foot at the
    ``stand`` angles) with every joint kept ``margin`` rad inside its ``limits`` ((n, 2)
    for all joints, in order); ``joints`` names them (``leg<i>.<role>``)."""
    block = slice(jpl * leg, jpl * leg + jpl)
    q0 = np.array(stand, dtype=float)
    at = np.array(kin.foot(q0, leg) if home is None else home, dtype=float)
    start = solve(kin, q0, leg, at, jpl)
    low, high = limits[block, 0] + margin, limits[block, 1] - margin
    roles = [name.rpartition(".")[2] for name in joints[block]]
    if start is None or _stop(start[block], low, high, roles) is not None:
        raise ValueError(f"leg {leg}: home {tuple(at.round(4).tolist())} is outside the "
                         f"leg's workspace (margin {margin} rad)")
    side = 1.0 if at[1] >= 0.0 else -1.0  # out: away from the centre line
    distance, binding = {}, {}
    for name, d in DIRECTIONS.items():
        unit = np.array(d) * (side if name in ("out", "in") else 1.0)
        distance[name], binding[name] = _along(kin, start, leg, at, unit,
                                               (low, high, roles), jpl, tol)
    return LegWorkspace(leg, (float(at[0]), float(at[1]), float(at[2])),
                        tuple(start[block].tolist()), distance, binding)


class Workspace:
    """The plant's :meth:`leg_workspace` (a part of
    :class:`hpct.backends.legged.plant.LeggedPlant`, which sets the attributes used)."""

    params: Any
    kin: Any
    _jpl: int
    _legs: int

    def leg_workspace(self, leg: int, home: Sequence[float] | None = None,
                      margin: float = 0.1) -> LegWorkspace:
        """How far leg ``leg``'s foot can move from ``home`` (body frame, m; default:
        where the standing joint angles put it) fore, aft, out, in, up and down before a
        joint comes within ``margin`` rad of its limit or the leg is stretched out; by
        the robot's own kinematic model (see :mod:`hpct.backends.legged.workspace`)."""
        if not 0 <= leg < self._legs:
            raise ValueError(f"no leg {leg}: the robot has legs 0 to {self._legs - 1}")
        if not (margin >= 0.0 and math.isfinite(margin)):
            raise ValueError(f"margin {margin} rad: needs a finite value >= 0")
        body = self.params.body
        return leg_workspace(self.kin, body.stance()[1], body.joint_limits(),
                             body.joints(), leg, self._jpl, home, margin)
