"""A dotted path into a run's metrics (``plant.mean_vx``, ``expectations.0.value``): the
one reader that summaries, episodes, pages and tune's objectives share."""

from __future__ import annotations

from typing import Any


def lookup(metrics: dict[str, Any], key: str) -> Any:
    """A dotted path into a metrics dict (list items by index); KeyError if absent."""
    cur: Any = metrics
    for part in key.split("."):
        if isinstance(cur, dict) and part in cur:
            cur = cur[part]
        elif (isinstance(cur, list) and part.lstrip("-").isdigit()
              and -len(cur) <= int(part) < len(cur)):
            cur = cur[int(part)]
        else:
            raise KeyError(key)
    return cur
