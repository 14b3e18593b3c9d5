"""Configs built in Python: the same checks and messages as a file, placed at the caller.

``hpct.Config(plant=..., levels=[hpct.Level(...)], ...)`` is
:class:`~hpct.config.models.ExperimentConfig` itself: a mistake in a model's fields, or
one that needs the plant's interface (a signal name, a linkage shape), raises
:class:`CodeConfigError`, whose lines read ``FILE:LINE:COL: path: message`` like a YAML
file's, with the Python file and line of the call that built the model.
:meth:`ExperimentConfig.to_yaml` writes a file that loads back to an equal config.
"""

from __future__ import annotations

import inspect
import os
import sys
from pathlib import Path
from typing import Any

import pydantic
import pydantic_core
from pydantic import BaseModel, ValidationError

from hpct.config.errors import ConfigError, Problem, SemanticError

_HPCT = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + os.sep
_SKIP = (_HPCT, os.path.dirname(os.path.abspath(pydantic.__file__)) + os.sep,
         os.path.dirname(os.path.abspath(pydantic_core.__file__)) + os.sep)


class CodeConfigError(ConfigError, ValueError):
    """A config built in code is wrong; ``str()`` has one located line per problem."""


def call_site() -> tuple[str, int, int]:
    """(file, line, column) of the innermost frame outside hpct and pydantic."""
    frame = sys._getframe(1)
    while frame is not None and frame.f_code.co_filename.startswith(_SKIP):
        frame = frame.f_back  # type: ignore[assignment]
    if frame is None:
        return "<python>", 1, 1
    info = inspect.getframeinfo(frame, context=0)
    col = info.positions.col_offset if info.positions and \
        info.positions.col_offset is not None else 0
    return frame.f_code.co_filename, info.lineno, col + 1


def _placed(problems: list[Problem], site: tuple[str, int, int]) -> list[Problem]:
    return [Problem(site[0], site[1], site[2], p.path, p.message) for p in problems]


def validation_error(exc: ValidationError, model: type[BaseModel],
                     data: dict[str, Any]) -> CodeConfigError:
    """The file loader's messages for a model built from ``data`` in code."""
    from hpct.config.loader import problems_from_validation
    from hpct.config.yaml_doc import Document

    site = call_site()
    problems = problems_from_validation(exc, Document(site[0], _plain(data)), model)
    return CodeConfigError(_placed(problems, site))


def _plain(data: Any) -> Any:
    """Models inside ``data`` as plain data (for paths that name list items)."""
    if isinstance(data, BaseModel):
        return data.model_dump(by_alias=True)
    if isinstance(data, dict):
        return {k: _plain(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [_plain(v) for v in data]
    return data


def resolve_in_code(model: Any) -> Any:
    """:func:`hpct.config.semantic.resolve` with its problems placed at the caller."""
    from hpct.config.semantic import resolve
    from hpct.config.yaml_doc import render_path

    try:
        return resolve(model)
    except SemanticError as exc:
        site = call_site()
        data = model.model_dump(by_alias=True)
        raise CodeConfigError([Problem(site[0], site[1], site[2], render_path(data, i.loc),
                                       i.message) for i in exc.issues]) from None


def to_yaml(model: BaseModel, path: str | Path | None = None) -> str:
    """The config as YAML text (the fields that were given, in the models' order, written
    as the shipped configs are); with ``path``, also written there (whole or not at all)."""
    from hpct.config.extends import dump_yaml

    text = dump_yaml(model.model_dump(mode="json", by_alias=True, exclude_unset=True))
    if path is not None:
        from hpct.atomic import atomic_path

        with atomic_path(Path(path)) as tmp:
            Path(tmp).write_text(text, encoding="utf-8")
    return text


def _install() -> None:
    from hpct.config.base import Strict

    Strict.code = sys.modules[__name__]


_install()
