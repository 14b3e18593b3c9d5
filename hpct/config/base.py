"""The base of every config model, :class:`Strict`, and the field types several models
share (a name, a time window)."""

from __future__ import annotations

from typing import Annotated

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
)

NAME = r"^[A-Za-z_][A-Za-z0-9_]*$"
Name = Annotated[str, Field(pattern=NAME)]


class Strict(BaseModel):
    """Unknown keys are errors; every number is finite (NaN and inf are refused)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


def _ordered(window: tuple[float, float | None]) -> tuple[float, float | None]:
    t0, t1 = window
    if t0 < 0:
        raise ValueError(f"a window starts at t0 >= 0, got {t0}")
    if t1 is not None and t1 <= t0:
        raise ValueError(f"a window needs t0 < t1, got [{t0}, {t1}]")
    return window


# [t0, t1) in seconds, t1 null: to the end of the run
TimeWindow = Annotated[tuple[float, float | None], AfterValidator(_ordered)]
