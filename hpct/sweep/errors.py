"""The one error type the sweep CLI turns into a one-line message and exit code 2."""

from __future__ import annotations


class SweepError(ValueError):
    """Bad sweep input: an axis, a sweep file, a store, a metric name."""
