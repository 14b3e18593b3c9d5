"""Configs that extend configs: ``extends: NAME_OR_PATH`` at the top of a file.

The base (a path relative to the file, or a packaged config's name: ``quadruped``,
``hpct:quadruped``) is read first, recursively; the file's keys are merged over it:
mappings key by key, lists whose items all carry a ``name`` item by item (in the base's
order; a new name follows the child's item before it, or goes last), any other value
replaced whole. ``remove: [PATH, ...]`` (``--set`` paths: dots, list items by name or
index) deletes inherited keys or list items before the merge.

Every value keeps the file and position that wrote it, so a problem with an inherited
value is reported in the base's file (with the files that extend it), one with an
overridden value in the child's.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from contextvars import ContextVar
from pathlib import Path
from typing import Any

from hpct.config.errors import ConfigError, Loc, Problem
from hpct.config.yaml_doc import MAX_NODES, Document, inherited, parse_yaml, read_text

MAX_EXTENDS = 16  # bases in one chain; shipped configs use one
KEYS = ("extends", "remove")  # read here, never seen by the schema
Chain = tuple[tuple[str, Path], ...]  # (file as shown, real path), the loaded file first
# set while a config from a file someone sent is loaded (a run folder's run.json): a base
# is then found among the packaged configs by its name only, never as a path it names
_PACKAGED_ONLY: ContextVar[str | None] = ContextVar("packaged_bases_only", default=None)


@contextlib.contextmanager
def packaged_bases_only(why: str) -> Iterator[None]:
    """Within the block a base must be a packaged config (``a1.yaml``, ``hpct:a1``); any
    other is refused, ``why`` saying what to do instead."""
    token = _PACKAGED_ONLY.set(why)
    try:
        yield
    finally:
        _PACKAGED_ONLY.reset(token)


def extend(doc: Document, *, fast: bool = False, chain: Chain = ()) -> Document:
    """``doc`` merged over its base (itself if it has no ``extends``)."""
    data = doc.data
    if "extends" not in data:
        if "remove" in data:
            raise _error(doc, ("remove",), "only with extends (it deletes keys "
                         "inherited from the base)", key=True)
        return doc
    chain = (*chain, (doc.file, Path(doc.file).resolve()))
    base_file = _find(doc, data["extends"], chain)
    base = _read_base(base_file, chain, fast)
    removed = _removed(base, doc, data.get("remove"))
    out = _Merge(base, doc, removed).run()
    if len(out.marks) > MAX_NODES:
        raise _error(doc, ("extends",), f"the merged config has more than {MAX_NODES} values")
    return out


def dump_yaml(data: Any) -> str:
    """Config data as the shipped configs write it: a collection that fits on a short line
    in flow style (``{name: x, kp: 1.0}``), longer ones in block style, long text folded."""
    import yaml

    def short(value: Any) -> bool:
        text = yaml.safe_dump(value, default_flow_style=True, width=10**6).strip()
        return len(text) <= 86 and text.count("{") <= 2

    class Dumper(yaml.SafeDumper):
        def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
            super().increase_indent(flow, False)  # list items indented under their key

    def collection(dumper: yaml.SafeDumper, value: Any) -> yaml.Node:
        flow = _size(value) <= 16 and short(value)
        if isinstance(value, dict):
            return dumper.represent_mapping("tag:yaml.org,2002:map", value, flow_style=flow)
        return dumper.represent_sequence("tag:yaml.org,2002:seq", value, flow_style=flow)

    def text(dumper: yaml.SafeDumper, value: str) -> yaml.Node:
        style = ">" if len(value) > 72 and value.replace("\n", "").isprintable() else None
        return dumper.represent_scalar("tag:yaml.org,2002:str", value, style=style)

    Dumper.add_representer(dict, collection)
    Dumper.add_representer(list, collection)
    Dumper.add_representer(str, text)
    return str(yaml.dump(data, Dumper=Dumper, sort_keys=False, allow_unicode=True, width=96))


def _size(value: Any) -> int:
    """Values in ``value`` (itself included)."""
    if isinstance(value, dict):
        return 1 + sum(_size(v) for v in value.values())
    if isinstance(value, list):
        return 1 + sum(_size(v) for v in value)
    return 1


# ----------------------------------------------------------------- finding and reading bases


def _error(doc: Document, loc: Loc, message: str, *, key: bool = False) -> ConfigError:
    marks = doc.key_marks if key else doc.marks
    line, col = marks.get(loc, (1, 1))
    return ConfigError([Problem(doc.file, line, col, ".".join(map(str, loc)), message)])


def _find(doc: Document, target: Any, chain: Chain) -> str:
    """The base's file as shown in messages; cycles, depth and missing files refused."""
    from hpct import packaged

    if not isinstance(target, str) or not target.strip():
        raise _error(doc, ("extends",), "a config's name or a path (relative to "
                     f"this file) is expected, got {target!r}")
    found: str | None = None
    only = _PACKAGED_ONLY.get()
    if only is not None:
        named = None if "/" in target or os.sep in target else \
            packaged.find(target.removeprefix(packaged.PREFIX))
        if named is None:
            what = repr(target) if len(target) < 60 else repr(target[:57]) + "..."
            raise _error(doc, ("extends",), f"the base {what} is not a packaged config; "
                         f"{only}")
        return str(named)
    try:
        if not target.startswith(packaged.PREFIX):
            local = os.path.normpath(os.path.join(os.path.dirname(doc.file), target))
            found = local if Path(local).is_file() else None
        if found is None and packaged.is_name(target):
            named = packaged.find(target.removeprefix(packaged.PREFIX))
            found = str(named) if named is not None else None
    except (OSError, ValueError):  # a name no file can have (a NUL, too long)
        found = None
    if found is None:
        from hpct.backends.registry import did_you_mean

        stem = Path(target.removeprefix(packaged.PREFIX)).name.removesuffix(".yaml")
        what = repr(target) if len(target) < 60 else repr(target[:57]) + "..."
        raise _error(doc, ("extends",), f"no file {what} next to this one and "
                     f"no packaged config of that name{did_you_mean(stem, packaged.names())}")
    real = Path(found).resolve()
    shown = [file for file, _ in chain]
    for n, (_, seen) in enumerate(chain):
        if seen == real:
            what = "this file extends itself" if n == len(chain) - 1 else \
                "extends cycle: " + " -> ".join([*shown[n:], shown[n]])
            raise _error(doc, ("extends",), what)
    if len(chain) > MAX_EXTENDS:
        raise _error(doc, ("extends",), f"more than {MAX_EXTENDS} bases in a chain")
    return found


