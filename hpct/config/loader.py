"""Read an experiment file: safe YAML with line marks, overrides, schema, semantics.

Every problem becomes a :class:`~hpct.config.errors.Problem` that names the file, line,
column and field path; :func:`load_config` raises one :class:`ConfigError` with all of them.
"""

from __future__ import annotations

import difflib
import typing
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from hpct.config.errors import ConfigError, FieldError, Issue, Loc, Problem, SemanticError
from hpct.config.models import ExperimentConfig
from hpct.config.overrides import OverrideError, apply_overrides
from hpct.config.yaml_doc import (
    _FAST_LOADER,
    Document,
    inherited,
    non_finite,
    parse_yaml,
    read_text,
)

_TYPE_TAGS = {"float", "int", "str", "bool", "none", "list", "dict", "tuple"}


def _model_names() -> set[str]:
    from hpct.config import models

    return {name for name, obj in vars(models).items()
            if isinstance(obj, type) and issubclass(obj, BaseModel)}


_MODEL_TAGS = _model_names()  # union members appear in error locations by class name


def _is_tag(elem: str | int) -> bool:
    """A pydantic union-member tag in an error location, not a key of the data (a key such
    as a controller named ``X`` must stay)."""
    if not isinstance(elem, str):
        return False
    return "[" in elem or elem in _TYPE_TAGS or elem in _MODEL_TAGS \
        or elem.startswith("function")


def _data_loc(loc: Loc, missing: bool) -> Loc:
    """``missing`` also for an unknown key: the last element is then a key, not a tag."""
    kept = [e for e in loc[:-1] if not _is_tag(e)]
    last = loc[-1] if loc else None
    if last is not None and (missing or not _is_tag(last)):
        kept.append(last)
    return tuple(kept)


def _model_at(loc: Loc, root: type[BaseModel] = ExperimentConfig) -> type[BaseModel] | None:
    """The pydantic model whose fields apply at ``loc`` under ``root`` (for 'did you
    mean')."""
    current: Any = root
    for elem in loc:
        current = _step(current, elem)
        if current is None:
            return None
    if isinstance(current, type) and issubclass(current, BaseModel):
        return current
    return _descend(current)


