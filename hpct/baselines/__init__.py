"""Conventional controllers on the same plants, for ``hpct compare TOPIC``.

Each module here exposes ``TITLE``, ``compare(quick: bool = False, step=None) ->
list[dict]`` (one row per controller; every number from a real run; ``step()`` called
after each run) and ``runs(quick) -> int`` (how many runs that makes; at most, when the module sets
``RUNS_AT_MOST``).
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable, Sequence
from types import ModuleType
from typing import TypeVar

from hpct.viz import cell

Step = Callable[[], None]  # called after each run of a comparison
T = TypeVar("T")


def stepped(value: T, step: Step | None) -> T:
    """``value``, once ``step`` (if any) has been told a run is done."""
    if step is not None:
        step()
    return value


def available() -> list[str]:
    return sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))


def load_topic(topic: str) -> ModuleType:
    return importlib.import_module(f"{__name__}.{topic}")


def markdown_table(rows: Sequence[dict[str, object]]) -> str:
    """Rows (same keys) as a markdown table, as the docs show them."""
    keys = list(rows[0]) if rows else []
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(cell(r[k]) for k in keys) + " |" for r in rows]
    return "\n".join(lines)
