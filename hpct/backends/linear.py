"""Linear plants for the paper's analyses, integrated exactly (zero-order hold on inputs).

``point_mass``: m x'' = f.
``two_leg``: the simplified two-leg robot. Two vertical linear actuators of lengths x, y
at the ends of a body of length l; h = (x + y)/2, p = (y - x)/l, and, as the paper states
the model, m h'' = f_x + f_y and I p'' = (f_y - f_x) l.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypeVar

import numpy as np
from pydantic import Field

from hpct.backends.base import (
    Disturbance,
    Interface,
    NameIndex,
    Plant,
    PlantDiverged,
    PlantError,
    PlantParams,
    PlantSpec,
)


class LinearParams(PlantParams):
    bound: float = Field(1e6, gt=0, description="|state| beyond this counts as diverged")


L = TypeVar("L", bound=LinearParams)


class PointMassParams(LinearParams):
    mass: float = Field(1.0, gt=0, description="kg")
    x0: float = Field(0.0, description="initial position, m")
    v0: float = Field(0.0, description="initial velocity, m/s")


class TwoLegParams(LinearParams):
    mass: float = Field(1.0, gt=0, description="body mass m")
    length: float = Field(1.0, gt=0, description="body length l (distance between legs)")
    inertia: float = Field(1.0, gt=0, description="pitch moment of inertia I")
    h0: float = Field(0.0, description="initial height (relative to the reference point)")
    p0: float = Field(0.0, description="initial pitch, rad")


_DISTURB_1D = {"impulse": {"mass": 1}, "velocity": {"mass": 1}, "displace": {"mass": 1},
               "force": {"mass": 1}}
_DISTURB_2LEG = {
    kind: {"body.height": 1, "body.pitch": 1}
    for kind in ("impulse", "velocity", "displace", "force")
}


def _point_mass_interface(p: PointMassParams) -> Interface:
    return Interface(
        signals=("mass.x", "mass.vx"),
        actuators=("mass.force",),
        disturbances=_DISTURB_1D,
        metrics=("max_abs_x", "max_force"),
    )


def _two_leg_interface(p: TwoLegParams) -> Interface:
    return Interface(
        signals=(
            "body.height", "body.pitch", "body.height_rate", "body.pitch_rate",
            "leg_x.length", "leg_y.length", "leg_x.rate", "leg_y.rate",
        ),
        actuators=("leg_x.force", "leg_y.force"),
        disturbances=_DISTURB_2LEG,
        metrics=("max_abs_height", "max_abs_pitch", "final_height", "final_pitch"),
    )


class LinearPlant(Plant[L]):
    """x' = A x + B u, signals = C x; exact discretisation over physics_dt."""

    def __init__(self, params: L, physics_dt: float, *,
                 spec: PlantSpec[L] | None = None, gui: bool = False) -> None:
        super().__init__(params, physics_dt, spec=spec, gui=gui)
        self.A, self.B, self.C, self.names = self.matrices()
        self._signal_index = NameIndex(self.names, self.spec.key, "signal")
        self._cols = NameIndex(self.interface.actuators, self.spec.key, "actuator")
        self._discrete: tuple[np.ndarray, np.ndarray] | None = None  # made at reset
        self.x = np.zeros(self.A.shape[0])
        self.u = np.zeros(self.B.shape[1])
        self.u_held = np.zeros(self.B.shape[1])
        self._rows: dict[tuple[str, ...], np.ndarray] = {}

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[str, ...]]:
        raise NotImplementedError

    def initial_state(self) -> np.ndarray:
        raise NotImplementedError

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[str, ...]]:
        return self.A, self.B, self.C, self.names

    def reset(self, seed: int) -> None:
        if self._discrete is None:  # not at build: linear analysis needs only A, B, C
            self._discrete = _discretise(self.A, self.B, self.physics_dt)
        self.Ad, self.Bd = self._discrete
        self.time = 0.0
        self.x = self.initial_state()
        self.u[:] = 0.0
        self.u_held[:] = 0.0
        self._peak_u = 0.0
        self._peak_x = np.zeros_like(self.x)

    def step(self) -> None:
        self.x = self.Ad @ self.x + self.Bd @ (self.u + self.u_held)
        self.time += self.physics_dt

    def read(self, names: Sequence[str]) -> np.ndarray:
        key = tuple(names)
        rows = self._rows.get(key)
        if rows is None:
            rows = self._rows[key] = self.C[self._signal_index(key)]
        return rows @ self.x

    def write(self, names: Sequence[str], values: np.ndarray) -> None:
        self.u[self._cols(names)] = values

    def after_tick(self) -> None:
        if not np.all(np.isfinite(self.x)) or np.max(np.abs(self.x)) > self.params.bound:
            raise PlantDiverged(f"state beyond bound {self.params.bound:g}")
        self._peak_u = max(self._peak_u, float(np.max(np.abs(self.u))))
        self._peak_x = np.maximum(self._peak_x, np.abs(self.x))

    def _disturb_state(self, event: Disturbance, pos: int, vel: int, inertia: float) -> None:
        v = float(event.value[0])
        if event.kind == "displace":
            self.x[pos] += v
        elif event.kind == "velocity":
            self.x[vel] += v
        elif event.kind == "impulse":
            self.x[vel] += v / inertia
        elif event.kind == "force":
            self._hold_force(event.target, v)
        else:
            raise PlantError(f"{self.spec.key} does not support disturbance {event.kind!r}")

    def _hold_force(self, target: str, value: float) -> None:
        raise NotImplementedError


