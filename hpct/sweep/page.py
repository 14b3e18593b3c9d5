"""A sweep's page (``hpct results STORE --report``): its summary table, a plot per metric,
the best and worst runs with the command that reproduces each, the failed runs; one
self-contained HTML file (see :mod:`hpct.html`)."""

from __future__ import annotations

import base64
from pathlib import Path
from typing import Any

import numpy as np

from hpct.console import cell
from hpct.html import esc, reproduce_command
from hpct.html import page as html_page
from hpct.sweep import summary
from hpct.sweep.axes import format_value


def sweep_page(store: Path, plan: dict[str, Any], rows: list[Any], metrics: list[str]) -> str:
    """A sweep's page: its summary table, a plot per metric, the best and worst runs."""
    import tempfile

    records = summary.summarise(plan, rows, metrics)
    paths = [a["path"] for a in plan["axes"]]
    head = "".join(f"<th>{esc(summary.label(plan, p))}</th>" for p in paths)
    head += "<th>ok</th>" + "".join(f"<th>{esc(m)}</th>" for m in metrics)
    body_rows = []
    for rec in records:
        cells = "".join(f"<td>{esc(format_value(rec['point'][p]))}</td>"
                        for p in paths)
        bad = " class=fail" if rec["failed"] else ""
        cells += f"<td{bad}>{rec['ok']}/{rec['runs']}</td>"
        cells += "".join(f"<td>{esc(rec['stats'][m].render())}</td>" for m in metrics)
        body_rows.append(f"<tr>{cells}</tr>")
    table = f"<table class=grid id=summary><tr>{head}</tr>{''.join(body_rows)}</table>"
    plots = []
    with tempfile.TemporaryDirectory() as tmp:
        for m in metrics:
            if not paths or not any(r["stats"][m].n for r in records):
                continue
            target = Path(tmp) / "plot.png"
            try:
                what = summary.plot(plan, records, m, target)
            except Exception as exc:  # a metric that cannot be drawn is said, not fatal
                plots.append(f"<p class=note>{esc(m)}: not drawn ({esc(exc)})</p>")
                continue
            data = base64.b64encode(target.read_bytes()).decode()
            plots.append(f'<figure><img alt="{esc(m)}" src="data:image/png;base64,{data}">'
                         f"<figcaption>{esc(what)}</figcaption></figure>")
    from hpct.sweep.episodes import episodes_html

    episodes = episodes_html(records[0].get("episodes") if len(records) == 1 else None)
    extremes = _extremes(plan, rows, metrics[0]) if metrics else ""
    failures = "".join(f"<li>{esc(_point(plan, point))} seed {seed}: {esc(why)}</li>"
                       for point, seed, why in summary.failures(plan, rows))
    body = f"""
<header><h1>sweep {esc(plan.get("name", ""))}</h1>
<p class=meta>{esc(store)} · {len(records)} points × {len(plan.get("seeds", []))} seeds ·
{len(rows)} runs stored</p></header>
<section><h2>Summary (mean ± std over seeds)</h2>{table}</section>{episodes}
<section><h2>Metrics</h2>{"".join(plots) or "<p class=note>nothing to draw</p>"}</section>
<section><h2>Best and worst runs</h2>{extremes}</section>
<section><h2>Failed runs</h2>{f"<ul>{failures}</ul>" if failures else "<p>none</p>"}</section>
"""
    return html_page(f"sweep {plan.get('name', '')}: hpct report", body)


def _point(plan: dict[str, Any], point: dict[str, Any]) -> str:
    return ", ".join(f"{summary.label(plan, p)}={format_value(v)}" for p, v in point.items())


def _extremes(plan: dict[str, Any], rows: list[Any], metric: str) -> str:
    scored = []
    for r in rows:
        if r.status != "ok" or r.metrics is None:
            continue
        try:
            v = summary.lookup(r.metrics, metric)
        except KeyError:
            continue
        if isinstance(v, int | float) and not isinstance(v, bool) and np.isfinite(v):
            scored.append((float(v), r))
    if not scored:
        return f"<p class=note>no run has a number for {esc(metric)}</p>"
    scored.sort(key=lambda x: x[0])
    lower_better = any(w in metric for w in ("error", "drift", "tilt", "time", "fell"))
    best, worst = (scored[0], scored[-1]) if lower_better else (scored[-1], scored[0])
    out = [f"<p>by <code>{esc(metric)}</code> ({'lower' if lower_better else 'higher'} "
           "is better)</p><table class=grid><tr><th></th><th>point</th><th>seed</th>"
           f"<th>{esc(metric)}</th><th>claims</th><th>reproduce (with --report DIR to "
           "see it)</th></tr>"]
    for label, (v, r) in (("best", best), ("worst", worst)):
        claims = r.metrics.get("expectations") or []
        held = f"{sum(bool(e['passed']) for e in claims)}/{len(claims)}"
        sets = [*plan.get("set", []), *(f"{p}={format_value(x)}" for p, x in r.point.items())]
        command = reproduce_command(str(plan.get("config", "CONFIG")), sets, r.seed)
        out.append(f"<tr><th>{label}</th><td>{esc(_point(plan, r.point))}</td>"
                   f"<td>{r.seed}</td><td>{esc(cell(v, digits=4))}</td><td>{held}</td>"
                   f"<td><code>{esc(command)}</code></td></tr>")
    return "".join(out) + "</table>"
