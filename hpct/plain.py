"""Values as plain Python: what JSON, YAML and ``==`` see the same way everywhere.

Metrics, expectation values and parameter defaults reach files and comparisons as a mix
of numpy scalars, arrays, tuples and lists; :func:`plain` turns them into ``dict`` (string
keys), ``list``, ``float``/``int``/``bool``/``str``/``None``. Standard library only (numpy
values are recognised by their ``tolist``), so any module can import it.
"""

from __future__ import annotations

from typing import Any


def plain(obj: Any) -> Any:
    """``obj`` with mappings as dicts of str keys, sequences (list, tuple) as lists and numpy
    scalars and arrays as Python numbers and lists; anything else unchanged."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [plain(v) for v in obj]
    if hasattr(obj, "tolist"):
        return obj.tolist()
    return obj