class PointMass(LinearPlant[PointMassParams]):
    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[str, ...]]:
        m = self.params.mass
        A = np.array([[0.0, 1.0], [0.0, 0.0]])
        B = np.array([[0.0], [1.0 / m]])
        return A, B, np.eye(2), ("mass.x", "mass.vx")

    def initial_state(self) -> np.ndarray:
        return np.array([self.params.x0, self.params.v0], dtype=float)

    def disturb(self, event: Disturbance) -> None:
        self._disturb_state(event, 0, 1, self.params.mass)

    def _hold_force(self, target: str, value: float) -> None:
        self.u_held[0] = value

    def metrics(self) -> dict[str, Any]:
        return {"max_abs_x": float(self._peak_x[0]), "max_force": self._peak_u}


class TwoLeg(LinearPlant[TwoLegParams]):
    """State (h, p, h', p'); inputs (f_x, f_y)."""

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[str, ...]]:
        m, length, inertia = self.params.mass, self.params.length, self.params.inertia
        A = np.zeros((4, 4))
        A[0, 2] = A[1, 3] = 1.0
        B = np.zeros((4, 2))
        B[2] = [1.0 / m, 1.0 / m]
        B[3] = [-length / inertia, length / inertia]
        half = length / 2.0
        C = np.array([
            [1, 0, 0, 0],          # body.height
            [0, 1, 0, 0],          # body.pitch
            [0, 0, 1, 0],          # body.height_rate
            [0, 0, 0, 1],          # body.pitch_rate
            [1, -half, 0, 0],      # leg_x.length = h - l p / 2
            [1, half, 0, 0],       # leg_y.length = h + l p / 2
            [0, 0, 1, -half],      # leg_x.rate
            [0, 0, 1, half],       # leg_y.rate
        ], dtype=float)
        return A, B, C, _two_leg_interface(self.params).signals

    def initial_state(self) -> np.ndarray:
        return np.array([self.params.h0, self.params.p0, 0.0, 0.0])

    def disturb(self, event: Disturbance) -> None:
        if event.target == "body.height":
            self._disturb_state(event, 0, 2, self.params.mass)
        else:
            self._disturb_state(event, 1, 3, self.params.inertia)

    def _hold_force(self, target: str, value: float) -> None:
        # a force on the height axis shared by both legs; a pitch "force" is a torque
        if target == "body.height":
            self.u_held[:] = value / 2.0
        else:
            share = value / (2.0 * self.params.length)
            self.u_held[:] = [-share, share]

    def metrics(self) -> dict[str, Any]:
        return {
            "max_abs_height": float(self._peak_x[0]),
            "max_abs_pitch": float(self._peak_x[1]),
            "final_height": float(self.x[0]),
            "final_pitch": float(self.x[1]),
        }


def _discretise(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation via the block matrix exponential."""
    from scipy.linalg import expm

    n, m = A.shape[0], B.shape[1]
    block = np.zeros((n + m, n + m))
    block[:n, :n] = A
    block[:n, n:] = B
    e = expm(block * dt)
    return e[:n, :n], e[:n, n:]


POINT_MASS = PlantSpec(
    backend="linear",
    model="point_mass",
    summary="m x'' = f: the two-level controller analysis",
    params=PointMassParams,
    describe=_point_mass_interface,
    factory="hpct.backends.linear:PointMass",
    linear=True,
    default_physics_dt=0.001,
)
TWO_LEG = PlantSpec(
    backend="linear",
    model="two_leg",
    summary="simplified two-leg robot: height and pitch over two linear legs",
    params=TwoLegParams,
    describe=_two_leg_interface,
    factory="hpct.backends.linear:TwoLeg",
    linear=True,
    default_physics_dt=0.001,
)
# a plant built directly (not through the registry) is built for this spec
PointMass.default_spec, TwoLeg.default_spec = POINT_MASS, TWO_LEG
