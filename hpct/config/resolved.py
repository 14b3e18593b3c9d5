"""The resolved form of a config, which the core runs: every name checked, every default
filled in (built by :func:`hpct.config.semantic.resolve`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hpct.backends.base import Interface, PlantParams, PlantSpec
from hpct.config.errors import Loc
from hpct.config.models import ExperimentConfig, Linkage, Reference
from hpct.control.gait import GaitSettings
from hpct.control.sequence import SequenceSettings
from hpct.timestep import substeps


@dataclass
class Drive:
    gain: float
    mode: str
    param: str  # one of DRIVABLE, or "linkage"
    controller: int = -1  # index in the level below (for parameters)
    entry: tuple[int, int] = (-1, -1)  # (upper, lower) in the level below's linkage


@dataclass
class ControllerSpec:
    name: str
    perception: dict[str, float]
    kp: float
    ki: float
    kd: float
    d_filter: float
    low: float
    high: float
    i_limit: float
    bias: float
    settle_band: float | None
    actuator: str | None
    drives: list[Drive]
    loc: Loc
    feedforward: float = 0.0
    p_filter: float = 0.0  # perception low-pass time constant, s (0: none)
    rate_of: str | None = None  # a signal whose rate of change the perception blends in
    rate_blend: float = 0.0  # the blend's time constant, s


@dataclass
class LevelSpec:
    name: str
    controllers: list[ControllerSpec]
    linkage: Linkage | None
    matrix: np.ndarray | None  # static linkage before noise; None for jacobian / top
    loc: Loc
    gait: GaitSettings | None = None
    sequence: SequenceSettings | None = None  # its channels follow the controllers
    jacobian_rows: list[int] = field(default_factory=list)  # rows evaluated from the plant
    velocity_rows: list[int] = field(default_factory=list)  # rows of the plant's body_rates

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.controllers]


@dataclass
class Resolved:
    """An experiment with every name checked and every default filled in."""

    model: ExperimentConfig
    spec: PlantSpec
    params: PlantParams
    interface: Interface
    levels: list[LevelSpec]
    physics_dt: float
    control_dt: float
    references: dict[str, Reference]
    source: str = ""
    controller_level: dict[str, int] = field(default_factory=dict)

    @property
    def substeps(self) -> int:
        return substeps(self.control_dt, self.physics_dt)
