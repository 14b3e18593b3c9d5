"""Sweep files: YAML read with located errors, and the entries :mod:`hpct.sweep.plan` (and
:mod:`hpct.tune.spec`, whose tune files are sweep files with more keys) take from them."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import yaml

from hpct.suggest import did_you_mean
from hpct.sweep.axes import Axis, format_value, parse_values
from hpct.sweep.errors import SweepError, from_problem, placed, whole_file

FILE_KEYS = ("name", "description", "config", "set", "axes", "samples", "seeds", "metrics",
             "analysis")


class SweepFile:
    """A sweep file's data and the place of each of its entries (for located errors)."""

    def __init__(self, doc: Any = None) -> None:
        self.doc = doc
        self.data: dict[str, Any] = doc.data if doc is not None else {}

    def error(self, message: str, *loc: str | int) -> SweepError:
        """``message`` placed at the entry ``loc`` (``FILE:LINE:COL: path: message``)."""
        return from_problem(self.doc.problem(loc, message))

    def place(self, *loc: str | int) -> str:
        """``FILE:LINE:COL`` of the entry ``loc``; empty without a file."""
        if self.doc is None:
            return ""
        p = self.doc.problem(loc, "")
        return f"{p.file}:{p.line}:{p.col}"


def read_sweep_file(path: str | Path) -> SweepFile:
    p = Path(path)
    if not p.is_file():
        raise SweepError("no such sweep file", whole_file(p))
    from hpct.config.errors import ConfigError
    from hpct.config.yaml_doc import parse_yaml, read_text

    try:  # the config reader's safe, located YAML (tags, aliases, duplicates, bombs)
        file = SweepFile(parse_yaml(read_text(p), str(p)))
    except ConfigError as exc:
        raise from_problem(exc.problems[0]) from None
    if not isinstance(file.doc.data, dict):
        raise SweepError("a sweep file is a mapping with config, axes, seeds, ...",
                         whole_file(p))
    for key in file.data:
        if key not in FILE_KEYS:
            hint = did_you_mean(str(key), FILE_KEYS)
            raise file.error(f"unknown key{hint}; known: {', '.join(FILE_KEYS)}", key)
    return file


def is_sweep_file(path: str | Path) -> bool:
    """A YAML mapping with neither ``levels`` nor ``plant`` is a sweep file, not a config
    (so a sweep file with a misspelled key, or broken YAML, is reported as one)."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except OSError:
        return False
    except (yaml.YAMLError, UnicodeDecodeError, RecursionError):
        return True
    return isinstance(data, dict) and "levels" not in data and "plant" not in data


def file_axis(path: str, spec: Any, file: SweepFile) -> Axis:
    """``PATH: values`` or ``PATH: {values: ..., label: NAME}``."""
    with placed(lambda: file.place("axes", path)):
        if isinstance(spec, dict):
            unknown = sorted(set(spec) - {"values", "label"})
            if unknown or "values" not in spec:
                raise SweepError(f"axis {path}: expected {{values: ..., label: NAME}}")
            axis = parse_values(path, spec["values"])
            return replace(axis, label=str(spec.get("label") or ""))
        return parse_values(path, spec)


def fixed_from_file(file: SweepFile) -> list[tuple[str, str]]:
    """The file's ``set`` entries, each with its place."""
    value = file.data.get("set")
    if value is None:
        return []
    if isinstance(value, dict):
        return [(f"{k}={format_value(v)}", file.place("set", k)) for k, v in value.items()]
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return [(v, file.place("set", i)) for i, v in enumerate(value)]
    raise file.error("`set` is a list of PATH=VALUE or a mapping PATH: VALUE", "set")


def seeds_from_file(file: SweepFile) -> int | list[int] | None:
    value = file.data.get("seeds")
    if value is None:
        return None
    if isinstance(value, bool):
        raise file.error("`seeds` is a count or a list of integers", "seeds")
    if isinstance(value, int):
        return value
    if isinstance(value, list) and value and all(
        isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in value
    ):
        if len(set(value)) != len(value):
            raise file.error("`seeds` has duplicates", "seeds")
        return value
    raise file.error("`seeds` is a count or a list of non-negative integers", "seeds")
