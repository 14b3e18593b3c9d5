"""How a run's result and a config show in a notebook (``_repr_html_``).

A result: its status, the claims table, the metrics (run, plant, controllers, the tables
of ``hpct run --report``) and a trace plot (perception and reference per controller). A
config: its hierarchy diagram (graphviz's ``dot``; without it, the text view of ``hpct
validate --show``).
"""

from __future__ import annotations

import base64
import html
import io
import tempfile
from pathlib import Path
from typing import Any

STYLE = ("<style>.hpct table{border-collapse:collapse;margin:4px 12px 8px 0}"
         ".hpct td,.hpct th{border:1px solid #ccc;padding:2px 6px;text-align:left}"
         ".hpct .fail td{color:#b00}.hpct .cols{display:flex;flex-wrap:wrap}</style>")


def result_html(result: Any, plot: bool = True) -> str:
    """A result as HTML: status, claims, metrics and (with ``plot``) the traces."""
    from hpct.viz.report import _claims, _metrics_tables

    m = result.metrics
    verdict = "all claims hold" if result.passed else "a claim failed" \
        if result.status == "ok" else f"{result.status}: {html.escape(str(result.reason))}"
    head = f"<h4>{html.escape(str(m.get('name')))}: {verdict}</h4>"
    image = ""
    if plot and len(result.rollout.time):
        image = f'<img alt="traces" src="data:image/png;base64,{trace_png(result)}">'
    return (f'<div class=hpct>{STYLE}{head}{_claims(m)}{_metrics_tables(m)}{image}</div>')


def trace_png(result: Any) -> str:
    """The run's perception and reference traces as a base64 PNG."""
    from hpct.viz.plots import plot_rollout

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "plot.png"
        plot_rollout(result.rollout, path, str(result.metrics.get("name", "")))
        return base64.b64encode(path.read_bytes()).decode()


def config_html(config: Any) -> str:
    """A config as HTML: its name, description and hierarchy diagram."""
    from hpct.config.build import resolve_in_code

    resolved = resolve_in_code(config)
    head = f"<h4>{html.escape(config.name)}</h4><p>{html.escape(config.description)}</p>"
    return f"<div class=hpct>{head}{hierarchy_html(resolved)}</div>"


def hierarchy_html(resolved: Any) -> str:
    """The diagram as inline SVG where ``dot`` is present, else the text view."""
    from hpct.viz.diagram import DiagramError, render

    try:
        svg = render(resolved, "svg").decode()
        return svg[svg.find("<svg"):]
    except DiagramError:
        from rich.console import Console

        from hpct.viz.hierarchy import show

        console = Console(record=True, width=100, file=io.StringIO())
        show(resolved, console)
        return f"<pre>{html.escape(console.export_text())}</pre>"
