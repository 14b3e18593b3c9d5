"""Plots, videos and text views of rollouts, hierarchies and root loci."""

from __future__ import annotations

from hpct.console import cell

__all__ = ["cell"]
