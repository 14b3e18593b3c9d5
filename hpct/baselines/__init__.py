"""Conventional controllers on the same plants, for ``hpct compare TOPIC``.

Each module here exposes ``TITLE`` and ``compare(quick: bool = False) -> list[dict]``
(one row per controller; every number from a real run).
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType


def available() -> list[str]:
    return sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))


def load_topic(topic: str) -> ModuleType:
    return importlib.import_module(f"{__name__}.{topic}")
