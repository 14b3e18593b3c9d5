"""Tune files: YAML validated by :class:`TuneFileModel` (errors located ``FILE:LINE:COL``),
read as sweep files are, with the keys of a study (see :mod:`hpct.tune.spec`)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from hpct.sweep.errors import SweepError, from_problem, whole_file
from hpct.sweep.files import SweepFile

MAX_TRIALS = 100_000


class _ParamModel(BaseModel):
    model_config = ConfigDict(extra="forbid")
    low: float
    high: float
    log: bool = False
    int: bool = False


class TuneFileModel(BaseModel):
    """The keys of a tune file (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")
    name: str | None = None
    description: str | None = None
    config: str | None = None
    set: list[str] | dict[str, Any] | None = None
    params: dict[str, str | list[float | str] | _ParamModel | float] | None = None
    minimize: str | None = None
    maximize: str | None = None
    aggregate: str | None = None
    over: str | list[str | list[str] | dict[str, Any]] | None = None
    seeds: int | list[int] | None = None
    trials: int | None = None
    sampler: Literal["tpe", "cmaes", "random"] | None = None
    sampler_seed: Annotated[int, Field(ge=0, le=2**32 - 1)] | None = None
    claims: bool | None = None
    early_stop: bool | None = None
    baseline: bool | None = None
    timeout: float | None = None

    @field_validator("trials")
    @classmethod
    def _trials(cls, v: int | None) -> int | None:
        if v is not None and not 1 <= v <= MAX_TRIALS:
            raise ValueError(f"must be 1 .. {MAX_TRIALS}")
        return v

    @field_validator("timeout")
    @classmethod
    def _timeout(cls, v: float | None) -> float | None:
        if v is not None and not 0 < v < math.inf:
            raise ValueError("must be a positive number of seconds")
        return v


class TuneFile(SweepFile):
    """A tune file's data and the place of each of its entries (a sweep file's located
    errors, plus its validated model)."""

    def __init__(self, doc: Any = None) -> None:
        super().__init__(doc)
        self.model = TuneFileModel()


def read_tune_file(path: str | Path) -> TuneFile:
    p = Path(path)
    if not p.is_file():
        raise SweepError("no such tune file", whole_file(p))
    from hpct.config.errors import ConfigError
    from hpct.config.loader import problems_from_validation
    from hpct.config.yaml_doc import parse_yaml, read_text

    try:
        file = TuneFile(parse_yaml(read_text(p), str(p)))
    except ConfigError as exc:
        raise from_problem(exc.problems[0]) from None
    if not isinstance(file.data, dict):
        raise SweepError("a tune file is a mapping with config, params, minimize, ...",
                         whole_file(p))
    keys = list(TuneFileModel.model_fields)
    for key in file.data:
        if key not in keys:
            from hpct.backends.registry import did_you_mean

            raise file.error(f"unknown key{did_you_mean(str(key), keys)}; known: "
                             f"{', '.join(keys)}", key)
    try:
        file.model = TuneFileModel.model_validate(file.data)
    except ValidationError as exc:
        problems = problems_from_validation(exc, file.doc)
        raise from_problem(problems[0]) from None
    if file.model.minimize is not None and file.model.maximize is not None:
        raise file.error("give minimize or maximize, not both", "maximize")
    return file


def is_tune_file(path: str | Path) -> bool:
    """A YAML mapping with ``params`` (and neither ``levels`` nor ``plant``)."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError, UnicodeDecodeError, RecursionError):
        return False
    return isinstance(data, dict) and "levels" not in data and "plant" not in data and (
        "params" in data or "minimize" in data or "maximize" in data)
