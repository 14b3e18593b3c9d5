"""Named linkage generators: ``linkage: {pattern: NAME, options: {...}}``.

A generator receives the upper and lower controllers (name and perception weights) and
the pattern's options, and returns the (n_upper, n_lower) matrix. Generators are plain
numpy; they must not import physics engines.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from hpct.suggest import did_you_mean


@dataclass(frozen=True)
class ControllerInfo:
    """What a pattern may know of a controller."""

    name: str
    perception: Mapping[str, float]


class PatternError(ValueError):
    """The pattern cannot be generated for these controllers or options."""


Generator = Callable[[list[ControllerInfo], list[ControllerInfo], dict[str, Any]], np.ndarray]

# name -> ("module:function", one-line summary); imported when first used
_PATTERNS: dict[str, tuple[str, str]] = {
    "legged": (
        "hpct.control.legged_pattern:legged",
        "six body controllers over yaw/pitch/knee rate controllers of N legs (1/0/-1)",
    ),
    "kinematic": (
        "hpct.control.kinematic_pattern:kinematic",
        "body controllers over the joint-rate controllers of any legged plant, from its "
        "kinematics at the standing pose (sign or normalised value)",
    ),
    "matching": (
        "hpct.control.patterns:matching",
        "1 where an upper and a lower controller perceive the same signal, else 0",
    ),
}


def matching(upper: list[ControllerInfo], lower: list[ControllerInfo],
             options: dict[str, Any]) -> np.ndarray:
    """Each upper controller sends its output to the lower controllers that perceive
    exactly its own signal (a gait's step targets to the foot controllers)."""
    if options:
        raise PatternError(f"matching pattern: takes no options, got {sorted(options)}")
    out = np.zeros((len(upper), len(lower)))
    for i, u in enumerate(upper):
        for j, lo in enumerate(lower):
            if len(u.perception) == 1 and dict(u.perception) == dict(lo.perception):
                out[i, j] = 1.0
    if not out.any():
        raise PatternError("matching pattern: no upper and lower controllers perceive the "
                           "same signal")
    return out


def names() -> dict[str, str]:
    """Pattern names and their summaries."""
    return {name: summary for name, (_, summary) in sorted(_PATTERNS.items())}


# patterns computed from the plant: called with the plant's interface as a fourth argument
_FROM_PLANT = {"kinematic"}


def generate(
    name: str, upper: list[ControllerInfo], lower: list[ControllerInfo], options: dict[str, Any],
    interface: Any = None,
) -> np.ndarray:
    if name not in _PATTERNS:
        raise PatternError(
            f"unknown linkage pattern {name!r}{did_you_mean(name, list(_PATTERNS))}"
        )
    module, _, attr = _PATTERNS[name][0].partition(":")
    fn: Generator = getattr(importlib.import_module(module), attr)
    if name in _FROM_PLANT:
        raw = fn(upper, lower, dict(options), interface)  # type: ignore[call-arg]
        matrix = np.asarray(raw, dtype=float)
    else:
        matrix = np.asarray(fn(upper, lower, dict(options)), dtype=float)
    if matrix.shape != (len(upper), len(lower)):
        raise PatternError(
            f"pattern {name!r} made a {matrix.shape} matrix, expected "
            f"({len(upper)}, {len(lower)})"
        )
    return matrix

