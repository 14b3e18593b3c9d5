"""The legged robot on pybullet (plant ``pybullet:legged``, and ``pybullet:urdf`` for a
URDF body by default): composes the body (:mod:`~hpct.backends.legged.body`), the terrain
(:mod:`~hpct.backends.legged.terrain`), the foot sensing
(:mod:`~hpct.backends.legged.sensing`), the pose fit (:mod:`~hpct.backends.legged.pose`),
the events (:mod:`~hpct.backends.legged.events`), the legs' workspace
(:mod:`~hpct.backends.legged.workspace`) and the world's objects
(:mod:`~hpct.backends.legged.objects`) in one pybullet world
(:mod:`~hpct.backends.legged.world`). Its signals are listed in
:mod:`hpct.backends.legged.interface`; its parameters in
:mod:`hpct.backends.legged.params`.

The tick: :meth:`LeggedPlant.step` applies the torques and steps Bullet;
:meth:`LeggedPlant.read` refreshes the signal vector once per tick (joint states, the base
pose, then the stepping signals only once a controller asked for one).
"""

from __future__ import annotations

import contextlib
import math
import struct
from collections.abc import Hashable, Mapping, Sequence
from typing import Any

import numpy as np

from hpct.backends.base import NameIndex, Plant, PlantSpec
from hpct.backends.legged.body import BuiltinBody
from hpct.backends.legged.body_rates import BodyRates
from hpct.backends.legged.events import Events
from hpct.backends.legged.gyro import Gyro
from hpct.backends.legged.interface import (
    BODY,
    EXTRA,
    GROUND,
    GYRO,
    attached_names,
    contact_names,
    describe,
    foot_names,
    foot_of,
)
from hpct.backends.legged.metrics import task_metrics
from hpct.backends.legged.params import LeggedParams, UrdfParams
from hpct.backends.legged.randomise import Randomised
from hpct.backends.legged.sensing import Sensing
from hpct.backends.legged.workspace import Workspace
from hpct.backends.legged.world import (
    WORLDS,
    World,
    connect,
    enabled,
    pybullet_module,
    restore,
)

START_CLEARANCE = 0.05  # m of body above ground a reused world needs (Bullet breaks contact: 0.02)