def _read_base(file: str, chain: Chain, fast: bool) -> Document:
    try:
        doc = parse_yaml(read_text(file), file, fast=fast)
        if not isinstance(doc.data, dict):
            raise ConfigError([Problem(file, 1, 1, "", "the top level must be a mapping")])
        return extend(doc, fast=fast, chain=chain)
    except ConfigError as exc:
        note = inherited([f for f, _ in reversed(chain)])
        raise ConfigError([Problem(p.file, p.line, p.col, p.path, p.message + note)
                           if p.file == file else p for p in exc.problems]) from None


def _removed(base: Document, doc: Document, paths: Any) -> set[Loc]:
    """The base's locations that ``remove:`` names (each one must exist)."""
    if paths is None:
        return set()
    if not isinstance(paths, list) or not all(isinstance(p, str) and p for p in paths):
        raise _error(doc, ("remove",), "a list of dotted paths is expected "
                     "(as for --set: levels.body.controllers.pitch)")
    out: set[Loc] = set()
    for i, path in enumerate(paths):
        try:
            out.add(_existing(base.data, path))
        except KeyError as exc:
            raise _error(doc, ("remove", i), f"{exc.args[0]} in the base") from None
    return out


def _existing(data: Any, path: str) -> Loc:
    """Where a ``--set`` style path points in ``data`` (KeyError unless it is there)."""
    from hpct.backends.registry import did_you_mean
    from hpct.config.overrides import locate

    parent_loc, parent, key = locate(data, path.split("."))
    if isinstance(parent, dict) and key not in parent:
        under = ".".join(map(str, parent_loc)) or "the top level"
        raise KeyError(f"no key {key!r} under {under}"
                       f"{did_you_mean(str(key), [str(k) for k in parent])}")
    return (*parent_loc, key)


# ----------------------------------------------------------------- merging


