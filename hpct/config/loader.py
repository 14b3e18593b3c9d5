"""Read an experiment file: safe YAML with line marks, overrides, schema, semantics.

Every problem becomes a :class:`~hpct.config.errors.Problem` that names the file, line,
column and field path; :func:`load_config` raises one :class:`ConfigError` with all of them.
"""

from __future__ import annotations

import difflib
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from hpct.config.errors import ConfigError, Issue, Loc, Problem, SemanticError
from hpct.config.models import Experiment
from hpct.config.overrides import OverrideError, apply_overrides

Mark = tuple[int, int]


@dataclass
class Document:
    """Parsed YAML data with the position of every value and mapping key."""

    file: str
    data: Any
    marks: dict[Loc, Mark] = field(default_factory=dict)
    key_marks: dict[Loc, Mark] = field(default_factory=dict)
    overridden: dict[Loc, tuple[int, str]] = field(default_factory=dict)

    def problem(self, loc: Loc, message: str) -> Problem:
        """Place a message at the deepest known position along ``loc``."""
        path = render_path(self.data, loc)
        for n in range(len(loc), -1, -1):
            prefix = loc[:n]
            if prefix in self.overridden:
                index, text = self.overridden[prefix]
                return Problem("--set", index, 1, path, f"{message} (from --set {text})")
        for n in range(len(loc), -1, -1):
            prefix = loc[:n]
            if prefix in self.key_marks and n == len(loc):
                line, col = self.key_marks[prefix]
                return Problem(self.file, line, col, path, message)
            if prefix in self.marks:
                line, col = self.marks[prefix]
                return Problem(self.file, line, col, path, message)
        return Problem(self.file, 1, 1, path, message)


def parse_yaml(text: str, file: str) -> Document:
    """Safe-load YAML, recording marks; duplicate keys and non-standard tags are errors."""
    loader = yaml.SafeLoader(text)
    doc = Document(file=file, data=None)
    try:
        node = loader.get_single_node()
        if node is None:
            raise ConfigError([Problem(file, 1, 1, "", "the file is empty")])
        doc.data = _construct(loader, node, (), doc)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        what = exc.problem or str(exc)
        if "could not determine a constructor" in what:
            what = f"tag not allowed: {what.split('tag')[-1].strip()}"
        raise ConfigError([Problem(file, line, col, "", f"YAML: {what}")]) from None
    except yaml.YAMLError as exc:
        raise ConfigError([Problem(file, 1, 1, "", f"YAML: {exc}")]) from None
    finally:
        loader.dispose()
    return doc


def _construct(loader: yaml.SafeLoader, node: yaml.Node, loc: Loc, doc: Document) -> Any:
    doc.marks[loc] = (node.start_mark.line + 1, node.start_mark.column + 1)
    if isinstance(node, yaml.MappingNode):
        if node.tag not in ("tag:yaml.org,2002:map",):
            raise yaml.constructor.ConstructorError(
                None, None, f"tag not allowed: {node.tag}", node.start_mark
            )
        loader.flatten_mapping(node)
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            if not isinstance(key, str | int | float | bool):
                raise yaml.constructor.ConstructorError(
                    None, None, "mapping keys must be plain scalars", key_node.start_mark
                )
            key = str(key) if not isinstance(key, str) else key
            if key in out:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}", key_node.start_mark
                )
            doc.key_marks[(*loc, key)] = (
                key_node.start_mark.line + 1,
                key_node.start_mark.column + 1,
            )
            out[key] = _construct(loader, value_node, (*loc, key), doc)
        return out
    if isinstance(node, yaml.SequenceNode):
        if node.tag != "tag:yaml.org,2002:seq":
            raise yaml.constructor.ConstructorError(
                None, None, f"tag not allowed: {node.tag}", node.start_mark
            )
        return [_construct(loader, item, (*loc, i), doc) for i, item in enumerate(node.value)]
    return loader.construct_object(node, deep=True)


def render_path(data: Any, loc: Loc) -> str:
    """Dotted path; list items that carry a unique ``name`` are shown by it."""
    parts: list[str] = []
    cur = data
    for elem in loc:
        if isinstance(cur, list) and isinstance(elem, int):
            item = cur[elem] if 0 <= elem < len(cur) else None
            name = item.get("name") if isinstance(item, dict) else None
            named = [x.get("name") for x in cur if isinstance(x, dict)]
            parts.append(str(name) if isinstance(name, str) and named.count(name) == 1
                         else str(elem))
            cur = item
        else:
            parts.append(str(elem))
            cur = cur.get(elem) if isinstance(cur, dict) else None
    return ".".join(parts)


