"""The base of every config model."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Strict(BaseModel):
    """Unknown keys are errors; every number is finite (NaN and inf are refused)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
