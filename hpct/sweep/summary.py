"""Summaries of a stored sweep: per-point statistics over seeds, export, plots."""

from __future__ import annotations

import csv
import json
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hpct.sweep.axes import format_value
from hpct.sweep.errors import SweepError
from hpct.sweep.metric_path import lookup
from hpct.sweep.store import RunRow


@dataclass(frozen=True)
class Stat:
    """A metric over one point's finished runs: numbers give mean/std, others a tally."""

    n: int
    mean: float | None = None
    std: float | None = None
    text: str | None = None

    def render(self) -> str:
        if self.text is not None:
            return self.text
        if self.mean is None:
            return "—"
        if self.n > 1 and self.std is not None:
            return f"{_num(self.mean)} ± {_num(self.std)}"
        return _num(self.mean)


def _num(v: float) -> str:
    return f"{v:.4g}" if math.isfinite(v) else str(v)


def flatten(metrics: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested dicts to dotted keys; lists are kept whole (as JSON text on export)."""
    out: dict[str, Any] = {}
    for k, v in metrics.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def stat(values: list[Any]) -> Stat:
    """mean ± sample std of numbers (bools count as 0/1, None as missing), else a tally."""
    present = [v for v in values if v is not None]
    if not present:
        return Stat(0)
    if all(isinstance(v, int | float) for v in present):
        xs = [float(v) for v in present]
        mean = math.fsum(xs) / len(xs)
        if min(xs) == max(xs):  # exactly: no 1e-22 from rounding the mean
            mean, std = xs[0], 0.0
        else:
            std = math.sqrt(math.fsum((x - mean) ** 2 for x in xs) / (len(xs) - 1))
        missing = len(values) - len(present)
        if missing:
            return Stat(len(xs), mean, std, f"{Stat(len(xs), mean, std).render()} ({missing}×—)")
        return Stat(len(xs), mean, std)
    tally = Counter(v if isinstance(v, str) else json.dumps(v) for v in values)
    return Stat(len(values), text=", ".join(
        f"{k}" if c == 1 and len(tally) == 1 else f"{k}×{c}" for k, c in tally.items()))


def default_metrics(rows: list[RunRow]) -> list[str]:
    """An episode's return and whether its claims held, for a plant that reports a return
    (an env's); otherwise settling time and rms error of the first controller."""
    for r in rows:
        if r.status == "ok" and r.metrics and "return" in (r.metrics.get("plant") or {}):
            return ["plant.return", "passed"]
        if r.status == "ok" and r.metrics and r.metrics.get("controllers"):
            first = next(iter(r.metrics["controllers"]))
            return [f"controllers.{first}.settling_time", f"controllers.{first}.rms_error"]
    return []


def check_metrics(rows: list[RunRow], metrics: list[str]) -> None:
    """Every named metric must exist in at least one finished run (when any finished)."""
    done = [r.metrics for r in rows if r.status == "ok" and r.metrics]
    if not done:
        return
    for m in metrics:
        if m == "wall_time":
            continue
        for md in done:
            try:
                lookup(md, m)
                break
            except KeyError:
                continue
        else:
            keys = [k for k, v in flatten(done[0]).items()
                    if isinstance(v, int | float | bool) or v is None]
            raise SweepError(f"unknown metric {m!r}; e.g. {', '.join(keys[:12])}")


def _value(row: RunRow, key: str) -> Any:
    if key == "wall_time":
        return row.wall_time
    assert row.metrics is not None
    try:
        return lookup(row.metrics, key)
    except KeyError:
        return None


def summarise(plan: dict[str, Any], rows: list[RunRow], metrics: list[str]) -> list[dict[str, Any]]:
    """One record per point in plan order: the point, counts, and a Stat per metric."""
    by_id = {r.run_id: r for r in rows}
    per_point: dict[int, list[RunRow | None]] = {i: [] for i in range(len(plan["points"]))}
    for run_id, pi, _si, _seed in plan["runs"]:
        per_point[pi].append(by_id.get(run_id))
    records = []
    for pi, point in enumerate(plan["points"]):
        runs = per_point[pi]
        ok = [r for r in runs if r is not None and r.status == "ok"]
        failed = [r for r in runs if r is not None and r.status == "failed"]
        records.append({
            "point_index": pi,
            "point": point,
            "runs": len(runs),
            "ok": len(ok),
            "failed": len(failed),
            "missing": sum(r is None for r in runs),
            "reasons": sorted({r.error or r.run_status or "failed" for r in failed}),
            "stats": {m: stat([_value(r, m) for r in ok]) for m in metrics},
        })
    if not plan["axes"]:  # the config as it is over seeds: episodes
        from hpct.sweep.episodes import episodes

        records[0]["episodes"] = episodes(plan, rows)
    return records


def table_records(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The summary as plain values (what the tests compare between sweeps)."""
    out = []
    for rec in records:
        out.append({
            "point": rec["point"], "ok": rec["ok"], "failed": rec["failed"],
            "missing": rec["missing"],
            **{m: (s.n, s.mean, s.std, s.text) for m, s in rec["stats"].items()},
        })
    return out


def render(plan: dict[str, Any], records: list[dict[str, Any]], metrics: list[str]) -> Any:
    """A rich Table: axis values, runs ok/total, metric mean ± std over seeds; for a sweep
    of episodes (no axes), followed by :func:`render_episodes`."""
    from rich.console import Group

    table = _render_points(plan, records, metrics)
    found = records[0].get("episodes") if len(records) == 1 else None
    if found is None:
        return table
    from hpct.sweep.episodes import render_episodes

    return Group(table, render_episodes(found))


def _render_points(plan: dict[str, Any], records: list[dict[str, Any]],
                   metrics: list[str]) -> Any:
    from rich.table import Table

    seeds = len(plan["seeds"])
    table = Table(title=f"sweep {plan['name']}: {len(records)} points × {seeds} seed"
                  f"{'s' if seeds != 1 else ''}", title_justify="left")
    paths = [a["path"] for a in plan["axes"]]
    for p in paths:
        table.add_column(label(plan, p), justify="right")
    table.add_column("ok", justify="right", no_wrap=True)
    for m in metrics:
        table.add_column(m.removeprefix("controllers."), justify="right", overflow="fold")
    for rec in records:
        count = f"{rec['ok']}/{rec['runs']}"
        style = None
        if rec["failed"]:
            count += f" ({rec['failed']} failed)"
            style = "red"
        elif rec["missing"]:
            count += f" ({rec['missing']} missing)"
            style = "yellow"
        table.add_row(*(format_value(rec["point"][p]) for p in paths), count,
                      *(rec["stats"][m].render() for m in metrics), style=style)
    return table


def label(plan: dict[str, Any], path: str) -> str:
    """An axis's label from the sweep file, else its shortest distinguishing suffix."""
    paths = [a["path"] for a in plan["axes"]]
    for a in plan["axes"]:
        if a["path"] == path and a.get("label"):
            return str(a["label"])
    return _short(path, paths)


def _short(path: str, paths: list[str]) -> str:
    """The shortest dotted suffix of ``path`` that still tells it apart from the others."""
    parts = path.split(".")
    for n in range(1, len(parts) + 1):
        tail = ".".join(parts[-n:])
        if sum(p == tail or p.endswith("." + tail) for p in paths) == 1:
            return tail
    return path


def failures(plan: dict[str, Any], rows: list[RunRow]) -> list[tuple[dict[str, Any], int, str]]:
    """(point, seed, reason) of every failed run of this sweep."""
    by_id = {r.run_id: r for r in rows}
    out = []
    for run_id, pi, _si, seed in plan["runs"]:
        r = by_id.get(run_id)
        if r is not None and r.status == "failed":
            out.append((plan["points"][pi], seed, r.error or r.run_status or "failed"))
    return out


# --------------------------------------------------------------------------- export


def run_records(plan: dict[str, Any], rows: list[RunRow]) -> list[dict[str, Any]]:
    """One flat record per stored run of this sweep, in plan order."""
    by_id = {r.run_id: r for r in rows}
    paths = [a["path"] for a in plan["axes"]]
    out = []
    for run_id, pi, si, seed in plan["runs"]:
        r = by_id.get(run_id)
        if r is None:
            continue
        rec: dict[str, Any] = {"run_id": run_id, "point_index": pi, "seed_index": si}
        rec.update({p: plan["points"][pi][p] for p in paths})
        rec.update({"seed": seed, "status": r.status, "run_status": r.run_status,
                    "error": r.error, "wall_time": r.wall_time, "worker": r.worker,
                    "attempts": r.attempts})
        for k, v in flatten(r.metrics or {}).items():
            if k in ("status", "seed", "wall_time"):
                k = f"run.{k}"
            rec[k] = json.dumps(v) if isinstance(v, list | dict) else v
        out.append(rec)
    return out


def check_export(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in (".csv", ".parquet"):
        raise SweepError(f"--export: unknown format {path.suffix!r} (use .csv or .parquet)")
    return suffix


def export(plan: dict[str, Any], rows: list[RunRow], path: Path) -> int:
    """Write every run to ``.csv`` or ``.parquet``; returns the number of rows."""
    records = run_records(plan, rows)
    columns: list[str] = []
    for rec in records:
        columns.extend(k for k in rec if k not in columns)
    suffix = check_export(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".csv":
        with path.open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=columns)
            writer.writeheader()
            writer.writerows(records)
    elif suffix == ".parquet":
        try:
            import pandas as pd
        except ImportError:
            raise SweepError("parquet export needs pandas and pyarrow (the `data` extra)") from None
        frame = pd.DataFrame.from_records(records, columns=columns)
        for col in frame.columns:  # mixed object columns (e.g. None + str) as text
            if frame[col].dtype == object:
                frame[col] = frame[col].map(lambda v: None if v is None else str(v))
        try:
            frame.to_parquet(path, index=False)
        except ImportError:
            raise SweepError("parquet export needs pyarrow (the `data` extra)") from None
    else:
        raise SweepError(f"--export: unknown format {path.suffix!r} (use .csv or .parquet)")
    return len(records)


# --------------------------------------------------------------------------- plot


def plot_axes(plan: dict[str, Any], x: str | None, y: str | None) -> tuple[str, str | None]:
    """The axes a plot uses: the given ones, or the sweep's only one or two."""
    paths = [a["path"] for a in plan["axes"]]
    by_label = {a["label"]: a["path"] for a in plan["axes"] if a.get("label")}
    x, y = by_label.get(x or "", x), by_label.get(y or "", y)
    for p in (x, y):
        if p is not None and p not in paths:
            raise SweepError(f"{p!r} is not an axis of this sweep (axes: {', '.join(paths)})")
    if x is None:
        if y is not None:
            raise SweepError("--y needs --x")
        if len(paths) > 2:
            raise SweepError(f"the sweep has {len(paths)} axes: choose --x (and --y)")
        x = paths[0]
        if len(paths) == 2:
            y = paths[1]
    if y == x:
        raise SweepError("--x and --y must differ")
    return x, y


def plot(plan: dict[str, Any], records: list[dict[str, Any]], metric: str, out: Path,
         x: str | None = None, y: str | None = None) -> str:
    """Draw ``metric`` (mean over seeds) against one axis (line, ± std band) or two
    (heatmap). Returns a one-line description of what was drawn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = [a["path"] for a in plan["axes"]]
    x, y = plot_axes(plan, x, y)
    means = [r["stats"][metric].mean for r in records]
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    if y is None:
        what = _line(ax, plan, records, metric, x, [p for p in paths if p != x])
    else:
        what = _heat(ax, fig, plan, records, metric, x, y, means)
    ax.set_title(f"{plan['name']}: {metric}")
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return what


def _numeric(values: list[Any]) -> bool:
    return all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)


def _line(ax: Any, plan: dict[str, Any], records: list[dict[str, Any]], metric: str, x: str,
          others: list[str]) -> str:
    import numpy as np

    groups: dict[str, list[dict[str, Any]]] = {}
    for rec in records:
        name = ", ".join(f"{label(plan, p)}={format_value(rec['point'][p])}" for p in others)
        groups.setdefault(name, []).append(rec)
    xs_all = [rec["point"][x] for rec in records]
    categorical = not _numeric(xs_all)
    cats = list(dict.fromkeys(format_value(v) for v in xs_all))
    for name, recs in groups.items():
        recs = sorted(recs, key=lambda r: cats.index(format_value(r["point"][x]))
                      if categorical else r["point"][x])
        xs = np.array([cats.index(format_value(r["point"][x])) if categorical
                       else float(r["point"][x]) for r in recs])
        st = [r["stats"][metric] for r in recs]
        m = np.array([np.nan if s.mean is None else s.mean for s in st])
        sd = np.array([np.nan if s.std is None else s.std for s in st])
        line = ax.plot(xs, m, marker="o", ms=4, label=name or None)[0]
        if any(s.n > 1 for s in st):
            ax.fill_between(xs, m - sd, m + sd, color=line.get_color(), alpha=0.2, lw=0)
        first = name == next(iter(groups))
        bad = [xv for xv, r in zip(xs, recs, strict=True) if r["failed"] or r["ok"] == 0]
        if bad:
            kinds = {str(reason).split(" ")[0].split(":")[0]
                     for r in recs for reason in r["reasons"]}
            what = f"failed ({', '.join(sorted(kinds))})" if kinds else "failed"
            ax.plot(bad, [ax.get_ylim()[0]] * len(bad), "x", color="red", ms=8,
                    label=what if first else None)
        blank = [xv for xv, r, s in zip(xs, recs, st, strict=True)
                 if r["ok"] and s.mean is None]
        if blank:
            ax.plot(blank, [ax.get_ylim()[1]] * len(blank), "^", mfc="none", color="grey",
                    ms=8, label="no value (e.g. never settled)" if first else None)
    if categorical:
        ax.set_xticks(range(len(cats)), cats)
    ax.set_xlabel(_axis_title(plan, x))
    ax.set_ylabel(metric)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[1]:
        ax.legend(fontsize=8)
    what = f"line of {metric} over {label(plan, x)}"
    if categorical:
        return what
    minima = []
    for name, recs in groups.items():
        finite = [(r["point"][x], r["stats"][metric].mean) for r in recs
                  if r["stats"][metric].mean is not None
                  and math.isfinite(r["stats"][metric].mean)]
        if finite:
            bx, by = min(finite, key=lambda t: t[1])
            where = f"{name}: " if name else ""
            minima.append(f"{where}{by:.4g} at {label(plan, x)}={format_value(bx)}")
    return f"{what}; minimum {'; '.join(minima)}" if minima else what


def _axis_title(plan: dict[str, Any], path: str) -> str:
    name = label(plan, path)
    return path if name == path else f"{name}  ({path})"


def _heat(ax: Any, fig: Any, plan: dict[str, Any], records: list[dict[str, Any]],
          metric: str, x: str, y: str, means: list[float | None]) -> str:
    import numpy as np

    xv = list(dict.fromkeys(format_value(r["point"][x]) for r in records))
    yv = list(dict.fromkeys(format_value(r["point"][y]) for r in records))
    if _numeric([r["point"][x] for r in records]):
        xv.sort(key=float)
    if _numeric([r["point"][y] for r in records]):
        yv.sort(key=float)
    if len(xv) * len(yv) > 4 * len(records):  # scattered (random) points: no grid
        pts = [(float(r["point"][x]), float(r["point"][y]), m) for r, m in
               zip(records, means, strict=True) if m is not None and math.isfinite(m)]
        sc = ax.scatter([p[0] for p in pts], [p[1] for p in pts], c=[p[2] for p in pts],
                        cmap="viridis", s=30)
        ax.set_xlabel(_axis_title(plan, x))
        ax.set_ylabel(_axis_title(plan, y))
        fig.colorbar(sc, ax=ax, label=metric)
        return f"scatter of {metric} over {label(plan, x)} × {label(plan, y)}"
    grid = np.full((len(yv), len(xv)), np.nan)
    count = np.zeros_like(grid)
    acc = np.zeros_like(grid)
    for rec, m in zip(records, means, strict=True):
        if m is None or not math.isfinite(m):
            continue
        i, j = yv.index(format_value(rec["point"][y])), xv.index(format_value(rec["point"][x]))
        acc[i, j] += m
        count[i, j] += 1
    with np.errstate(invalid="ignore"):
        grid = np.where(count > 0, acc / np.maximum(count, 1), np.nan)
    cmap = matplotlib_cmap()
    im = ax.imshow(grid, origin="lower", aspect="auto", cmap=cmap, interpolation="nearest")
    ax.set_xticks(range(len(xv)), xv, rotation=45 if len(xv) > 8 else 0, fontsize=8)
    ax.set_yticks(range(len(yv)), yv, fontsize=8)
    ax.set_xlabel(_axis_title(plan, x))
    ax.set_ylabel(_axis_title(plan, y))
    fig.colorbar(im, ax=ax, label=metric)
    return (f"heatmap of {metric} over {label(plan, x)} × {label(plan, y)} "
            "(grey: no finished run)")


def matplotlib_cmap() -> Any:
    import matplotlib

    return matplotlib.colormaps["viridis"].with_extremes(bad="lightgrey")
