"""The pose fit: the body's attitude, heading and offset relative to its feet, from the
joint angles (the robot's own kinematic model, never the simulator's world positions).

:class:`Kinematics` fits over the built-in robot's three-joint legs (their forward
kinematics inlined, in plain floats: for 4 to 12 legs this beats numpy's per-call
overhead); :class:`ChainKinematics` over a URDF robot's leg chains. Both keep the support
set (the feet the pose is fitted over) and the footholds (where lifted feet were last
down). The signs and frames are those of :mod:`hpct.backends.legged.plant`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from hpct.backends.legged.procedural import LegGeometry
from hpct.backends.legged.urdf_model import Chain


class Kinematics:
    """Forward kinematics of the body relative to its feet.

    ``pose(q)`` gives (height proxy, pitch, roll, yaw, surge, sway) from the flat joint
    angle sequence (yaw, pitch, knee per leg). The height proxy is the distance from the
    body origin to the plane through the feet's contact points (used only for jacobians;
    ``body.height`` itself is sensed). Plain Python floats: for 4 to 12 legs this beats
    numpy's per-call overhead.

    The pose is taken over a *support set* of legs (:meth:`set_support`): the attached legs
    by default, or those whose feet bear load when the plant senses stance. The plane and
    the heading fit use the support feet only; surge and sway are measured from where the
    centroid of all attached feet would be if the support feet held their nominal shape,
    so lifting a leg does not move the point the body is held over. A support set of fewer
    than three feet cannot define a plane: the plane then comes from every attached foot.
    With footholds (:meth:`use_footholds`) the plane comes from every attached foot, each
    where it is while in the support set and where it last was otherwise; with a settling
    time (:meth:`use_footholds`), a foot that touches down moves from where it last was
    to where it stands over that time.
    """

    def __init__(self, geom: LegGeometry, nominal: np.ndarray,
                 errors: Sequence[tuple[float, float]] = ()) -> None:
        self.geom = geom
        hips = geom.hips()
        self.hx, self.hy = hips[:, 0].tolist(), hips[:, 1].tolist()
        self.side = geom.side().tolist()
        # the link lengths this model assumes, per leg (the real ones unless errors are given)
        scale = list(errors) or [(0.0, 0.0)] * geom.legs
        self.l1s = [geom.thigh_length * (1.0 + e1) for e1, _ in scale]
        self.l2s = [geom.shin_length * (1.0 + e2) for _, e2 in scale]
        self.radius = geom.foot_radius
        self.nominal = nominal
        self._cache: dict[tuple[int, ...], tuple[list[Any], float, float, float]] = {}
        self.footholds: list[tuple[float, float, float] | None] | None = None
        self.settle: float | None = None  # s a new foothold takes to count fully
        self.share = [0.0] * geom.legs  # with settle: each foot's weight where it stands
        self._down_at: list[float | None] = [None] * geom.legs  # when each foot touched
        self._counted: list[tuple[float, float, float] | None] = [None] * geom.legs
        # each leg's first joint and constants, for :meth:`legs_at`
        self._legs_rows = [(3 * i, self.hx[i], self.hy[i], self.side[i], self.l1s[i],
                            self.l2s[i]) for i in range(geom.legs)]
        self.set_present(np.ones(geom.legs, dtype=bool))

    def set_present(self, present: np.ndarray) -> None:
        self.legs = tuple(int(i) for i in np.flatnonzero(present))
        self._cache.clear()
        self.set_support(self.legs)

    def set_support(self, legs: Sequence[int]) -> None:
        """Fit the pose over these attached legs (fewer than two: all attached legs)."""
        key = tuple(legs) if len(legs) >= 2 else self.legs
        self._rows, self.inv_n, self._offx, self._offy = self._entry(key)
        self.support = key
        if self.footholds is not None:  # every attached foot, down or last down
            self._plane_rows = self._entry(self.legs)[0]
        else:
            self._plane_rows = self._rows if len(key) >= 3 else self._entry(self.legs)[0]

    def use_footholds(self, settle: float | None = None) -> None:
        """Fit the plane through every attached foot: those in the support set where they
        are, the others where they were last down (:meth:`hold_footholds`, each tick), or
        where they are if they have not been down yet. A foot that lifts then stays in
        the plane where it was. With ``settle`` (s), a foot that touches down counts at
        ``f`` of the way from where it was last down to where it stands, ``f`` rising
        from 0 to 1 over ``settle`` s (a foot that lifts before then is held where it
        counted)."""
        self.footholds = [None] * self.geom.legs
        self.settle = settle
        self.share = [0.0] * self.geom.legs
        self._down_at = [None] * self.geom.legs
        self._counted = [None] * self.geom.legs
        self.set_support(self.support)

    def hold_footholds(self, q: Sequence[float], down: Sequence[bool],
                       now: float = 0.0) -> None:
        """Remember where the feet that are down are now (with a settling time: each
        foot's share of the plane where it stands, and where it counted once it lifts)."""
        if self.footholds is None:
            return
        if self.settle is None:
            for leg in self.legs:
                if down[leg]:
                    self.footholds[leg] = self.foot(q, leg)
            return
        for leg in self.legs:
            held, since = self.footholds[leg], self._down_at[leg]
            if down[leg]:
                if since is None:
                    self._down_at[leg] = since = now
                share = 1.0 if held is None else min(1.0, (now - since) / self.settle)
                x, y, z = self.foot(q, leg)
                if share >= 1.0 or held is None:
                    self.footholds[leg] = self._counted[leg] = (x, y, z)
                else:  # where it counts this tick (and stays, if it lifts next)
                    self._counted[leg] = (held[0] + share * (x - held[0]),
                                          held[1] + share * (y - held[1]),
                                          held[2] + share * (z - held[2]))
                self.share[leg] = share
            elif since is not None:  # lifted: held where it last counted
                self._down_at[leg] = None
                self.footholds[leg] = self._counted[leg]
                self.share[leg] = 0.0

    def _entry(self, key: tuple[int, ...]) -> tuple[list[Any], float, float, float]:
        entry = self._cache.get(key)
        if entry is None:
            p = self.nominal[list(key)]
            centre = p.mean(axis=0)
            pc = p - centre  # centred nominal footprint of the support legs
            # nominal offset of the support centroid from the centroid of all attached feet
            off = centre - self.nominal[list(self.legs)].mean(axis=0)
            rows = [(3 * i, self.side[i], self.hx[i], self.hy[i], float(px), float(py),
                     self.l1s[i], self.l2s[i]) for i, (px, py) in zip(key, pc, strict=True)]
            entry = (rows, 1.0 / len(key), float(off[0]), float(off[1]))
            self._cache[key] = entry
        return entry

    def legs_at(self, q: Sequence[float], jacobians: bool = True
                ) -> tuple[list[float], list[float] | None]:
        """Every leg's foot (x, y, z per leg, flat) and, with ``jacobians``, its foot
        jacobian (the (3, 3) block per leg, row by row, flat) at the joint angles ``q``,
        in one pass over the legs: the same operations as :meth:`foot` and
        :meth:`foot_jacobian`, so the same floats."""
        cos, sin = math.cos, math.sin
        feet: list[float] = []
        jac: list[float] = []
        for j, hx, hy, side, l1, l2 in self._legs_rows:
            yaw, pitch, a2 = q[j], q[j + 1], q[j + 1] + q[j + 2]
            ca, sa = cos(a2), sin(a2)
            reach = l1 * cos(pitch) + l2 * ca
            r = side * reach
            cy, sy = cos(yaw), sin(yaw)
            z = l1 * sin(pitch) + l2 * sa
            feet += (hx - r * sy, hy + r * cy, z)
            if jacobians:
                dr_dp, dr_dk = -z, -l2 * sa
                nsy, scy = -side * sy, side * cy
                jac += (-side * reach * cy, nsy * dr_dp, nsy * dr_dk,
                        -side * reach * sy, scy * dr_dp, scy * dr_dk,
                        0.0, reach, l2 * ca)
        return feet, jac if jacobians else None

    def foot(self, q: Sequence[float], leg: int) -> tuple[float, float, float]:
        """Foot-sphere centre (x, y, z) of one leg in the body frame."""
        j = 3 * leg
        yaw, pitch, a2 = q[j], q[j + 1], q[j + 1] + q[j + 2]
        l1, l2 = self.l1s[leg], self.l2s[leg]
        r = self.side[leg] * (l1 * math.cos(pitch) + l2 * math.cos(a2))
        return (self.hx[leg] - r * math.sin(yaw), self.hy[leg] + r * math.cos(yaw),
                l1 * math.sin(pitch) + l2 * math.sin(a2))

    def foot_jacobian(self, q: Sequence[float], leg: int) -> np.ndarray:
        """d(foot x, y, z)/d(yaw, pitch, knee) of one leg, (3, 3), analytic."""
        j = 3 * leg
        yaw, pitch, a2 = q[j], q[j + 1], q[j + 1] + q[j + 2]
        l1, l2, side = self.l1s[leg], self.l2s[leg], self.side[leg]
        reach = l1 * math.cos(pitch) + l2 * math.cos(a2)
        dr_dp = -(l1 * math.sin(pitch) + l2 * math.sin(a2))
        dr_dk = -l2 * math.sin(a2)
        cy, sy = math.cos(yaw), math.sin(yaw)
        return np.array([
            [-side * reach * cy, -side * sy * dr_dp, -side * sy * dr_dk],
            [-side * reach * sy, side * cy * dr_dp, side * cy * dr_dk],
            [0.0, reach, l2 * math.cos(a2)],
        ])

    def feet(self, q: Sequence[float]) -> list[tuple[float, float, float]]:
        """Foot-sphere centres (x, y, z) in the body frame of the attached legs."""
        return [self.foot(q, leg) for leg in self.legs]

    def pose(self, q: Sequence[float]) -> tuple[float, float, float, float, float, float]:
        cos, sin = math.cos, math.sin
        if self._plane_rows is self._rows and self.footholds is None:
            return self._pose_support(q)
        sx = sy = hxx = hxy = hyx = hyy = 0.0
        for j, side, hx, hy, px, py, l1, l2 in self._rows:
            yaw, a2 = q[j], q[j + 1] + q[j + 2]
            r = side * (l1 * cos(q[j + 1]) + l2 * cos(a2))
            x = hx - r * sin(yaw)
            y = hy + r * cos(yaw)
            sx += x
            sy += y
            hxx += x * px
            hxy += x * py
            hyx += y * px
            hyy += y * py
        inv = self.inv_n
        xm, ym = sx * inv, sy * inv
        # plane z = a + b x + c y through the plane feet, least squares
        sx = sy = sz = sxx = sxy = sxz = syy = syz = 0.0
        settle = self.settle is not None
        for j, side, hx, hy, _, _, l1, l2 in self._plane_rows:
            held = None if self.footholds is None or (j // 3 in self.support
                                                      and not settle) \
                else self.footholds[j // 3]
            share = self.share[j // 3] if settle else 0.0
            if held is not None and share <= 0.0:
                x, y, z = held  # where this foot was last down
            else:
                yaw, pitch, a2 = q[j], q[j + 1], q[j + 1] + q[j + 2]
                r = side * (l1 * cos(pitch) + l2 * cos(a2))
                x, y = hx - r * sin(yaw), hy + r * cos(yaw)
                z = l1 * sin(pitch) + l2 * sin(a2)
                if held is not None and share < 1.0:  # settling: part where it was
                    x = held[0] + share * (x - held[0])
                    y = held[1] + share * (y - held[1])
                    z = held[2] + share * (z - held[2])
            sx += x
            sy += y
            sz += z
            sxx += x * x
            sxy += x * y
            sxz += x * z
            syy += y * y
            syz += y * z
        return self._fit(xm, ym, hxx, hxy, hyx, hyy,
                         (sx, sy, sz, sxx, sxy, sxz, syy, syz), len(self._plane_rows))

    def pose_from(self, feet: Sequence[float]
                  ) -> tuple[float, float, float, float, float, float] | None:
        """:meth:`pose` from every leg's foot (``feet``: x, y, z per leg, flat, from
        :meth:`legs_at`), the feet not computed again: the same sums in the same order,
        so the same floats. None with footholds (their bookkeeping is :meth:`pose`'s)."""
        if self.footholds is not None:
            return None
        sx = sy = hxx = hxy = hyx = hyy = 0.0
        for row in self._rows:
            j, px, py = row[0], row[4], row[5]
            x, y = feet[j], feet[j + 1]
            sx += x
            sy += y
            hxx += x * px
            hxy += x * py
            hyx += y * px
            hyy += y * py
        inv = self.inv_n
        sx_ = sy_ = sz = sxx = sxy = sxz = syy = syz = 0.0
        for row in self._plane_rows:
            j = row[0]
            x, y, z = feet[j], feet[j + 1], feet[j + 2]
            sx_ += x
            sy_ += y
            sz += z
            sxx += x * x
            sxy += x * y
            sxz += x * z
            syy += y * y
            syz += y * z
        return self._fit(sx * inv, sy * inv, hxx, hxy, hyx, hyy,
                         (sx_, sy_, sz, sxx, sxy, sxz, syy, syz), len(self._plane_rows))

    def _pose_support(self, q: Sequence[float]
                      ) -> tuple[float, float, float, float, float, float]:
        """:meth:`pose` when the plane is fitted through the support feet themselves (no
        footholds): one pass computes each foot once and every sum (the same operations
        in the same order as the two passes, so the same floats)."""
        cos, sin = math.cos, math.sin
        sx = sy = sz = sxx = sxy = sxz = syy = syz = hxx = hxy = hyx = hyy = 0.0
        for j, side, hx, hy, px, py, l1, l2 in self._rows:
            yaw, pitch, a2 = q[j], q[j + 1], q[j + 1] + q[j + 2]
            r = side * (l1 * cos(pitch) + l2 * cos(a2))
            x = hx - r * sin(yaw)
            y = hy + r * cos(yaw)
            z = l1 * sin(pitch) + l2 * sin(a2)
            sx += x
            sy += y
            sz += z
            hxx += x * px
            hxy += x * py
            hyx += y * px
            hyy += y * py
            sxx += x * x
            sxy += x * y
            sxz += x * z
            syy += y * y
            syz += y * z
        inv = self.inv_n
        return self._fit(sx * inv, sy * inv, hxx, hxy, hyx, hyy,
                         (sx, sy, sz, sxx, sxy, sxz, syy, syz), len(self._rows))

    def _fit(self, xm: float, ym: float, hxx: float, hxy: float, hyx: float, hyy: float,
             sums: tuple[float, ...], n: int
             ) -> tuple[float, float, float, float, float, float]:
        """The pose from the support feet's centroid (xm, ym) and their products with the
        nominal footprint (hxx = sum x px, ...), and the plane feet's sums (x, y, z, xx,
        xy, xz, yy, yz) over ``n`` feet."""
        sx, sy, sz, sxx, sxy, sxz, syy, syz = sums
        inv_p = 1.0 / n
        pxm, pym, pzm = sx * inv_p, sy * inv_p, sz * inv_p
        sxx -= sx * pxm
        sxy -= sx * pym
        sxz -= sx * pzm
        syy -= sy * pym
        syz -= sy * pzm
        det = sxx * syy - sxy * sxy
        b = (syy * sxz - sxy * syz) / det
        c = (sxx * syz - sxy * sxz) / det
        a = pzm - b * pxm - c * pym
        height = -a / math.sqrt(1.0 + b * b + c * c) + self.radius
        pitch_ = math.atan2(b, math.sqrt(1.0 + c * c))
        roll = math.atan2(-c, 1.0)
        # heading: the rotation best fitting the nominal footprint onto the feet (Kabsch)
        psi = math.atan2(hyx - hxy, hxx + hyy)
        cs, sn = math.cos(psi), math.sin(psi)
        # body origin relative to the (support-corrected) centroid, in footprint axes
        surge = -(cs * xm + sn * ym - self._offx)
        sway = -(-sn * xm + cs * ym - self._offy)
        return height, pitch_, roll, -psi, surge, sway


class ChainKinematics(Kinematics):
    """:class:`Kinematics` (support sets, footholds, the body pose relative to the feet)
    over URDF leg chains instead of the built-in three-joint legs."""

    def __init__(self, chains: Sequence[Chain], radius: float, nominal: np.ndarray) -> None:
        legs = len(chains)
        self.chains = list(chains)
        self.jpl = chains[0].n
        self.geom = dataclasses.make_dataclass("Legs", [("legs", int)])(legs)
        self.hx, self.hy, self.side = [0.0] * legs, [0.0] * legs, [1.0] * legs
        self.l1s = self.l2s = [0.0] * legs  # the built-in legs' link lengths: unused
        self.radius = radius
        self.nominal = nominal
        self._cache: dict[tuple[int, ...], tuple[list[Any], float, float, float]] = {}
        self.footholds: list[tuple[float, float, float] | None] | None = None
        self.settle: float | None = None  # as in Kinematics (foothold_blend)
        self.share = [0.0] * legs
        self._down_at: list[float | None] = [None] * legs
        self._counted: list[tuple[float, float, float] | None] = [None] * legs
        self.set_present(np.ones(legs, dtype=bool))

    def foot(self, q: Sequence[float], leg: int) -> tuple[float, float, float]:
        k = self.jpl
        return self.chains[leg].foot(q[k * leg:k * leg + k])

    def foot_jacobian(self, q: Sequence[float], leg: int) -> np.ndarray:
        k = self.jpl
        return self.chains[leg].jacobian(q[k * leg:k * leg + k])

    def legs_at(self, q: Sequence[float], jacobians: bool = True
                ) -> tuple[list[float], list[float] | None]:
        """As :meth:`Kinematics.legs_at` (the blocks (3, joints per leg)): each chain
        walked once for its foot and its jacobian."""
        k = self.jpl
        feet: list[float] = []
        jac: list[float] = []
        for leg, chain in enumerate(self.chains):
            foot, block = chain.foot_and_jacobian(q[k * leg:k * leg + k])
            feet += foot
            jac += block
        return feet, jac if jacobians else None

    def pose(self, q: Sequence[float]) -> tuple[float, float, float, float, float, float]:
        """As :meth:`Kinematics.pose`, with feet from the chains (plain floats)."""
        feet = {leg: self.foot(q, leg) for leg in self.legs}
        sx = sy = hxx = hxy = hyx = hyy = 0.0
        for row in self._rows:
            x, y, _ = feet[row[0] // 3]
            px, py = row[4], row[5]
            sx, sy = sx + x, sy + y
            hxx, hxy, hyx, hyy = hxx + x * px, hxy + x * py, hyx + y * px, hyy + y * py
        sums = [0.0] * 8  # x, y, z, xx, xy, xz, yy, yz
        settle = self.settle is not None
        for row in self._plane_rows:
            leg = row[0] // 3
            held = None if self.footholds is None or (leg in self.support and not settle) \
                else self.footholds[leg]
            share = self.share[leg] if settle else 0.0
            x, y, z = held if held is not None and share <= 0.0 else feet[leg]
            if held is not None and 0.0 < share < 1.0:  # settling: part where it was
                x, y, z = (h + share * (v - h) for h, v in zip(held, (x, y, z), strict=True))
            for k, v in enumerate((x, y, z, x * x, x * y, x * z, y * y, y * z)):
                sums[k] += v
        inv = self.inv_n
        return self._fit(sx * inv, sy * inv, hxx, hxy, hyx, hyy, tuple(sums),
                         len(self._plane_rows))
