"""The legged plant's parameters, nested by concept (``plant.params.<group>.<name>``):

* ``body``: the robot (:mod:`hpct.backends.legged.body`): the built-in robot's dimensions,
  or ``urdf: NAME_OR_PATH`` and a URDF robot's options;
* ``terrain``: the ground (:mod:`hpct.backends.legged.terrain`), its ``kind`` choosing
  its fields;
* ``sensing``: contact, stance, the pose's plane, body.height, odometry
  (:mod:`hpct.backends.legged.sensing`);
* ``gyro``: the yaw gyro's bias and noise (:mod:`hpct.backends.legged.gyro`);
* ``world``: the engine's settings and the start heading (:mod:`hpct.backends.legged.world`);
* ``events``: what counts as a fall, what a removed leg leaves
  (:mod:`hpct.backends.legged.events`);
* ``objects``: food and landmarks (:mod:`hpct.backends.legged.objects`);
* ``randomise``: physics drawn per run, sensor noise and delays
  (:mod:`hpct.backends.legged.randomise`).

The parameters were once flat (``plant.params.stairs_riser``); :data:`MOVED` names each
old name's new place, and a config that still uses one is told where it went.
"""

from __future__ import annotations

import functools
from typing import Any, ClassVar

from pydantic import (
    BaseModel,
    Field,
    SerializeAsAny,
    ValidationInfo,
    ValidatorFunctionWrapHandler,
    field_validator,
)

from hpct.backends.base import PlantParams
from hpct.backends.legged import terrain as terrains
from hpct.backends.legged.body import BodyParams, BuiltinBody
from hpct.backends.legged.body_urdf import UrdfBody
from hpct.backends.legged.events import EventsParams
from hpct.backends.legged.gyro import GyroParams
from hpct.backends.legged.objects import ObjectsParams
from hpct.backends.legged.randomise import LeggedRandomise, check_payload
from hpct.backends.legged.sensing import SensingParams
from hpct.backends.legged.terrain import Flat, TerrainParams
from hpct.backends.legged.world import WorldParams

_BODY = ("legs", "hip_mass", "thigh_length", "thigh_mass", "shin_length", "shin_mass",
         "foot_radius", "foot_friction", "leg_span", "yaw_limits", "pitch_limits",
         "knee_limits", "yaw_torque", "pitch_torque", "knee_torque", "joint_damping",
         "armature", "start_height", "footprint_height", "kinematic_errors",
         # a URDF body's
         "urdf", "feet", "base_rpy", "roles", "joint_roles", "stand", "rest", "torque_limit")
_SENSING = ("stance", "contact_on", "contact_off", "contact_release", "plane",
            "foothold_blend", "odometry_filter", "odometry_weights")

# old flat name -> its place under plant.params
MOVED: dict[str, str] = {
    **{name: f"body.{name}" for name in _BODY},
    "body_length": "body.length", "body_width": "body.width",
    "body_thickness": "body.thickness", "body_mass": "body.mass",
    "ground_friction": "terrain.friction",
    **{f"rough_{k}": f"terrain.{k} (with terrain.kind: rough)"
       for k in ("amplitude", "cell", "size")},
    **{f"stairs_{k}": f"terrain.{k} (with terrain.kind: stairs)"
       for k in ("start", "riser", "tread", "count", "width", "landing", "direction")},
    **{name: f"sensing.{name}" for name in _SENSING},
    "height_sensing": "sensing.height",
    "solver_iterations": "world.solver_iterations", "start_yaw": "world.start_yaw",
    "fall_tilt_deg": "events.fall_tilt_deg", "drop_removed_legs": "events.drop_removed_legs",
    "food": "objects.food", "landmarks": "objects.landmarks",
    "landmark_radius": "objects.landmark_radius",
}


def parse_body(value: Any, context: Any, urdf_default: bool) -> BodyParams:
    """``plant.params.body``: a URDF robot when it names ``urdf`` (or the plant is
    ``pybullet:urdf``), else the built-in robot."""
    if isinstance(value, BodyParams):
        return value
    if not isinstance(value, dict):
        raise ValueError("body needs a mapping (the built-in robot's dimensions, or urdf: ...)")
    cls = UrdfBody if "urdf" in value or urdf_default else BuiltinBody
    return cls.model_validate(value, context=context)


