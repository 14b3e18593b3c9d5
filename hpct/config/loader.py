"""Read an experiment file: safe YAML with line marks, overrides, schema, semantics.

Every problem becomes a :class:`~hpct.config.errors.Problem` that names the file, line,
column and field path; :func:`load_config` raises one :class:`ConfigError` with all of them.
"""

from __future__ import annotations

import difflib
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from hpct.config.errors import ConfigError, Issue, Loc, Problem, SemanticError
from hpct.config.models import ExperimentConfig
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
    files: dict[Loc, str] = field(default_factory=dict)  # values from a base (extends)
    bases: dict[str, str] = field(default_factory=dict)  # base file -> the file extending it

    def problem(self, loc: Loc, message: str) -> Problem:
        """Place a message at the deepest known position along ``loc`` (in the file that
        wrote the value there)."""
        path = render_path(self.data, loc)
        for n in range(len(loc), -1, -1):
            prefix = loc[:n]
            if prefix in self.overridden:
                index, text = self.overridden[prefix]
                return Problem("--set", index, 1, path, f"{message} (from --set {text})")
        for n in range(len(loc), -1, -1):
            prefix = loc[:n]
            mark = self.key_marks.get(prefix) if n == len(loc) else None
            mark = mark or self.marks.get(prefix)
            if mark is not None:
                file = self.files.get(prefix, self.file)
                return Problem(file, *mark, path, message + self._inherited(file))
        return Problem(self.file, 1, 1, path, message)

    def _inherited(self, file: str) -> str:
        children: list[str] = []
        while file in self.bases and len(children) < len(self.bases):
            file = self.bases[file]
            children.append(file)
        return inherited(children)


def inherited(children: list[str]) -> str:
    """' (inherited by b.yaml <- a.yaml)': the files that extend a base, nearest first."""
    return f" (inherited by {' <- '.join(children)})" if children else ""


MAX_NODES = 200_000  # values after alias expansion; real configs have a few thousand


class _NodeError(Exception):
    """A YAML node that is not allowed, with where it is in the data."""

    def __init__(self, loc: Loc, node: yaml.Node, message: str) -> None:
        super().__init__(message)
        self.loc, self.message = loc, message
        self.mark = (node.start_mark.line + 1, node.start_mark.column + 1)


def _tag(tag: str) -> str:
    return "!!" + tag.removeprefix("tag:yaml.org,2002:") if tag.startswith("tag:yaml.org") \
        else tag


# libyaml composes ~15x faster than the pure-Python parser (most of `hpct validate`'s time
# on a valid file). Problems are always reported from the pure-Python parse, whose marks and
# messages are the reference: load_config re-reads a file that has any problem.
_FAST_LOADER: Any = getattr(yaml, "CSafeLoader", None)


def parse_yaml(text: str, file: str, *, fast: bool = False) -> Document:
    """Safe-load YAML, recording marks; duplicate keys and non-standard tags are errors.

    ``fast`` uses libyaml when present (for files expected to be valid; on any problem the
    text is parsed again by the pure-Python parser, which reports it)."""
    if fast and _FAST_LOADER is not None:
        try:
            return _parse(_FAST_LOADER, text, file)
        except ConfigError:
            pass
    return _parse(yaml.SafeLoader, text, file)


MAX_DEPTH = 100  # nesting of mappings and lists; real configs nest fewer than 10 deep


def _parse(loader_class: Any, text: str, file: str) -> Document:
    doc = Document(file=file, data=None)
    loader = None
    try:
        loader = loader_class(text)  # the reader refuses control characters here
        node = loader.get_single_node()
        if node is None:
            raise ConfigError([Problem(file, 1, 1, "", "the file is empty")])
        doc.data = _construct(loader, node, (), doc, set(), [0])
    except _NodeError as exc:
        path = ".".join(str(e) for e in exc.loc)
        raise ConfigError([Problem(file, *exc.mark, path, f"YAML: {exc.message}")]) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        what = exc.problem or str(exc)
        raise ConfigError([Problem(file, line, col, "", f"YAML: {what}")]) from None
    except yaml.reader.ReaderError as exc:
        line = text[:exc.position].count("\n") + 1
        col = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        char = exc.character
        code = ord(char) if isinstance(char, str) else int(char)
        what = f"control character U+{code:04X} is not allowed (YAML is printable text)"
        raise ConfigError([Problem(file, line, col, "", f"YAML: {what}")]) from None
    except yaml.YAMLError as exc:
        what = " ".join(str(exc).split())
        raise ConfigError([Problem(file, 1, 1, "", f"YAML: {what}")]) from None
    except RecursionError:
        raise ConfigError([Problem(file, 1, 1, "", f"YAML: nested more than {MAX_DEPTH} "
                                   "levels deep")]) from None
    finally:
        if loader is not None:
            loader.dispose()
    return doc