def _named(items: list[Any]) -> bool:
    """A list merged item by item: every item a mapping with a name, the names unique."""
    names = [x.get("name") if isinstance(x, dict) else None for x in items]
    return bool(items) and all(isinstance(n, str) for n in names) and \
        len(set(names)) == len(names)


class _Merge:
    """The child's data over the base's, with every value's file and marks carried along."""

    def __init__(self, base: Document, child: Document, removed: set[Loc]) -> None:
        self.base, self.child, self.removed = base, child, removed
        self.out = Document(file=child.file, data=None,
                            bases={**base.bases, base.file: child.file})

    def run(self) -> Document:
        own = {k: v for k, v in self.child.data.items() if k not in KEYS}
        self.out.data = self.merge(self.base.data, (), own, (), ())
        return self.out

    def mark(self, src: Document, at: Loc, loc: Loc) -> None:
        if at in src.marks:
            self.out.marks[loc] = src.marks[at]
        if at in src.key_marks:
            self.out.key_marks[loc] = src.key_marks[at]
        file = src.files.get(at, src.file)
        if file != self.out.file:
            self.out.files[loc] = file

    def copy(self, src: Document, at: Loc, value: Any, loc: Loc) -> Any:
        """``value`` (at ``at`` in ``src``) placed at ``loc``, less what the child removed."""
        self.mark(src, at, loc)
        skip = self.removed if src is self.base else set()
        if isinstance(value, dict):
            return {k: self.copy(src, (*at, k), v, (*loc, k))
                    for k, v in value.items() if (*at, k) not in skip}
        if isinstance(value, list):
            out: list[Any] = []
            for i, v in enumerate(value):
                if (*at, i) not in skip:
                    out.append(self.copy(src, (*at, i), v, (*loc, len(out))))
            return out
        return value

    def merge(self, old: Any, at: Loc, new: Any, cat: Loc, loc: Loc) -> Any:
        """The base's ``old`` (at ``at`` there) and the child's ``new`` (at ``cat``) placed
        at ``loc``."""
        if isinstance(old, dict) and isinstance(new, dict):
            self.mark(self.child, cat, loc)
            out: dict[str, Any] = {}
            for k, v in old.items():
                if (*at, k) in self.removed:
                    continue
                out[k] = self.merge(v, (*at, k), new[k], (*cat, k), (*loc, k)) \
                    if k in new else self.copy(self.base, (*at, k), v, (*loc, k))
            for k, v in new.items():
                if k not in out:
                    out[k] = self.copy(self.child, (*cat, k), v, (*loc, k))
            return out
        if isinstance(old, list) and isinstance(new, list) and _named(new):
            return self.merge_list(old, at, new, cat, loc)
        return self.copy(self.child, cat, new, loc)

    def merge_list(self, old: list[Any], at: Loc, new: list[Any], cat: Loc,
                   loc: Loc) -> list[Any]:
        """The base's items in order, each merged with the child's item of its name; a new
        name follows the child's item before it (or goes last, if it leads the child's)."""
        self.mark(self.child, cat, loc)
        by_name: dict[str, int] = {}
        for i, item in enumerate(old):
            name = item.get("name") if isinstance(item, dict) else None
            if isinstance(name, str) and (*at, i) not in self.removed:
                by_name.setdefault(name, i)
        match = {j: by_name[x["name"]] for j, x in enumerate(new) if x["name"] in by_name}
        of_base = {i: j for j, i in match.items()}

        Pair = tuple[int | None, int | None]  # (base index, child index)

        def run(j: int) -> list[Pair]:
            """The child's new items from ``j`` up to its next matched one."""
            out: list[Pair] = []
            while j < len(new) and j not in match:
                out.append((None, j))
                j += 1
            return out

        order: list[Pair] = []
        for i in range(len(old)):
            if (*at, i) not in self.removed:
                order.append((i, of_base.get(i)))
                order += run(of_base[i] + 1) if i in of_base else []
        order += run(0)
        items: list[Any] = []
        for b, c in order:
            here = (*loc, len(items))
            if b is not None and c is not None:
                items.append(self.merge(old[b], (*at, b), new[c], (*cat, c), here))
            elif b is not None:
                items.append(self.copy(self.base, (*at, b), old[b], here))
            else:
                assert c is not None
                items.append(self.copy(self.child, (*cat, c), new[c], here))
        return items
