"""The reference signals a config gives its top controllers: a number, ``steps``,
``waypoints``, ``sine`` or ``move``, each a model; :data:`Reference` is their union,
told apart by the key given (so a mistake is reported against that form only)."""

from __future__ import annotations

import itertools
from typing import Annotated, Any

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    field_validator,
    model_validator,
)

from hpct.config.base import Strict


class Steps(Strict):
    steps: list[tuple[float, float]] = Field(min_length=1, description="[[t, value], ...]")
    initial: float = Field(0.0, description="value before the first step")

    @field_validator("steps")
    @classmethod
    def _monotone(cls, points: list[tuple[float, float]]) -> list[tuple[float, float]]:
        return _check_times(points)


class Waypoints(Strict):
    waypoints: list[tuple[float, float]] = Field(
        min_length=1, description="[[t, value], ...] joined by straight lines"
    )

    @field_validator("waypoints")
    @classmethod
    def _monotone(cls, points: list[tuple[float, float]]) -> list[tuple[float, float]]:
        return _check_times(points)


class Sine(Strict):
    amplitude: float = Field(description="half the peak-to-peak swing")
    period: float = Field(gt=0, description="s")
    offset: float = Field(0.0, description="the value the sine swings about")
    phase: float = Field(0.0, description="radians")
    start: float = Field(0.0, description="time the sine begins, s (before it: its value at "
                         "that time)")


class SineRef(Strict):
    sine: Sine = Field(description="offset + amplitude sin(2 pi (t - start) / period + phase)")


class Move(Strict):
    """An operator's move: from one value to another at a set speed, starting at ``start``,
    the speed easing in and out over ``ease`` seconds (raised cosine) at each end."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True, allow_inf_nan=False)

    start: float = Field(ge=0, description="when the move begins, s")
    from_: float = Field(alias="from", description="value before the move")
    to: float = Field(description="value after the move")
    speed: float = Field(gt=0, description="cruising speed, units per second")
    ease: float = Field(0.0, ge=0, description="seconds of speed ramp at each end")

    @property
    def duration(self) -> float:
        """Time from start to arrival: distance / speed + ease."""
        return abs(self.to - self.from_) / self.speed + self.ease

    @model_validator(mode="after")
    def _ease_fits(self) -> Move:
        if 2 * self.ease > self.duration + 1e-12:
            raise ValueError(f"ease ({self.ease} s) is too long for a move of "
                             f"{abs(self.to - self.from_)} at {self.speed} per s")
        return self


class MoveRef(Strict):
    move: Move | list[Move] = Field(description="one move, or moves one after another")

    @property
    def moves(self) -> list[Move]:
        return self.move if isinstance(self.move, list) else [self.move]

    @model_validator(mode="after")
    def _in_sequence(self) -> MoveRef:
        moves = self.moves
        if not moves:
            raise ValueError("`move` needs at least one move")
        for a, b in itertools.pairwise(moves):
            if b.start < a.start + a.duration - 1e-9:
                raise ValueError(f"a move starting at {b.start} s overlaps the one before "
                                 f"(which ends at {a.start + a.duration:g} s)")
            if abs(b.from_ - a.to) > 1e-12:
                raise ValueError(f"a move starting at {b.start} s begins at {b.from_}, but "
                                 f"the move before ends at {a.to}")
        return self


_REFERENCE_KEYS = {"steps": "Steps", "waypoints": "Waypoints", "sine": "SineRef",
                   "move": "MoveRef"}


def _reference_kind(value: Any) -> str | None:
    """Which reference form a value is, so a mistake is reported against that form only."""
    if isinstance(value, BaseModel):
        return type(value).__name__
    if isinstance(value, dict):
        return next((tag for key, tag in _REFERENCE_KEYS.items() if key in value), None)
    if isinstance(value, int | float) and not isinstance(value, bool):
        return "float"
    return None


Reference = Annotated[
    Annotated[float, Field(allow_inf_nan=False), Tag("float")]
    | Annotated[Steps, Tag("Steps")]
    | Annotated[Waypoints, Tag("Waypoints")]
    | Annotated[SineRef, Tag("SineRef")]
    | Annotated[MoveRef, Tag("MoveRef")],
    Discriminator(
        _reference_kind,
        custom_error_type="reference_kind",
        custom_error_message="a reference is a number or a mapping with one of: "
        "steps, waypoints, sine, move",
    ),
]


def _check_times(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    times = [t for t, _ in points]
    for i in range(1, len(times)):
        if times[i] < times[i - 1]:
            raise ValueError(f"times must not decrease: point {i} is at t = {times[i]}, "
                             f"after t = {times[i - 1]}")
    return points
