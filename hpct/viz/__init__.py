"""Plots, videos and text views of rollouts, hierarchies and root loci."""

from __future__ import annotations


def cell(value: object, digits: int = 3) -> str:
    """A value for a table: '-' when missing, floats to ``digits`` significant digits."""
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)