class LeggedPlant(Sensing, BodyRates, Randomised, Events, Workspace, Plant[LeggedParams]):
    """One BulletClient per plant, built on reset or taken over, restored, from an
    earlier plant with the same parameters (:mod:`hpct.backends.legged.world`)."""
    has_window = True  # Bullet's GUI, where a display exists

    def __init__(self, params: LeggedParams, physics_dt: float, *,
                 spec: PlantSpec[LeggedParams] | None = None, gui: bool = False) -> None:
        super().__init__(params, physics_dt, spec=spec, gui=gui)
        p: LeggedParams = params
        self.body = body = p.body.build()
        self._foot_leg = body.foot_leg
        self._jpl = body.jpl  # joints per leg
        n = self._legs = p.legs
        self.n_joints = self._jpl * n
        self._sensing, self._fall_tilt = p.sensing, p.events.fall_tilt_deg
        self._drop_legs = p.events.drop_removed_legs
        self._client: Any = None
        self._layout(body.joints)
        self._sense = p.sensing.stance == "sensed"
        self._height_from_feet = p.sensing.height == "feet"
        self._footholds = p.sensing.plane == "footholds"
        self._want_stepping = False
        self._want_excess = False  # leg<i>.load_excess, computed only once asked for
        self._want_vel = False
        self._gyro: Gyro | None = None  # built once a gyro signal is asked for
        self.torque_limit = body.torque_limits
        self.kin = p.body.stance()[0]  # the robot's own kinematic model
        self.nominal = self.kin.nominal
        self.jids = body.jids
        # below this clearance of the body's lowest corner, ask Bullet about contacts
        self._contact_margin = math.inf if body.half is None else 0.01 + p.terrain.margin()
        self._half = (0.0, 0.0, 0.0) if body.half is None else body.half
        self._init_randomised(p.randomise)

    def _layout(self, names: tuple[str, ...]) -> None:
        """The signal vector's layout and the indexes into it: BODY, angles, rates, EXTRA,
        GYRO, then the stepping signals (GROUND, feet, contacts, loads, attached), computed only
        once asked for, then the senses of the world's objects."""
        n = self._legs
        layout = (list(BODY) + [f"{j}.angle" for j in names]
                  + [f"{j}.rate" for j in names] + list(EXTRA + GYRO) + list(GROUND)
                  + list(foot_names(n)) + list(contact_names(n)) + list(attached_names(n)))
        self._n_stepping_end = len(layout)
        layout += list(self.params.objects.signals())
        self._n_signals = len(layout)
        self._n_base = len(BODY) + 2 * self.n_joints + len(EXTRA) + len(GYRO)
        # the refreshed values go into the signal vector's bytes in one call each
        self._pack_base = struct.Struct(f"{self._n_base}d").pack_into
        self._pack_stepping = struct.Struct(
            f"{self._n_stepping_end - self._n_base}d").pack_into
        self._read_names: object = None  # the last names read and written, and their
        self._read_rows = np.zeros(0, dtype=int)  # index (read and write get the same
        self._write_names: object = None  # tuple every tick: one identity test)
        self._jacobian_plans: dict[tuple[tuple[str, ...], tuple[str, ...]], Any] = {}
        self._rates_plans: dict[tuple[tuple[str, ...], tuple[str, ...]], Any] = {}
        # the written columns, their low and high torque limits, all joints in order
        self._write: tuple[np.ndarray, np.ndarray, np.ndarray, bool] = (
            np.zeros(0, dtype=int), np.zeros(0), np.zeros(0), False)
        self._excess_at = layout.index("leg0.load_excess")
        self._signal_index = NameIndex(layout, "pybullet:legged", "signal", self._asked_for)
        self._actuator_index = NameIndex([f"{j}.torque" for j in names],
                                         "pybullet:legged", "actuator", self._will_write)
        self._in_order: set[tuple[str, ...]] = set()

    # ------------------------------------------------------------------ world

    # what the world build sets on the plant, kept with a reused world (see _world_key)
    _built: tuple[str, ...] = ("terrain", "robot", "_blob_bodies")

    def _world_key(self, seed: int) -> Hashable | None:
        """Everything the built world depends on, the key it is reused under (see
        :mod:`hpct.backends.legged.world`); None: build it afresh and never reuse it."""
        p: LeggedParams = self.params
        if self.gui or not enabled() or not self._restorable() or self._randomise:
            return None  # (a drawn world is the seed's: built afresh)
        if p.events.drop_removed_legs and "remove_leg" in self.scheduled:
            # the leg's loose copy is a body added mid-run: in a restored world it meets
            # the ground in another order than in a fresh one (measured: the runs part
            # from that tick), so such a run builds its own world
            return None
        return (type(self).__module__, type(self).__qualname__, p.model_dump_json(),
                self.physics_dt, seed if p.objects.food is not None else None)  # seeded

    def _restorable(self) -> bool:
        """Whether a restored world runs bit for bit as a fresh one (see :func:`restore`):
        measured so on flat ground, with only the foot spheres near it at the start. Not
        on a heightfield or on stairs: there a world restored after a run that touched the
        terrain differs from a fresh one in the last bits from the first touchdown (Bullet
        keeps more than the saved state: the order the broadphase finds contacts in among
        several static bodies, it seems), so those are built afresh every run."""
        p: LeggedParams = self.params
        body = p.body
        return (self.body.restorable and p.terrain.reusable and isinstance(body, BuiltinBody)
                and body.start_height - 0.5 * body.thickness > START_CLEARANCE)

    def reset(self, seed: int) -> None:
        """A world in its initial state: the one an earlier plant with the same key left
        (restored to the state saved right after it was built, bit for bit the same run),
        else a fresh build."""
        pybullet = pybullet_module()

        self.close()
        p: LeggedParams = self.params
        self.time = 0.0
        self._seed = seed
        self.targets = p.objects.targets(seed)
        key = self._world_key(seed)
        world = None if key is None else WORLDS.take(key)
        if world is not None:
            c = world.client
            self.__dict__.update(world.built)
            self._client = c
            restore(c, world.state, self.robot)
        else:
            self._client = c = connect(self.gui)
            self._build_world(c, pybullet, seed)
            if key is not None:
                world = World(key, c, c.saveState(),
                              {name: getattr(self, name) for name in self._built},
                              lambda: c.disconnect())  # naming c.disconnect disconnects
        self._world = world
        self._world_changed = False  # set by whatever restoring the state cannot undo
        self._cid = c._client
        self._bind(pybullet)
        self._start_run()

    def _bind(self, pybullet: Any) -> None:
        """The engine's functions the tick calls, looked up once."""
        self._step = pybullet.stepSimulation
        self._motor = pybullet.setJointMotorControlArray
        self._states = pybullet.getJointStates
        self._base = pybullet.getBasePositionAndOrientation
        self._vel = pybullet.getBaseVelocity
        self._contacts = pybullet.getContactPoints
        self._force = pybullet.applyExternalForce
        # the body frame's rotation: the base's, unless the body says otherwise
        self._matrix = self.body.matrix or pybullet.getMatrixFromQuaternion
        self._torque_mode = pybullet.TORQUE_CONTROL
        self._world_frame = pybullet.WORLD_FRAME
        self.jids = self.body.jids
        self._map_links(self._client.getNumJoints(self.robot))

    def _start_run(self) -> None:
        """The run's state: torques off, every leg attached, nothing sensed yet."""
        p: LeggedParams = self.params
        n = self._legs
        self.torque = np.zeros(self.n_joints)
        self._torque_list = [0.0] * self.n_joints
        self._mask = np.ones(self.n_joints)
        self.present = np.ones(n, dtype=bool)
        self._all_present = True
        self.kin.set_present(self.present)
        self.kin.footholds = None
        if self._footholds:
            self.kin.use_footholds(p.sensing.foothold_blend)
        self.dropped: list[int] = []
        self._last_pos: tuple[float, float, float, float] | None = None
        self._held_force: tuple[float, ...] | None = None
        self._pending_impulse: tuple[float, ...] | None = None
        self._values = np.zeros(self._n_signals)
        self._list: list[float] = []
        self.load = [0.0] * n
        self.contact = [False] * n
        self._loaded_at = [0.0] * n  # last time each foot's load reached contact_off
        self._base_contact = self._contacts_sensed = False
        self._feet: list[float] = [0.0] * (3 * n)  # the tick's, from Kinematics.legs_at
        self._jac: list[float] | None = None
        self._jac_array: np.ndarray | None = None
        self._ground_vel = [0.0, 0.0, 0.0]
        self._odometry_time: float | None = None
        self._fresh = False
        self._fell = False
        self._fell_time: float | None = None
        self._max_tilt = 0.0
        self._min_h = math.inf
        self._has_targets = self._n_signals > self._n_stepping_end
        if self._gyro is not None:
            self._gyro.start(self._seed)

    def _build_world(self, c: Any, pybullet: Any, seed: int) -> None:
        """Engine settings, the terrain, the robot at its start pose and the targets; sets
        the attributes named in ``_built``."""
        p: LeggedParams = self.params
        c.setGravity(0, 0, -9.81)
        c.setPhysicsEngineParameter(fixedTimeStep=self.physics_dt,
                                    numSolverIterations=p.world.solver_iterations)
        self.terrain = p.terrain.build(c, np.random.default_rng(seed))
        self.robot = self.body.load(c, pybullet, self.terrain, p.world.start_yaw, self.kin)
        self._blob_bodies = p.objects.draw(c, self.targets, self.terrain.height_at)
        self._draw_physics(c, seed)

    def close(self) -> None:
        """Hand a world the run left restorable to the cache for the next plant with the
        same key; disconnect any other."""
        world, self.__dict__["_world"] = self.__dict__.get("_world"), None
        if world is not None and not self.__dict__.get("_world_changed", True):
            self._client = None
            WORLDS.give(world)
        self._disconnect()

    def _disconnect(self) -> None:
        client, self.__dict__["_client"] = self.__dict__.get("_client"), None
        if client is not None:
            with contextlib.suppress(Exception):  # already disconnected
                client.disconnect()

    @property
    def client(self) -> Any:
        """The plant's BulletClient. Whoever takes it may change the world in ways that
        restoring its saved state does not undo, so a world handed out here is not
        reused (the plant's own code uses ``_client``)."""
        self._world_changed = True
        return self._client

    def __del__(self) -> None:
        self._disconnect()  # never the cache: not from the garbage collector

    def step(self) -> None:
        cid = self._cid
        self._motor(self.robot, self.jids, self._torque_mode, forces=self._torque_list,
                    physicsClientId=cid)
        if self._held_force is not None:
            self._force(self.robot, -1, self._held_force, (0, 0, 0), self._world_frame,
                        physicsClientId=cid)
        if self._com is not None:
            self._com_moment()
        if self._pending_impulse is not None:
            j = self._pending_impulse
            dt = self.physics_dt
            self._force(self.robot, -1, (j[0] / dt, j[1] / dt, j[2] / dt), (0, 0, 0),
                        self._world_frame, physicsClientId=cid)
            self._pending_impulse = None
        self._step(physicsClientId=cid)
        self.time += self.physics_dt
        self._fresh = False

    def _refresh(self) -> None:
        cid, r = self._cid, self.robot
        q, rates, _, _ = zip(*self._states(r, self.jids, physicsClientId=cid),
                               strict=True)
        pos, orn = self._base(r, physicsClientId=cid)
        lin = self._vel(r, physicsClientId=cid)[0] if self._want_vel else (0.0, 0.0, 0.0)
        self._rot = rot = self._matrix(orn)
        self._contacts_sensed = self._sense or self._want_stepping
        if self._contacts_sensed:
            self._sense_contacts()
        if self._footholds:
            self.kin.hold_footholds(q, self.contact, self.time)
        self._jac_array = None
        pose = None
        if self._want_stepping:
            # every leg's foot and its jacobian once per tick, shared by the pose, the
            # stepping signals and the jacobian callback
            self._feet, self._jac = self.kin.legs_at(q)
            pose = self.kin.pose_from(self._feet)
        else:  # the pose alone: its own pass over the support feet is the cheapest
            self._jac = None  # the jacobian callback computes them if it is called
        if pose is None:  # or footholds: the plane's bookkeeping is the scalar fit's
            pose = self.kin.pose(q)
        self._ground = ground = self.terrain.height_at(
            pos[0], pos[1], pos[2] - self._half[2] - 0.005)
        height = pose[0] if self._height_from_feet else pos[2] - ground
        heading = math.atan2(rot[3], rot[0])
        gyro = (0.0, 0.0) if self._gyro is None else self._gyro.read(self.time, heading)
        values = [height, *pose[1:], *q, *rates,
                  math.acos(max(-1.0, min(1.0, rot[8]))), *pos, heading, *lin, *gyro]
        self._list = values
        self._pack_base(self._values, 0, *values)  # type: ignore[arg-type]  # a buffer
        if self._want_stepping:
            self._pack_stepping(self._values, 8 * self._n_base,  # type: ignore[arg-type]
                                *self._stepping_signals(rates))
        if self._has_targets:
            self._values[self._n_stepping_end:] = self.targets.signals(
                pos[0], pos[1], values[len(BODY) + 2 * self.n_joints + 4])
        self._fresh = True

    def _asked_for(self, names: tuple[str, ...], index: np.ndarray) -> None:
        if not self._want_vel and {"body.vx", "body.vy", "body.vz"} & set(names):
            self._want_vel = True  # the base velocity is fetched only once asked for
            self._fresh = False
        if self._gyro is None and set(GYRO) & set(names):
            self._gyro = Gyro(self.params.gyro)  # integrated from the next reading on
            self._gyro.start(self.__dict__.get("_seed", 0))
            self._fresh = False
        if not self._want_stepping and bool((index >= self._n_base).any()):
            self._want_stepping = True  # feet, contacts and odometry likewise
            self._fresh = False
        n = self._legs
        if not self._want_excess and bool(((index >= self._excess_at)
                                           & (index < self._excess_at + n)).any()):
            self._want_excess = True
            self._fresh = False

    def _will_write(self, names: tuple[str, ...], cols: np.ndarray) -> None:
        if np.array_equal(cols, np.arange(self.n_joints)):
            self._in_order.add(names)  # all joints in order: clip in place

    def read(self, names: Sequence[str]) -> np.ndarray:
        if names is self._read_names:
            rows = self._read_rows
        else:
            rows = self._signal_index(names)
            if type(names) is tuple:  # immutable: the next call may reuse the index
                self._read_names, self._read_rows = names, rows
        if not self._fresh:
            self._refresh()
        return self._values[rows]

    def write(self, names: Sequence[str], values: np.ndarray) -> None:
        if names is not self._write_names:
            cols = self._actuator_index(names)
            lim = self.torque_limit[cols]
            self._write = (cols, -lim, lim, tuple(names) in self._in_order)
            self._write_names = names if type(names) is tuple else None
        cols, low, high, ordered = self._write
        # np.clip's floats (max, then min) without its wrapper's cost
        if ordered:
            np.minimum(np.maximum(values, low, out=self.torque), high, out=self.torque)
        else:
            self.torque[cols] = np.minimum(np.maximum(values, low), high)
        if self._strength is not None:  # the motors' drawn strengths
            self._torque_list = (self.torque * self._mask * self._strength).tolist()
        elif self._all_present:
            self._torque_list = self.torque.tolist()
        else:
            self._torque_list = (self.torque * self._mask).tolist()

    # ------------------------------------------------------------------ events

    # ------------------------------------------------------------------ kinematics

    def jacobian(self, perceptions: Sequence[str], wrt: Sequence[str]) -> np.ndarray:
        """d(perception)/d(joint angle). Foot positions ``leg<i>.foot.*``: that leg's
        analytic block (zero for other legs' joints). Body perceptions: central
        differences of the forward kinematics (``body.height`` uses its kinematic proxy,
        the distance from the body to the plane of the feet)."""
        if not self._fresh:
            self._refresh()
        key = (tuple(perceptions), tuple(wrt))
        plan = self._jacobian_plans.get(key)
        if plan is None:
            plan = self._jacobian_plans[key] = self._jacobian_plan(*key)
        cols, src, dst, shape, body = plan
        out = np.zeros(shape)
        out.flat[dst] = self._jacobians().reshape(-1)[src]  # each foot entry: its block's
        if body:
            q = self._list[6:6 + self.n_joints]
            at, rows, h = [i for i, _ in body], [r for _, r in body], 1e-5
            for jcol, j in enumerate(cols):
                plus, minus = list(q), list(q)
                plus[j] += h
                minus[j] -= h
                dp = np.subtract(self.kin.pose(plus), self.kin.pose(minus))
                out[at, jcol] = dp[rows] / (2 * h)
        return out

    def _jacobian_plan(self, perceptions: tuple[str, ...], wrt: tuple[str, ...]
                       ) -> tuple[list[int], np.ndarray, np.ndarray, tuple[int, int],
                                  list[tuple[int, int]]]:
        """Where :meth:`jacobian`'s entries come from, for these names: the joint columns;
        the flat indexes into the tick's foot jacobians (legs, 3, joints per leg) of the
        foot entries and those of the output they fill; the output's shape; the body
        perceptions (output row, pose index)."""
        cols, jpl = [self.body.joints.index(w) for w in wrt], self._jpl
        body = [(i, BODY.index(s)) for i, s in enumerate(perceptions) if s in BODY]
        src, dst = [], []
        for i, s in enumerate(perceptions):
            if s in BODY:
                continue
            leg, axis = foot_of(s)
            for jcol, j in enumerate(cols):
                if j // jpl == leg:
                    src.append((3 * leg + axis) * jpl + j % jpl)
                    dst.append(i * len(cols) + jcol)
        return (cols, np.array(src, dtype=int), np.array(dst, dtype=int),
                (len(perceptions), len(cols)), body)

    def kinematics_at(self, perceptions: Sequence[str], offset: np.ndarray) -> np.ndarray:
        """The body pose of :class:`Kinematics` (``body.height`` as its kinematic proxy) and
        the feet ``leg<i>.foot.*`` at the measured joint angles plus ``offset``."""
        if not self._fresh:
            self._refresh()
        q = np.add(self._list[6:6 + self.n_joints], offset).tolist()
        pose = self.kin.pose(q) if any(s in BODY for s in perceptions) else ()
        out = []
        for s in perceptions:
            if s in BODY:
                out.append(pose[BODY.index(s)])
            else:
                leg, axis = foot_of(s)
                out.append(self.kin.foot(q, leg)[axis])
        return np.array(out)

    def render(self, size: tuple[int, int] | None = None,
               markers: Mapping[str, float] | None = None) -> np.ndarray:
        """The camera follows the body (:func:`hpct.backends.legged.camera.follow`)."""
        from hpct.backends.legged.camera import follow

        return follow(self, size)


class UrdfPlant(LeggedPlant):
    """``pybullet:urdf``: the legged plant, its body a URDF robot unless told otherwise
    (a class of its own: one plant spec per class)."""


SPEC = PlantSpec(
    backend="pybullet",
    model="legged",
    summary="a legged robot (the built-in box body on N three-joint legs, N even 4-12, or "
    "a URDF robot) over flat, rough, stair or sloped ground",
    params=LeggedParams,
    describe=describe,
    factory="hpct.backends.legged.plant:LeggedPlant",
    default_physics_dt=1.0 / 240.0,
    task_metrics=task_metrics,
)

URDF_SPEC = PlantSpec(
    backend="pybullet",
    model="urdf",
    summary="pybullet:legged with a URDF body by default (A1, Laikago, Aliengo, Mini "
    "Cheetah shipped)",
    params=UrdfParams,
    describe=describe,
    factory="hpct.backends.legged.plant:UrdfPlant",
    default_physics_dt=1.0 / 240.0,
    task_metrics=task_metrics,
)
# a plant built directly (not through the registry) is built for this spec
LeggedPlant.default_spec, UrdfPlant.default_spec = SPEC, URDF_SPEC
