"""The base of every config model, :class:`Strict`, and the field types several models
share (a name, a time window, a drive)."""

from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
)

from hpct.control.drivable import DRIVABLE

NAME = r"^[A-Za-z_][A-Za-z0-9_]*$"
Name = Annotated[str, Field(pattern=NAME)]


class Strict(BaseModel):
    """Unknown keys are errors; every number is finite (NaN and inf are refused).

    Built in code (``Model(field=...)``), a mistake raises
    :class:`hpct.config.build.CodeConfigError` with the messages a file would give, placed
    at the calling line; a file is validated without this constructor."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    # hpct.config.build, which places the messages (set when it is imported, which
    # importing hpct.config does): the models do not import it, as it reads them
    code: ClassVar[Any] = None

    def __init__(self, /, **data: Any) -> None:
        try:
            super().__init__(**data)
        except ValidationError as exc:
            if Strict.code is None:
                raise
            raise Strict.code.validation_error(exc, type(self), data) from None

    # validating a file (model_validate) does not call this constructor
    __init__.__pydantic_base_init__ = True  # type: ignore[attr-defined]


def _ordered(window: tuple[float, float | None]) -> tuple[float, float | None]:
    t0, t1 = window
    if t0 < 0:
        raise ValueError(f"a window starts at t0 >= 0, got {t0}")
    if t1 is not None and t1 <= t0:
        raise ValueError(f"a window needs t0 < t1, got [{t0}, {t1}]")
    return window


# [t0, t1) in seconds, t1 null: to the end of the run
TimeWindow = Annotated[tuple[float, float | None], AfterValidator(_ordered)]


class DriveConfig(Strict):
    """Route a controller's output to a parameter of the level below instead of through
    the linkage: ``target`` is ``CONTROLLER.PARAM`` of the level below or
    ``linkage.UPPER.LOWER`` of the level below's own linkage (the matrix between the level
    below and the one under it)."""

    target: str = Field(description=f"CONTROLLER.PARAM (PARAM one of {', '.join(DRIVABLE)}) "
                        "or linkage.UPPER.LOWER")
    gain: float = Field(1.0, description="multiplies the output")
    mode: Literal["add", "set"] = Field(
        "add", description="add to the configured value, or replace it"
    )