class LeggedParams(PlantParams):
    """``pybullet:legged``: a legged robot (built-in or from a URDF) over a terrain."""

    # the body a mapping without `urdf` is: built-in (pybullet:legged) or URDF (pybullet:urdf)
    urdf_body: ClassVar[bool] = False

    body: SerializeAsAny[BodyParams] = Field(
        default_factory=BuiltinBody, description="the robot: the built-in robot's "
        "dimensions, or urdf: NAME_OR_PATH and a URDF robot's options",
    )
    terrain: SerializeAsAny[TerrainParams] = Field(
        default_factory=Flat, description="the ground: kind (flat, rough, stairs, slope, or "
        "a registered kind) and that kind's parameters",
    )
    sensing: SensingParams = Field(default_factory=SensingParams,
                                   description="contact, stance, pose plane, odometry")
    gyro: GyroParams = Field(default_factory=GyroParams,
                             description="the yaw gyro's bias and noise")
    world: WorldParams = Field(default_factory=WorldParams,
                               description="engine settings and the start heading")
    events: EventsParams = Field(default_factory=EventsParams,
                                 description="what counts as a fall; removed legs")
    objects: ObjectsParams = Field(default_factory=ObjectsParams,
                                   description="food and landmarks")
    randomise: LeggedRandomise | None = Field(
        None, description="drawn per run from the seed: physics (friction, payload, centre "
        "of mass, link masses, motor strength), encoder offsets; sensor noise and delays "
        "(docs/robustness.md)")

    @field_validator("body", mode="wrap")
    @classmethod
    def _body(cls, v: Any, handler: ValidatorFunctionWrapHandler,
              info: ValidationInfo) -> BodyParams:
        return parse_body(v, info.context, cls.urdf_body)

    @field_validator("terrain", mode="wrap")
    @classmethod
    def _terrain(cls, v: Any, handler: ValidatorFunctionWrapHandler,
                 info: ValidationInfo) -> TerrainParams:
        if isinstance(v, str):
            raise ValueError(f"terrain is a mapping: terrain: {{kind: {v}}}, with that "
                             "kind's parameters in it")
        return terrains.parse(v, info.context)

    @field_validator("randomise")
    @classmethod
    def _randomise(cls, v: LeggedRandomise | None,
                   info: ValidationInfo) -> LeggedRandomise | None:
        body = info.data.get("body")
        if v is not None and body is not None:
            base = body.mass if isinstance(body, BuiltinBody) else body.total_mass()
            problem = check_payload(v, base, "base" if isinstance(body, BuiltinBody)
                                    else "robot")
            if problem is not None:
                raise ValueError(problem)
        return v

    @functools.cached_property
    def legs(self) -> int:
        """The body's number of legs."""
        return self.body.n_legs()

    @classmethod
    def unknown_parameter(cls, loc: tuple[str | int, ...]) -> str | None:
        """Where an old flat name went; for a key no group has, the group's names."""
        from hpct.backends.registry import did_you_mean

        key = str(loc[-1])
        if len(loc) == 1:
            if key in MOVED:
                return f"moved to plant.params.{MOVED[key]}"
            return None
        group, where = str(loc[0]), ".".join(map(str, loc[:-1]))
        if group == "body" and len(loc) == 2:
            urdf, builtin = list(UrdfBody.model_fields), list(BuiltinBody.model_fields)
            if key in builtin:
                return f"a URDF body has no parameter {key!r} (the URDF gives its geometry)"
            if key in urdf:
                return (f"the built-in body has no parameter {key!r} (a URDF robot's: give "
                        "body.urdf)")
            return f"no body parameter {key!r}{did_you_mean(key, [*builtin, *urdf])}"
        if group == "terrain" and len(loc) == 2:
            names = sorted({n for k in terrains.kinds()
                            for n in terrains.terrain_class(k).model_fields})
            return f"no terrain parameter {key!r}{did_you_mean(key, names)}"
        model: Any = cls
        for part in loc[:-1]:
            field = model.model_fields.get(str(part)) if model is not None else None
            model = _model_of(field.annotation) if field is not None else None
        if model is None:
            return None
        names = list(model.model_fields)
        return (f"{where} has no parameter {key!r}"
                + (did_you_mean(key, names) or f"; parameters: {', '.join(names)}"))


def _model_of(annotation: Any) -> type[BaseModel] | None:
    """The model class a field holds (``X`` or ``X | None``), else None."""
    for candidate in (annotation, *getattr(annotation, "__args__", ())):
        if isinstance(candidate, type) and issubclass(candidate, BaseModel):
            return candidate
    return None


class UrdfParams(LeggedParams):
    """``pybullet:urdf``: the legged plant whose body is a URDF robot (A1 by default)."""

    urdf_body: ClassVar[bool] = True

    body: SerializeAsAny[BodyParams] = Field(
        default_factory=lambda: parse_body({}, None, True), description="the robot: "
        "urdf: NAME_OR_PATH (default a1) and a URDF robot's options",
    )
