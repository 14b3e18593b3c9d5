"""Conventional controllers on the same plants, for ``hpct compare TOPIC``.

Each module here exposes ``TITLE`` and ``compare(quick: bool = False) -> list[dict]``
(one row per controller; every number from a real run).
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Sequence
from types import ModuleType

from hpct.viz import cell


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
