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


SIGNALS = ("perception", "reference", "output")
_STYLE = {"perception": ("-", 1.3, 1.0), "reference": ("--", 1.0, 0.8),
          "output": (":", 1.0, 0.8)}  # line style, width alone, width in a shared panel


def plot_rollout(rollout: Any, path: str | Path, title: str = "",
                 signals: Sequence[str] = ("perception", "reference")) -> None:
    """Perception (solid) and reference (dashed) per controller, one block per level
    (``signals`` may add the output, dotted).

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
                for sig in signals:
                    ls, _, lw = _STYLE[sig]
                    ax.plot(rollout.time, getattr(rollout, sig)[:, i], color=color, lw=lw,
                            ls=ls)
            ax.set_title(f"level {level}: {len(names)} controllers", fontsize=9, loc="left")
            ax.grid(alpha=0.3)
            first = first or ax
            row += 1
            continue
        for j, name in enumerate(names):
            ax = fig.add_subplot(grid[row + j // columns, j % columns], sharex=first)
            i = rollout.index(name)
            for sig in signals:
                ls, lw, _ = _STYLE[sig]
                ax.plot(rollout.time, getattr(rollout, sig)[:, i], lw=lw, ls=ls, label=sig,
                        color=colors[SIGNALS.index(sig)])
            ax.set_title(f"{level} / {name}", fontsize=9, loc="left")
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
            first = first or ax
        row += _level_rows(names, columns)
    if first is not None:
        first.legend(fontsize=7, loc="best")
    fig.supxlabel("time (s)", fontsize=9)
    if title:
        what = {"perception": "perception (solid)", "reference": "reference (dashed)",
                "output": "output (dotted)"}
        parts = [what[s] for s in signals]
        shown = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
        fig.suptitle(f"{title}: {shown}", fontsize=11)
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


def plot_folder(directory: Path, target: Path, names: Sequence[str] | None,
                signals: Sequence[str], span: tuple[float | None, float | None]) -> None:
    """``hpct plot``: the traces of a run folder again (chosen controllers or levels,
    signals, a time range). Levels come from run.json's config when the folder has one.
    Only the folder's own files are read (:mod:`hpct.viz.folder`); a problem is a
    :class:`~hpct.viz.folder.LocatedError` placed at the option or the file."""
    from hpct.rollout import Rollout
    from hpct.viz import folder

    cols = folder.read_trace(directory)
    trace = folder.trace_path(directory) or directory
    found = [c.removesuffix(".perception") for c in cols if c.endswith(".perception")]
    levels: list[tuple[str, list[str]]] = [("controllers", found)]
    info = folder.read_run_info(directory)
    metrics = folder.read_metrics(directory)
    if info is not None:
        resolved = folder.load_run_config(directory, info, given=False)
        folder.check_fits(directory, resolved, metrics, cols, f"{directory / 'run.json'}:1:1")
        levels = [(lv.name, [n for n in lv.names if n in found]) for lv in resolved.levels]
    if names:
        known = {n for _, ns in levels for n in ns} | {lv for lv, _ in levels}
        missing = [n for n in names if n not in known]
        if missing:
            raise folder.LocatedError(
                f"--controllers:1:1: unknown controller or level {', '.join(missing)}; "
                "known: " + ", ".join(n for _, ns in levels for n in ns))
        levels = [(lv, ns if lv in names else [n for n in ns if n in names])
                  for lv, ns in levels]
    levels = [(lv, ns) for lv, ns in levels if ns]
    if not levels:
        raise folder.FolderError(trace, "has no controller's perception to draw")
    t = cols["t"]
    keep = np.ones(t.size, dtype=bool)
    if span[0] is not None:
        keep &= t >= span[0]
    if span[1] is not None:
        keep &= t <= span[1]
    if not keep.any():
        option = "--from" if span[0] is not None else "--to"
        raise folder.LocatedError(f"{option}:1:1: no samples between {span[0]} and "
                                  f"{span[1]} s (the trace runs from {np.nanmin(t):g} to "
                                  f"{np.nanmax(t):g} s)")
    chosen = [n for _, ns in levels for n in ns]

    def block(kind: str) -> np.ndarray:
        missing = [n for n in chosen if f"{n}.{kind}" not in cols]
        if missing and kind in signals:
            raise folder.FolderError(trace, f"has no column {missing[0]}.{kind}")
        return np.column_stack([cols[f"{n}.{kind}"][keep] if f"{n}.{kind}" in cols
                                else np.full(int(keep.sum()), np.nan) for n in chosen])

    rollout = Rollout(t[keep], chosen, levels, block("perception"), block("reference"),
                      block("output"), [], np.zeros((int(keep.sum()), 0)))
    title = str((metrics or {}).get("name") or directory.name)
    plot_rollout(rollout, target, title=title, signals=signals)
