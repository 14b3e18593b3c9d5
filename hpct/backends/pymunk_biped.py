"""The planar biped on pymunk: the body, its legs and round feet as pymunk bodies, shapes
and joints, stepped with the joint torques. Geometry, sign conventions, the signals and
the kinematics (no engine) are in :mod:`hpct.backends.biped_model`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hpct.backends.base import (
    Disturbance,
    NameIndex,
    Plant,
    PlantDiverged,
    PlantError,
    PlantSpec,
)
from hpct.backends.biped_model import (
    BODY_KINEMATICS,
    GROUND_Y,
    LEGS,
    SIDE,
    TASK_METRICS,
    BipedParams,
    body_pose,
    describe,
    foot_centres,
    initial_angles,
    joint_names,
    joint_signs,
    pose_jacobian,
    task_metrics,
)

__all__ = [
    "SPEC",
    "TASK_METRICS",
    "Biped2D",
    "BipedParams",
    "body_pose",
    "describe",
    "foot_centres",
    "initial_angles",
    "pose_jacobian",
    "task_metrics",
]

# ------------------------------------------------------------------ the plant

FOOT_TYPES = {"l": 11, "r": 12}
LIMB_TYPE = 13
GROUND_TYPE = 14


class Biped2D(Plant[BipedParams]):
    """The planar biped; conventions in :mod:`hpct.backends.biped_model`."""

    def __init__(self, params: BipedParams, physics_dt: float, *,
                 spec: PlantSpec[BipedParams] | None = None, gui: bool = False) -> None:
        super().__init__(params, physics_dt, spec=spec, gui=gui)
        self.p = params
        self.stems = joint_names(params)
        self.signs = joint_signs(params)
        self.n_joints = len(self.stems)
        self.weight = params.total_mass() * 9.81
        self._read_index = NameIndex(self.interface.signals, "pymunk:biped2d", "signal")
        self._write_index = NameIndex([f"{s}.torque" for s in self.stems], "pymunk:biped2d",
                                      "actuator")
        self.space: Any = None

    # building ----------------------------------------------------------------
    def reset(self, seed: int) -> None:
        from hpct.backends.pymunk_world import new_space, pymunk

        pm = pymunk()
        self.time = 0.0
        self._steps = 0
        space = new_space(iterations=self.p.solver_iterations)
        self.space = space
        group = pm.ShapeFilter(group=1)
        self._add_ground(pm, space)
        q0 = initial_angles(self.p)
        self.torso = self._add_torso(pm, space, group, q0)
        self.parents: list[Any] = []
        self.children: list[Any] = []
        self.segments: dict[str, list[Any]] = {}
        for k, leg in enumerate(LEGS):
            self.segments[leg] = self._add_leg(pm, space, group, k, leg, q0)
        self._watch_contacts(space)
        self._clear_run_state()

    def _add_ground(self, pm: Any, space: Any) -> None:
        ground = pm.Segment(space.static_body, (-100.0, GROUND_Y), (100.0, GROUND_Y), 0.0)
        ground.friction = 1.0
        ground.elasticity = 0.0
        ground.collision_type = GROUND_TYPE
        space.add(ground)

    def _add_torso(self, pm: Any, space: Any, group: Any, q0: np.ndarray) -> Any:
        """The body, placed so that the lower foot touches the ground, feet centred on x = 0."""
        p = self.p
        th = p.initial_pitch
        c, s = math.cos(th), math.sin(th)
        feet = foot_centres(p, q0)
        body_y = GROUND_Y + p.foot_radius - min(s * fx + c * fy for fx, fy in feet)
        body_x = -sum(c * fx - s * fy for fx, fy in feet) / 2.0
        w, h = p.body_width, p.body_height
        torso = pm.Body(p.body_mass, pm.moment_for_box(p.body_mass, (w, h)))
        torso.position = (body_x, body_y)
        torso.angle = th
        box = pm.Poly.create_box(torso, (w, h))
        box.filter = group
        box.friction = 0.8
        box.collision_type = LIMB_TYPE
        space.add(torso, box)
        return torso

    def _add_leg(self, pm: Any, space: Any, group: Any, k: int, leg: str,
                 q0: np.ndarray) -> list[Any]:
        """Leg ``k``'s segments from the hip down, jointed to their parents, and its foot."""
        p = self.p
        lengths = p.lengths()
        parent = self.torso
        anchor = (SIDE[leg] * p.hip_spacing / 2.0, -p.body_height / 2.0)  # in parent's frame
        phi = p.initial_pitch
        segs = []
        for i in range(p.joints_per_leg):
            j = k * p.joints_per_leg + i
            phi += self.signs[j] * q0[j]
            seg = self._add_segment(pm, space, group, parent, anchor, phi, i, j)
            self.parents.append(parent)
            self.children.append(seg)
            segs.append(seg)
            parent = seg
            anchor = (0, -lengths[i] / 2)
        foot = pm.Circle(parent, p.foot_radius, (0, -lengths[-1] / 2))
        foot.filter = group
        foot.friction = p.friction
        foot.elasticity = 0.0
        foot.collision_type = FOOT_TYPES[leg]
        space.add(foot)
        return segs

    def _add_segment(self, pm: Any, space: Any, group: Any, parent: Any,
                     anchor: tuple[float, float], phi: float, i: int, j: int) -> Any:
        """Segment ``i`` of a leg (joint ``j``) at world angle ``phi``, hanging from
        ``anchor`` on ``parent``: its body and shape, pivot, limits and damping."""
        p = self.p
        n = p.joints_per_leg
        length, mass = p.lengths()[i], p.masses()[i]
        seg = pm.Body(mass, pm.moment_for_segment(mass, (0, length / 2),
                                                  (0, -length / 2), 0.0))
        joint_world = parent.local_to_world(anchor)
        direction = (math.sin(phi), -math.cos(phi))
        seg.position = (joint_world[0] + direction[0] * length / 2,
                        joint_world[1] + direction[1] * length / 2)
        seg.angle = phi
        # the limb's own shape stops short of the foot, which alone meets the ground
        inner = length / 2 - (p.foot_radius if i == n - 1 else 0.0)
        shape = pm.Segment(seg, (0, length / 2), (0, -inner), 0.02)
        shape.filter = group
        shape.friction = 0.8
        shape.collision_type = LIMB_TYPE
        space.add(seg, shape)
        pivot = pm.PivotJoint(parent, seg, anchor, (0, length / 2))
        pivot.collide_bodies = False
        lo, hi = (p.hip_limits, p.knee_limits, p.ankle_limits)[i]
        sg = self.signs[j]
        lim_lo, lim_hi = (lo, hi) if sg > 0 else (-hi, -lo)
        if p.lock_joints:
            rel = seg.angle - parent.angle
            lim_lo = lim_hi = rel
        limit = pm.RotaryLimitJoint(parent, seg, lim_lo, lim_hi)
        limit.collide_bodies = False
        space.add(pivot, limit)
        if p.joint_damping > 0:
            drag = pm.DampedRotarySpring(parent, seg, 0.0, 0.0, p.joint_damping)
            drag.collide_bodies = False
            space.add(drag)
        return seg

    def _watch_contacts(self, space: Any) -> None:
        """Contact bookkeeping: the feet's impulses of the current step (low-passed into
        forces by :meth:`step`) and whether a limb other than a foot touches the ground."""
        self._impulse = {leg: [0.0, 0.0] for leg in LEGS}
        self._contact = {leg: 0.0 for leg in LEGS}
        self._force = {leg: np.zeros(2) for leg in LEGS}
        self._limb_touch = False

        def foot_post(arbiter: Any, _space: Any, leg: str) -> None:
            jx, jy = arbiter.total_impulse
            # total_impulse is the ground's impulse on the handler's first shape (the foot)
            self._impulse[leg][0] += jx
            self._impulse[leg][1] += jy
            self._contact[leg] = 1.0

        def limb_begin(arbiter: Any, _space: Any, _data: Any) -> None:
            self._limb_touch = True

        for leg in LEGS:
            space.on_collision(FOOT_TYPES[leg], GROUND_TYPE, post_solve=foot_post, data=leg)
        space.on_collision(LIMB_TYPE, GROUND_TYPE, begin=limb_begin)

    def _clear_run_state(self) -> None:
        """Commands, the read cache and the run's metrics, as at the start of a run."""
        self.torque = np.zeros(self.n_joints)
        self.applied = np.zeros(self.n_joints)
        self.held_force = (0.0, 0.0)
        self._cached_step = -1
        self._values = np.zeros(len(self.interface.signals))
        self.fell = False
        self.fell_time: float | None = None
        self.fell_reason: str | None = None
        self._splay_peak = 0.0
        self._eq_peak = 0.0
        self._min_height = math.inf
        self._max_angle = 0.0

    # stepping ----------------------------------------------------------------
    def step(self) -> None:
        p = self.p
        tau = np.clip(self.torque, -p.max_torque, p.max_torque)
        self.applied = tau
        for parent, child in zip(self.parents, self.children, strict=True):
            parent.torque = 0.0
            child.torque = 0.0
        for j in range(self.n_joints):
            t = self.signs[j] * tau[j]
            self.children[j].torque += t
            self.parents[j].torque -= t
        if self.held_force != (0.0, 0.0):
            self.torso.apply_force_at_local_point(self.held_force, (0.0, 0.0))
        for leg in LEGS:
            self._impulse[leg][0] = self._impulse[leg][1] = 0.0
            self._contact[leg] = 0.0
        self.space.step(self.physics_dt)
        self.time += self.physics_dt
        self._steps += 1
        dt = self.physics_dt
        a = 1.0 if p.force_filter <= 0 else min(1.0, dt / p.force_filter)
        for leg in LEGS:
            raw = np.array(self._impulse[leg]) / dt
            self._force[leg] += a * (raw - self._force[leg])

    # reading -----------------------------------------------------------------
    def _joint_angles(self) -> np.ndarray:
        return np.array([
            self.signs[j] * (self.children[j].angle - self.parents[j].angle)
            for j in range(self.n_joints)
        ])

    def _joint_rates(self) -> np.ndarray:
        return np.array([
            self.signs[j] * (self.children[j].angular_velocity
                             - self.parents[j].angular_velocity)
            for j in range(self.n_joints)
        ])

    def splay_force(self) -> float:
        return float((self._force["l"][0] - self._force["r"][0]) / 2.0)

    def _all_values(self) -> np.ndarray:
        if self._cached_step == self._steps:
            return self._values
        q, qd = self._joint_angles(), self._joint_rates()
        pose = body_pose(self.p, q)
        pose_rate = pose_jacobian(self.p, q) @ qd
        t = self.torso
        fl, fr = self._force["l"], self._force["r"]
        self._values = np.concatenate([
            pose, pose_rate,
            [t.position.x, t.position.y, t.angle, t.velocity.x, t.velocity.y,
             t.angular_velocity],
            q, qd, self.applied,
            [fl[0], fl[1], self._contact["l"], fr[0], fr[1], self._contact["r"]],
            [self.splay_force(), fl[1] + fr[1]],
        ])
        self._cached_step = self._steps
        return self._values

    def read(self, names: Sequence[str]) -> np.ndarray:
        return self._all_values()[self._read_index(names)]

    def write(self, names: Sequence[str], values: np.ndarray) -> None:
        self.torque[self._write_index(names)] = values

    def jacobian(self, perceptions: Sequence[str], wrt: Sequence[str]) -> np.ndarray:
        q = self._joint_angles()
        angle_names = [f"{s}.angle" for s in self.stems]
        cols = []
        for w in wrt:
            if w not in angle_names:
                raise PlantError(f"biped2d jacobian: {w!r} is not a joint coordinate")
            cols.append(angle_names.index(w))
        pose_j = pose_jacobian(self.p, q)
        out = np.zeros((len(perceptions), len(wrt)))
        for i, name in enumerate(perceptions):
            if name in BODY_KINEMATICS:
                out[i] = pose_j[BODY_KINEMATICS.index(name), cols]
            elif name in angle_names:
                out[i] = [1.0 if angle_names.index(name) == c else 0.0 for c in cols]
            else:
                raise PlantError(f"biped2d jacobian: {name!r} is not a kinematic signal")
        return out

    def kinematics_at(self, perceptions: Sequence[str], offset: np.ndarray) -> np.ndarray:
        """Body pose relative to the feet and joint signals at the measured joint signals
        plus ``offset``."""
        q = self._joint_angles() + np.asarray(offset, dtype=float)
        values = dict(zip(BODY_KINEMATICS, body_pose(self.p, q), strict=True))
        values.update(zip(self.interface.joints, q, strict=True))
        try:
            return np.array([values[name] for name in perceptions])
        except KeyError as err:
            raise PlantError(f"biped2d: {err.args[0]!r} is not a kinematic signal") from None

    # events and bookkeeping ----------------------------------------------------
    def disturb(self, event: Disturbance) -> None:
        if event.target != "body":
            raise PlantError(f"biped2d disturbance target must be 'body', got {event.target!r}")
        v = tuple(float(x) for x in np.asarray(event.value, dtype=float).reshape(-1)[:2])
        if len(v) != 2:
            raise PlantError("biped2d body disturbances take a 2-vector [x, y]")
        if event.kind == "impulse":
            self.torso.apply_impulse_at_local_point(v, (0.0, 0.0))
        elif event.kind == "velocity":
            vel = self.torso.velocity
            self.torso.velocity = (vel.x + v[0], vel.y + v[1])
        elif event.kind == "force":
            self.held_force = v
        else:
            raise PlantError(f"biped2d does not support disturbance {event.kind!r}")

    def after_tick(self) -> None:
        values = self._all_values()
        t = self.torso
        if not np.all(np.isfinite(values)):
            raise PlantDiverged("non-finite biped state")
        if abs(t.velocity.x) + abs(t.velocity.y) > 100.0 or abs(t.angular_velocity) > 200.0:
            raise PlantDiverged("biped body speed beyond 100 m/s")
        height = float(t.position.y - GROUND_Y)
        self._min_height = min(self._min_height, height)
        self._max_angle = max(self._max_angle, abs(float(t.angle)))
        if not self.fell:
            reason = (
                "low" if height < self.p.fell_height
                else "tilt" if abs(t.angle) > self.p.fell_angle
                else "touch" if self._limb_touch
                else None
            )
            if reason is not None:
                self.fell = True
                self.fell_time = self.time
                self.fell_reason = reason
        self._splay_peak = max(self._splay_peak, abs(self.splay_force()) / self.weight)
        self._eq_peak = max(self._eq_peak, self.equalise_error_deg())

    def equalise_error_deg(self) -> float:
        """Largest |angle_k - angle_(k-1)| over the extra joints (k >= 3) of both legs."""
        n = self.p.joints_per_leg
        if n < 3:
            return 0.0
        q = self._joint_angles()
        worst = 0.0
        for k in range(len(LEGS)):
            for i in range(2, n):
                worst = max(worst, abs(q[k * n + i] - q[k * n + i - 1]))
        return math.degrees(worst)

    def metrics(self) -> dict[str, Any]:
        return {
            "fell": self.fell,
            "fell_time": self.fell_time,
            "fell_reason": self.fell_reason,
            "weight": self.weight,
            "splay_force_peak": self._splay_peak,
            "equalise_peak_error_deg": self._eq_peak,
            "min_height": self._min_height,
            "max_abs_angle": self._max_angle,
        }

    def render(self, size: tuple[int, int] | None = None,
               markers: Mapping[str, float] | None = None) -> np.ndarray:
        """Body and legs over the ground, the view following the body (no markers: the
        biped's references are heights and angles, not places)."""
        from hpct.backends.pymunk_world import draw_segments

        w, h = self.p.body_width / 2.0, self.p.body_height / 2.0
        corners = [tuple(self.torso.local_to_world(c))
                   for c in ((-w, -h), (w, -h), (w, h), (-w, h))]
        segments = [(corners[i], corners[(i + 1) % 4]) for i in range(4)]
        for leg in LEGS:
            for seg, length in zip(self.segments[leg], self.p.lengths(), strict=True):
                segments.append((tuple(seg.local_to_world((0.0, length / 2.0))),
                                 tuple(seg.local_to_world((0.0, -length / 2.0)))))
        x = float(self.torso.position.x)
        span = self.p.leg_length + self.p.body_height
        bounds = (x - span, GROUND_Y - 0.1, x + span, GROUND_Y + 2.0 * span - 0.1)
        ground = [((x - span, GROUND_Y), (x + span, GROUND_Y))]
        hw = (320, 320) if size is None else (size[1], size[0])
        if size is not None:  # the ground across the whole frame of a wider picture
            extra = span * max(1.0, size[0] / size[1])
            ground = [((x - 2 * extra, GROUND_Y), (x + 2 * extra, GROUND_Y))]
        return draw_segments(segments, bounds, guides=ground, size=hw)

    def close(self) -> None:
        self.space = None


SPEC = PlantSpec(
    backend="pymunk",
    model="biped2d",
    summary="planar biped: body on two legs of 2 or 3 joints, round feet with friction",
    params=BipedParams,
    describe=describe,
    factory="hpct.backends.pymunk_biped:Biped2D",
    default_physics_dt=0.001,
    task_metrics=task_metrics,
)
# a plant built directly (not through the registry) is built for this spec
Biped2D.default_spec = SPEC