def _construct(loader: yaml.SafeLoader, node: yaml.Node, loc: Loc, doc: Document,
               active: set[int], count: list[int]) -> Any:
    """Build plain data from ``node``; ``active`` holds the nodes being built (alias cycles),
    ``count`` the number of values built so far (alias bombs)."""
    doc.marks[loc] = (node.start_mark.line + 1, node.start_mark.column + 1)
    count[0] += 1
    if count[0] > MAX_NODES:
        raise _NodeError(loc, node, f"more than {MAX_NODES} values (aliases expand too far)")
    if len(loc) > MAX_DEPTH:
        raise _NodeError(loc[:MAX_DEPTH], node, f"nested more than {MAX_DEPTH} levels deep")
    if isinstance(node, yaml.MappingNode | yaml.SequenceNode):
        if id(node) in active:
            raise _NodeError(loc, node, "an alias refers to a node that contains it")
        expected = "map" if isinstance(node, yaml.MappingNode) else "seq"
        if node.tag != f"tag:yaml.org,2002:{expected}":
            raise _NodeError(loc, node, f"tag not allowed: {_tag(node.tag)}")
        active.add(id(node))
        try:
            if isinstance(node, yaml.SequenceNode):
                return [_construct(loader, item, (*loc, i), doc, active, count)
                        for i, item in enumerate(node.value)]
            return _construct_mapping(loader, node, loc, doc, active, count)
        finally:
            active.discard(id(node))
    try:
        return loader.construct_object(node, deep=True)
    except yaml.constructor.ConstructorError:
        raise _NodeError(loc, node, f"tag not allowed: {_tag(node.tag)}") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise _NodeError(loc, node, f"unreadable value: {str(exc).split(':')[0]}") from None


def _construct_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode, loc: Loc,
                       doc: Document, active: set[int], count: list[int]) -> dict[str, Any]:
    own = {id(k) for k, _ in node.value}  # written here, not merged in by `<<: *alias`
    loader.flatten_mapping(node)
    out: dict[str, Any] = {}
    explicit: set[str] = set()
    for key_node, value_node in node.value:
        if not isinstance(key_node, yaml.ScalarNode):
            raise _NodeError(loc, key_node, "mapping keys must be plain scalars")
        try:
            key = loader.construct_object(key_node, deep=True)
        except yaml.constructor.ConstructorError:
            raise _NodeError(loc, key_node, f"tag not allowed: {_tag(key_node.tag)}") from None
        if not isinstance(key, str | int | float | bool):
            raise _NodeError(loc, key_node, "mapping keys must be plain scalars")
        key = str(key) if not isinstance(key, str) else key
        if key in explicit:
            raise _NodeError((*loc, key), key_node, f"duplicate key {key!r}")
        if id(key_node) in own:
            explicit.add(key)
        doc.key_marks[(*loc, key)] = (
            key_node.start_mark.line + 1,
            key_node.start_mark.column + 1,
        )
        out[key] = _construct(loader, value_node, (*loc, key), doc, active, count)
    return out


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


def _is_type_mismatch(kind: str) -> bool:
    return kind.endswith(("_type", "_parsing"))


def problems_from_validation(exc: ValidationError, doc: Document,
                             root: type[BaseModel] = ExperimentConfig) -> list[Problem]:
    """One problem per place, placed by ``doc``; ``root``: the model validated."""
    errors = [(_data_loc(tuple(e["loc"]), e["type"] in ("missing", "extra_forbidden")), e)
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


def non_finite(data: Any, loc: Loc = ()) -> list[tuple[Loc, float]]:
    """Every NaN or infinite number in plain data, with where it is."""
    if isinstance(data, float):
        return [] if math.isfinite(data) else [(loc, data)]
    if isinstance(data, dict):
        return [hit for k, v in data.items() for hit in non_finite(v, (*loc, k))]
    if isinstance(data, list):
        return [hit for i, v in enumerate(data) for hit in non_finite(v, (*loc, i))]
    return []


def read_text(path: str | Path) -> str:
    """A config file's text (ConfigError if it cannot be read or is not UTF-8)."""
    file = str(path)
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError([Problem(file, 1, 1, "", f"cannot read: {exc.strerror}")]) from None
    except UnicodeDecodeError as exc:
        line = exc.object[:exc.start].count(b"\n") + 1
        raise ConfigError([Problem(file, line, 1, "", "not UTF-8 text")]) from None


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
        raise ConfigError([doc.problem(i.loc, i.message) for i in exc.issues]) from None
    return model, resolved, doc


__all__ = ["ConfigError", "Document", "Issue", "inherited", "load_checked", "load_config",
           "non_finite", "parse_yaml", "read_document", "read_text"]
