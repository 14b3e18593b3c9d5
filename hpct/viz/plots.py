"""Figures: perception and reference per controller grouped by level; root loci."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


PER_PANEL = 8  # levels with more controllers share one panel (joint-rate banks)
COLUMNS = 4


def _level_rows(names: Sequence[str], columns: int) -> int:
    return 1 if len(names) > PER_PANEL else -(-len(names) // columns)


def plot_rollout(rollout: Any, path: str | Path, title: str = "") -> None:
    """Perception (solid) and reference (dashed) per controller, one block per level.

    A level with up to eight controllers gets a panel per controller (its own units and
    scale); a larger bank, such as 3N joint-rate controllers, shares one panel.
    """
    plt = _pyplot()
    small = [len(names) for _, names in rollout.levels if len(names) <= PER_PANEL]
    columns = min(COLUMNS, max(small, default=1))
    rows = sum(_level_rows(names, columns) for _, names in rollout.levels)
    fig = plt.figure(figsize=(11, 1.9 * rows + 0.8))
    grid = fig.add_gridspec(rows, columns, hspace=0.9, wspace=0.35)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    row = 0
    first = None
    for level, names in rollout.levels:
        if len(names) > PER_PANEL:
            ax = fig.add_subplot(grid[row, :], sharex=first)
            for j, name in enumerate(names):
                i = rollout.index(name)
                color = colors[j % len(colors)]
                ax.plot(rollout.time, rollout.perception[:, i], color=color, lw=1.0)
                ax.plot(rollout.time, rollout.reference[:, i], color=color, lw=0.8, ls="--")
            ax.set_title(f"level {level}: {len(names)} controllers", fontsize=9, loc="left")
            ax.grid(alpha=0.3)
            first = first or ax
            row += 1
            continue
        for j, name in enumerate(names):
            ax = fig.add_subplot(grid[row + j // columns, j % columns], sharex=first)
            i = rollout.index(name)
            ax.plot(rollout.time, rollout.perception[:, i], lw=1.3, label="perception")
            ax.plot(rollout.time, rollout.reference[:, i], lw=1.0, ls="--", label="reference")
            ax.set_title(f"{level} / {name}", fontsize=9, loc="left")
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
            first = first or ax
        row += _level_rows(names, columns)
    if first is not None:
        first.legend(fontsize=7, loc="best")
    fig.supxlabel("time (s)", fontsize=9)
    if title:
        fig.suptitle(f"{title}: perception (solid) and reference (dashed)", fontsize=11)
    from hpct.atomic import atomic_path

    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=100, bbox_inches="tight")
    finally:
        plt.close(fig)


def plot_root_locus(loci: Sequence[Any], path: str | Path, parameter: str) -> None:
    """Eigenvalues in the complex plane as ``parameter`` varies (colour = value)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.5, 5))
    values = np.array([x.value for x in loci], dtype=float)
    for x in loci:
        z = np.array(x.eigenvalues)
        sc = ax.scatter(z.real, z.imag, c=np.full(z.size, x.value), cmap="viridis",
                        vmin=values.min(), vmax=values.max(), s=12)
    fig.colorbar(sc, ax=ax, label=parameter)
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel("real part (1/s)")
    ax.set_ylabel("imaginary part (1/s)")
    ax.set_title(f"root locus over {parameter}", fontsize=10)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    from hpct.atomic import atomic_path

    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=110)
    finally:
        plt.close(fig)
