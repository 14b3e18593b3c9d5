"""Plots of a study (``hpct results STORE --plot history | importance``): what
:mod:`hpct.tune` found, drawn from the trials and importances given."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hpct.viz.plots import _pyplot


def plot_history(definition: dict[str, Any], trials: list[Any], target: Path) -> str:
    """Objective against trial (see :func:`history_figure`), written to ``target``."""
    plt = _pyplot()
    fig = history_figure(definition, trials)
    fig.savefig(target, dpi=110)
    plt.close(fig)
    feasible = sum(1 for t in trials if t.user_attrs.get("feasible"))
    return f"objective of {len(trials)} trials" + ("" if feasible else
                                                   " (none feasible: no value drawn)")


def history_figure(definition: dict[str, Any], trials: list[Any]) -> Any:
    """Feasible trials as dots, trials stopped because they could not win as rings (their
    value so far, a bound), infeasible ones as crosses at the axis edge, the best so far as
    a line. With no feasible trial there is no value to draw: the crosses stand on a row
    of their own, the value axis has no numbers."""
    plt = _pyplot()
    direction = definition["objective"]["direction"]
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    xs, ys, sx, sy, bx, by, ix = [], [], [], [], [], [], []
    best: float | None = None
    for t in trials:
        a = t.user_attrs
        v = a.get("value")
        if a.get("feasible") and a.get("complete") and v is not None:
            xs.append(t.number)
            ys.append(v)
            if best is None or (v < best if direction == "minimize" else v > best):
                best = v
        elif a.get("feasible") and v is not None:  # stopped: cannot beat the best
            sx.append(t.number)
            sy.append(v)
        else:
            ix.append(t.number)
        if best is not None:
            bx.append(t.number)
            by.append(best)
    obj = definition["objective"]
    label = f"{obj['aggregate']} of {obj['metric']}"
    if xs or sx:
        ax.plot(xs, ys, "o", ms=3.5, color="tab:blue", label="feasible trial")
    if sx:
        ax.plot(sx, sy, "o", ms=3.5, mfc="none", color="tab:gray",
                label="stopped: cannot beat the best (value so far)")
    if by:
        ax.step(bx, by, where="post", color="tab:green", label="best so far")
    if ix and (ys or sy):
        lo, hi = ax.get_ylim()
        edge = hi if direction == "minimize" else lo
        ax.plot(ix, [edge] * len(ix), "x", ms=4, color="tab:red",
                label="infeasible (at the edge: no value)")
    elif ix:  # nothing feasible: no value axis to place them on
        ax.plot(ix, [0.0] * len(ix), "x", ms=4, color="tab:red", label="infeasible")
        ax.set_yticks([])
        label = f"no feasible trial: no {label} to draw"
    ax.set_xlabel("trial")
    ax.set_ylabel(label, fontsize=8)
    ax.set_title(f"study {definition['name']} ({obj['direction']})")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_importance(name: str, importance: dict[str, float], n_feasible: int,
                    target: Path) -> str:
    """Bars of each parameter's importance (largest on top) over ``n_feasible`` trials."""
    plt = _pyplot()
    names = list(importance)[::-1]
    fig, ax = plt.subplots(figsize=(7.5, 0.5 + 0.45 * len(names)))
    ax.barh(names, [importance[n] for n in names], color="tab:blue")
    ax.set_xlabel("importance (PED-ANOVA, feasible trials)")
    ax.set_title(f"study {name}: {n_feasible} feasible trials")
    fig.tight_layout()
    fig.savefig(target, dpi=110)
    plt.close(fig)
    return ", ".join(f"{n} {importance[n]:.2f}" for n in list(importance))