# ----------------------------------------------------------------- pydantic errors -> Problems

_TYPE_TAGS = {"float", "int", "str", "bool", "none", "list", "dict", "tuple"}


def _is_tag(elem: str | int) -> bool:
    if not isinstance(elem, str):
        return False
    return "[" in elem or elem in _TYPE_TAGS or elem[:1].isupper() or elem.startswith("function")


def _data_loc(loc: Loc, missing: bool) -> Loc:
    kept = [e for e in loc[:-1] if not _is_tag(e)]
    last = loc[-1] if loc else None
    if last is not None and (missing or not _is_tag(last)):
        kept.append(last)
    return tuple(kept)


def _model_at(loc: Loc) -> type[BaseModel] | None:
    """The pydantic model whose fields apply at ``loc`` (for 'did you mean')."""
    current: Any = Experiment
    for elem in loc:
        if isinstance(current, type) and issubclass(current, BaseModel):
            info = current.model_fields.get(str(elem))
            if info is None:
                return None
            current = info.annotation
            continue
        current = _descend(current)
        if current is None:
            return None
        if isinstance(current, type) and issubclass(current, BaseModel):
            info = current.model_fields.get(str(elem))
            current = info.annotation if info else None
    current = _descend(current) if not (
        isinstance(current, type) and issubclass(current, BaseModel)) else current
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _descend(annotation: Any) -> Any:
    """Through Optional / list / dict / Union to the first model inside."""
    for arg in typing.get_args(annotation) or ():
        if isinstance(arg, type) and issubclass(arg, BaseModel):
            return arg
        inner = _descend(arg)
        if inner is not None:
            return inner
    return None


def _message(err: dict[str, Any], loc: Loc) -> str:
    kind = err["type"]
    if kind == "extra_forbidden":
        key = str(loc[-1])
        model = _model_at(loc[:-1])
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


def problems_from_validation(exc: ValidationError, doc: Document) -> list[Problem]:
    grouped: dict[Loc, list[str]] = {}
    for err in exc.errors():
        loc = _data_loc(tuple(err["loc"]), err["type"] == "missing")
        message = _message(err, loc)
        msgs = grouped.setdefault(loc, [])
        if message not in msgs:
            msgs.append(message)
    problems = []
    for loc, msgs in grouped.items():
        text = msgs[0] if len(msgs) == 1 else "; or ".join(msgs)
        problems.append(doc.problem(loc, text))
    return problems


# ----------------------------------------------------------------- entry point


def read_document(path: str | Path, overrides: list[str] | None = None) -> Document:
    file = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError([Problem(file, 1, 1, "", f"cannot read: {exc.strerror}")]) from None
    except UnicodeDecodeError:
        raise ConfigError([Problem(file, 1, 1, "", "not UTF-8 text")]) from None
    doc = parse_yaml(text, file)
    if not isinstance(doc.data, dict):
        raise ConfigError([Problem(file, 1, 1, "", "the top level must be a mapping")])
    if overrides:
        try:
            doc.overridden = apply_overrides(doc.data, overrides)
        except OverrideError as exc:
            raise ConfigError([Problem("--set", exc.index, 1, exc.path, exc.message)]) from None
    return doc


def load_config(path: str | Path, overrides: list[str] | None = None) -> tuple[Experiment, Any]:
    """Validate a file fully; returns the model and its resolved form.

    Raises :class:`ConfigError` listing every problem found.
    """
    from hpct.config.semantic import resolve

    doc = read_document(path, overrides)
    try:
        model = Experiment.model_validate(doc.data)
    except ValidationError as exc:
        raise ConfigError(problems_from_validation(exc, doc)) from None
    try:
        resolved = resolve(model, source=str(path))
    except SemanticError as exc:
        raise ConfigError([doc.problem(i.loc, i.message) for i in exc.issues]) from None
    return model, resolved


__all__ = ["ConfigError", "Document", "Issue", "load_config", "parse_yaml", "read_document"]
