"""The YAML reader of configs: safe YAML with the line and column of every value and key.

:func:`parse_yaml` gives a :class:`Document` (the data and where each value was written);
size, depth and alias limits refuse hostile text before it is built. Overrides
(:mod:`hpct.config.overrides`), bases (:mod:`hpct.config.extends`) and validation
(:mod:`hpct.config.loader`) all read through it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from hpct.config.errors import ConfigError, Loc, Problem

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

    def given_at(self, loc: Loc, also: tuple[Loc, ...]) -> Loc:
        """Of the places that make one problem (``loc`` and ``also``), one a ``--set``
        gave, else ``loc``: a name used twice is blamed on the override that repeats it."""
        return next((place for place in (loc, *also)
                     if any(place[:n] in self.overridden for n in range(len(place) + 1))), loc)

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
MAX_BYTES = 16 << 20  # a config file; shipped ones have a few kB
MAX_WRITTEN = 20_000  # values written out (before aliases); shipped configs have < 400
_NODE_EVENTS = (yaml.ScalarEvent, yaml.SequenceStartEvent, yaml.MappingStartEvent,
                yaml.AliasEvent)


def _count_nodes(text: str, file: str) -> None:
    """Refuse a text of more than MAX_WRITTEN values before it is composed (composing and
    placing the problems of a huge list takes long; the parser's events are counted, only
    up to the limit)."""
    loader = (_FAST_LOADER or yaml.SafeLoader)(text)
    try:
        count = 0
        while loader.check_event():
            event = loader.get_event()
            if isinstance(event, _NODE_EVENTS):
                count += 1
                if count > MAX_WRITTEN:
                    mark = event.start_mark
                    line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
                    raise ConfigError([Problem(
                        file, line, col, "",
                        f"YAML: more than {MAX_WRITTEN} values (a config has a few "
                        "hundred)")])
    except yaml.YAMLError:
        return  # the parse proper reports it, located
    finally:
        loader.dispose()


def _parse(loader_class: Any, text: str, file: str) -> Document:
    doc = Document(file=file, data=None)
    loader = None
    try:
        if len(text) > MAX_WRITTEN // 2:  # a shorter text cannot hold more values
            _count_nodes(text, file)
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
        with open(path, "rb") as fh:
            data = fh.read(MAX_BYTES + 1)
        if len(data) > MAX_BYTES:
            raise ConfigError([Problem(file, 1, 1, "", f"more than {MAX_BYTES:,} bytes: not "
                                       "a config file")])
        return data.decode("utf-8").replace("\r\n", "\n").replace("\r", "\n")  # as read_text
    except OSError as exc:
        raise ConfigError([Problem(file, 1, 1, "", f"cannot read: {exc.strerror}")]) from None
    except UnicodeDecodeError as exc:
        line = exc.object[:exc.start].count(b"\n") + 1
        raise ConfigError([Problem(file, line, 1, "", "not UTF-8 text")]) from None