def _step(annotation: Any, elem: str | int) -> Any:
    """The annotation one element further along: a model's field, a list item, a dict value."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        info = annotation.model_fields.get(str(elem))
        return info.annotation if info is not None else None
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is list and args and isinstance(elem, int):
        return args[0]
    if origin is dict and len(args) == 2:
        return args[1]
    for arg in args:  # Optional / Union: the first member that has this element
        found = _step(arg, elem)
        if found is not None:
            return found
    return None


def _descend(annotation: Any) -> Any:
    """Through Optional / list / dict / Union to the first model inside."""
    for arg in typing.get_args(annotation) or ():
        if isinstance(arg, type) and issubclass(arg, BaseModel):
            return arg
        inner = _descend(arg)
        if inner is not None:
            return inner
    return None


def _message(err: ErrorDetails, loc: Loc, root: type[BaseModel] = ExperimentConfig) -> str:
    kind = err["type"]
    if kind == "extra_forbidden":
        key = str(loc[-1])
        model = _model_at(loc[:-1], root)
        hint = ""
        if model is not None:
            close = difflib.get_close_matches(key, list(model.model_fields), n=1, cutoff=0.6)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            if not hint:
                hint = f"; allowed: {', '.join(model.model_fields)}"
        return f"unknown key {key!r}{hint}"
    if kind == "missing":
        return "required field is missing"
    msg = str(err["msg"])
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if "input" in err and kind not in ("value_error", "assertion_error"):
        shown = repr(err["input"])
        msg += f" (got {shown if len(shown) < 60 else shown[:57] + '...'})"
    return msg


def _field_loc(loc: Loc, err: ErrorDetails) -> Loc:
    """A model validator's :class:`FieldError` is placed at its field (a path, for a
    field inside a list or mapping)."""
    cause = (err.get("ctx") or {}).get("error")
    if not isinstance(cause, FieldError):
        return loc
    return (*loc, *cause.field) if isinstance(cause.field, tuple) else (*loc, cause.field)


def _is_type_mismatch(kind: str) -> bool:
    return kind.endswith(("_type", "_parsing"))


def problems_from_validation(exc: ValidationError, doc: Document,
                             root: type[BaseModel] = ExperimentConfig) -> list[Problem]:
    """One problem per place, placed by ``doc``; ``root``: the model validated."""
    errors = [(_field_loc(_data_loc(tuple(e["loc"]), e["type"] in ("missing",
                                                                   "extra_forbidden")), e), e)
              for e in exc.errors()]
    deeper = {loc[:n] for loc, _ in errors for n in range(len(loc))}
    grouped: dict[Loc, list[str]] = {}
    for loc, err in errors:
        if _is_type_mismatch(err["type"]) and loc in deeper:
            continue  # a union member of another type got further: its errors say more
        message = _message(err, loc, root)
        msgs = grouped.setdefault(loc, [])
        if message not in msgs:
            msgs.append(message)
    problems = []
    for loc, msgs in grouped.items():
        text = msgs[0] if len(msgs) == 1 else "; or ".join(msgs)
        problems.append(doc.problem(loc, text))
    return problems


# ----------------------------------------------------------------- entry point


def read_document(path: str | Path, overrides: list[str] | None = None, *,
                  fast: bool = False, text: str | None = None) -> Document:
    """Parse ``path`` (or ``text``, reported as ``path``), apply the overrides; every
    number must be finite."""
    file = str(path)
    if text is None:
        text = read_text(path)
    doc = parse_yaml(text, file, fast=fast)
    if not isinstance(doc.data, dict):
        raise ConfigError([Problem(file, 1, 1, "", "the top level must be a mapping")])
    if "extends" in doc.data or "remove" in doc.data:
        from hpct.config.extends import extend

        doc = extend(doc, fast=fast)
    if overrides:
        try:
            doc.overridden = apply_overrides(doc.data, overrides)
        except OverrideError as exc:
            raise ConfigError([Problem("--set", exc.index, 1, exc.path, exc.message)]) from None
    bad = non_finite(doc.data)
    if bad:
        raise ConfigError([doc.problem(loc, f"must be a finite number, got {value}")
                           for loc, value in bad])
    return doc


def load_config(path: str | Path, overrides: list[str] | None = None, *,
                text: str | None = None) -> tuple[ExperimentConfig, Any]:
    """Validate a file fully (or ``text``, reported as ``path``); returns the model and its
    resolved form.

    Raises :class:`ConfigError` listing every problem found.
    """
    model, resolved, _ = load_checked(path, overrides, text=text)
    return model, resolved


def load_checked(path: str | Path, overrides: list[str] | None = None, *,
                 text: str | None = None) -> tuple[ExperimentConfig, Any, Document]:
    """:func:`load_config`, and the document that was validated (bases merged, overrides
    applied)."""
    if text is None:
        text = read_text(path)
    try:
        return _load(path, overrides, fast=True, text=text)
    except ConfigError:
        if _FAST_LOADER is None:
            raise
    return _load(path, overrides, fast=False, text=text)  # the reference parse places them


def _load(path: str | Path, overrides: list[str] | None, fast: bool,
          text: str | None = None) -> tuple[ExperimentConfig, Any, Document]:
    from hpct.config.semantic import resolve

    doc = read_document(path, overrides, fast=fast, text=text)
    try:
        model = ExperimentConfig.model_validate(doc.data)
    except ValidationError as exc:
        raise ConfigError(problems_from_validation(exc, doc)) from None
    try:
        resolved = resolve(model, source=str(path))
    except SemanticError as exc:
        raise ConfigError([doc.problem(doc.given_at(i.loc, i.also), i.message)
                           for i in exc.issues]) from None
    return model, resolved, doc


__all__ = ["ConfigError", "Document", "Issue", "inherited", "load_checked", "load_config",
           "non_finite", "parse_yaml", "read_document", "read_text"]


def resolved_yaml(path: str | Path, overrides: list[str] | None = None, *,
                  text: str | None = None) -> str:
    """The config ``path`` stands for, bases merged and overrides applied, as YAML (after
    validating it: raises :class:`ConfigError` as :func:`load_config`).
    """
    from hpct.config.extends import dump_yaml

    doc = load_checked(path, overrides, text=text)[2]
    return dump_yaml(doc.data)
