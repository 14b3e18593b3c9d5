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


MAX_LINES = 8  # per panel; larger levels show their first controllers


def plot_rollout(rollout: Any, path: str | Path, title: str = "") -> None:
    """One panel per level: each controller's perception (solid) and reference (dashed)."""
    plt = _pyplot()
    levels = rollout.levels
    fig, axes = plt.subplots(len(levels), 1, figsize=(9, 2.4 * len(levels) + 0.6),
                             sharex=True, squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (level, names) in zip(axes[:, 0], levels, strict=True):
        for j, name in enumerate(names[:MAX_LINES]):
            i = rollout.index(name)
            color = colors[j % len(colors)]
            ax.plot(rollout.time, rollout.perception[:, i], color=color, lw=1.3, label=name)
            ax.plot(rollout.time, rollout.reference[:, i], color=color, lw=1.0, ls="--")
        more = f" (first {MAX_LINES} of {len(names)})" if len(names) > MAX_LINES else ""
        ax.set_title(f"level {level}{more}: perception (solid), reference (dashed)",
                     fontsize=9, loc="left")
        ax.legend(fontsize=7, loc="upper right", ncol=min(4, len(names)))
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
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
    fig.savefig(path, dpi=110)
    plt.close(fig)
