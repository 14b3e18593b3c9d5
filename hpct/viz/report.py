"""One self-contained HTML page per run (``hpct run --report DIR``, ``hpct report DIR``);
a sweep's page is :mod:`hpct.sweep.page`, both in the shell of :mod:`hpct.html`.

Everything the page shows is inside the file: the diagram as inline SVG, the traces as
JSON drawn by a few lines of inline JavaScript (interactive: hover for values, click a
legend to hide a line), the video as a ``data:`` URI. Opening it needs no network.

A report folder holds what the page is made from, so ``hpct report DIR`` can make it again
and ``hpct plot DIR`` can draw from it: ``metrics.json``, ``trace.npz`` (the columns of
``--out``'s trace.csv, in numpy's format: a CSV would cost a sizeable part of a short
run), ``run.json`` (the
config's text, the overrides and the seed: the command that reproduces the run),
``diagram.svg`` and the video when there is one.
"""

from __future__ import annotations

import base64
import datetime as _dt
import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hpct.html import esc, reproduce_command
from hpct.html import page as html_page

if TYPE_CHECKING:
    from hpct.atomic import Staging

REPORT_FILES = ("report.html", "run.json", "metrics.json", "trace.npz", "diagram.svg")
VIDEO_NAMES = ("video.mp4", "video.gif")
OUT_FILES = ("trace.csv", "plot.png")  # what `run --out` writes beside metrics.json
MAX_POINTS = 1500  # per trace in the page (a stride over the ticks)
PER_PANEL = 8  # a level with more controllers shares one panel, as in plot.png


# ----------------------------------------------------------------------------- a run


@dataclass
class ReportSession:
    """What ``run --report`` prepares before the run (the folder, the diagram started in
    the background while the plant runs) and writes after it."""

    directory: Path
    resolved: Any
    config_text: str
    config_name: str
    overrides: list[str]
    seed: int
    video: Path | None
    diagram: Any = None  # the running dot process, or the reason there is no diagram
    started: float = field(default=0.0)
    staging: Staging | None = None  # where the files are written until they are all there
    shown: Path | None = None  # where the video ends up (run.json names it)

    @classmethod
    def prepare(cls, directory: Path, experiment: Any, config_text: str, overrides: list[str],
                *, video: Path | None, record: bool, error: Callable[[str], Exception],
                given: str, staging: Staging) -> ReportSession:
        """Check the folder (nothing is removed: ``staging`` puts this run's files in place
        once written) and start the diagram; a recorded video goes to ``staging``."""
        from hpct.atomic import check_outputs
        from hpct.viz import diagram as dg
        from hpct.viz.video import can_render, mp4_available

        problem = check_outputs(directory, (*REPORT_FILES, *VIDEO_NAMES, *OUT_FILES),
                                "report")
        if problem is not None:
            raise error(f"--report:1:1: {problem}")
        shown = video
        if video is None and record and can_render(experiment.resolved.spec):
            name = "video.mp4" if mp4_available() else "video.gif"
            video, shown = staging.path(name), staging.target(name)
        session = cls(directory, experiment.resolved, config_text, given,
                      list(overrides), experiment.seed, video, staging=staging, shown=shown)
        try:  # dot draws while the plant runs
            session.diagram = dg.start(dg.dot_source(experiment.resolved))
        except (dg.DiagramError, OSError) as exc:
            session.diagram = str(exc)
        return session

    def writers(self, result: Any) -> list[tuple[str, Callable[[Path], None]]]:
        """The folder's files and the page (last), each name with the function that writes
        it (the diagram is finished here)."""
        from hpct.atomic import json_default, write_bytes, write_text
        from hpct.viz import diagram as dg

        columns, info = result.rollout.columns(), self.run_info()
        metrics = json.dumps(result.metrics, indent=2, default=json_default) + "\n"
        files: list[tuple[str, Callable[[Path], None]]] = [
            ("metrics.json", lambda p: write_text(p, metrics)),
            ("trace.npz", lambda p: write_trace(p, columns)),
            ("run.json", lambda p: write_text(p, json.dumps(info, indent=2) + "\n"))]
        svg: str | None = None
        note = ""
        if isinstance(self.diagram, str):
            note = self.diagram
        elif self.diagram is not None:
            try:
                data = dg.finish(self.diagram)
                svg = data.decode()
                files.append(("diagram.svg", lambda p: write_bytes(p, data)))
            except dg.DiagramError as exc:
                note = str(exc)
        video = self.video if self.video is not None and self.video.exists() else None
        files.append(("report.html", lambda p: write_text(p, run_page(
            self.resolved, result.metrics, columns, info, svg, note, video))))
        return files

    def run_info(self) -> dict[str, Any]:
        return {"config": self.config_name, "config_text": self.config_text,
                "overrides": self.overrides, "seed": self.seed,
                "command": reproduce_command(self.config_name, self.overrides, self.seed),
                "video": None if self.shown is None else str(self.shown)}


def write_trace(path: Path, columns: dict[str, np.ndarray]) -> None:
    """The trace as numpy's .npz (names kept in order): the same columns as trace.csv,
    written in milliseconds where the CSV takes a sizeable part of a short run."""
    from hpct.atomic import atomic_path

    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        np.savez(fh, names=np.array(list(columns)),
                 data=np.column_stack([np.asarray(c, dtype=float) for c in columns.values()]))


def trace_file(directory: Path) -> Path:
    """The folder's trace: trace.npz (--report) or trace.csv (--out)."""
    from hpct.viz.folder import trace_path

    return trace_path(directory) or directory / "trace.csv"


def read_trace(path: Path) -> dict[str, np.ndarray]:
    """The columns by name of the trace in ``path``'s folder (see :mod:`hpct.viz.folder`:
    read by its fixed name, size-limited)."""
    from hpct.viz.folder import read_trace as read

    return read(path.parent)


def remake(directory: Path, config: Path | None = None, overrides: Sequence[str] = (),
           seed: int | None = None) -> Path:
    """``hpct report DIR``: the page again from a report or ``--out`` folder. Without a
    run.json (an ``--out`` folder) the config must be given. Only the folder's own files
    are read (:mod:`hpct.viz.folder`)."""
    from hpct.atomic import write_bytes, write_text
    from hpct.viz import diagram as dg
    from hpct.viz import folder

    if not directory.is_dir():
        raise FileNotFoundError(2, "not a folder", str(directory))
    metrics = folder.read_metrics(directory)
    if metrics is None:
        raise FileNotFoundError(2, "missing", str(directory / "metrics.json"))
    info_path = directory / "run.json"
    recorded = folder.read_run_info(directory) if config is None else None
    if config is not None:
        from hpct.packaged import resolve

        path = resolve(config)
        info: dict[str, Any] = {"config": str(config),
                                "config_text": path.read_text(encoding="utf-8"),
                                "overrides": list(overrides),
                                "seed": metrics.get("seed", 0) if seed is None else seed}
        info["command"] = reproduce_command(str(config), info["overrides"], info["seed"])
    elif recorded is not None:
        info = recorded
    else:
        raise FileNotFoundError(f"{info_path} is missing (an --out folder): give the run's "
                                "config with --config (and its --set overrides)")
    resolved = folder.load_run_config(directory, info, given=config is not None)
    columns = folder.read_trace(directory)
    folder.check_fits(directory, resolved, metrics, columns,
                      "--config:1:1" if config is not None else f"{info_path}:1:1")
    svg, note = None, ""
    try:
        data = dg.render(resolved)
        write_bytes(directory / "diagram.svg", data)
        svg = data.decode()
    except (dg.DiagramError, OSError) as exc:
        note = str(exc)
    video = folder.find_video(directory)
    if not info_path.exists():
        write_text(info_path, json.dumps({**info, "video": None}, indent=2) + "\n")
    page = directory / "report.html"
    write_text(page, run_page(resolved, metrics, columns, info, svg, note, video))
    return page


def _traces(resolved: Any, columns: dict[str, np.ndarray]) -> dict[str, Any]:
    """The page's trace data: time and, per level, each controller's perception and
    reference (strided to at most MAX_POINTS), then the actuators."""
    t = np.asarray(columns["t"])
    stride = max(1, -(-t.size // MAX_POINTS))
    pick = slice(None, None, stride)

    def series(values: np.ndarray) -> list[float | None]:
        v = np.asarray(values)[pick]
        return [None if not np.isfinite(x) else round(float(x), 5) for x in v]

    levels = []
    for level in resolved.levels:
        ctrls = []
        for c in level.controllers:
            if f"{c.name}.perception" not in columns or f"{c.name}.reference" not in columns:
                continue
            ctrls.append({"name": c.name,
                          "perception": series(columns[f"{c.name}.perception"]),
                          "reference": series(columns[f"{c.name}.reference"])})
        levels.append({"name": level.name, "controllers": ctrls})
    actuators = [{"name": a, "command": series(columns[a])}
                 for a in resolved.interface.actuators if a in columns]
    return {"t": [round(float(x), 5) for x in t[pick]], "levels": levels,
            "actuators": actuators, "per_panel": PER_PANEL}


def _video_tag(video: Path | None) -> str:
    if video is None:
        return "<p class=note>No video: the plant cannot render, or the run was made " \
               "with --no-report-video.</p>"
    from hpct.viz.folder import VIDEO_LIMIT, FolderError, read_bytes

    try:
        raw = read_bytes(video, VIDEO_LIMIT)
    except FolderError as exc:
        return f"<p class=note>No video: {esc(exc)}</p>"
    if raw is None:
        return "<p class=note>No video: the file is gone.</p>"
    data = base64.b64encode(raw).decode()
    if video.suffix.lower() == ".gif":
        return (f'<img id="video" class="video" alt="video of the run" '
                f'src="data:image/gif;base64,{data}">')
    return (f'<video id="video" class="video" controls muted loop playsinline preload="auto" '
            f'src="data:video/mp4;base64,{data}"></video>')


def _fmt(value: Any) -> str:
    from hpct.viz import cell

    if isinstance(value, bool):
        return str(value).lower()
    return cell(value, digits=4)


def _metrics_tables(metrics: dict[str, Any]) -> str:
    top = [("status", metrics.get("status")), ("sim time (s)", metrics.get("sim_time")),
           ("physics steps", metrics.get("steps")), ("wall time (s)", metrics.get("wall_time")),
           ("seed", metrics.get("seed"))]
    if metrics.get("reason"):
        top.append(("reason", metrics["reason"]))
    rows = "".join(f"<tr><th>{esc(k)}</th><td>{esc(_fmt(v))}</td></tr>" for k, v in top)
    plant = "".join(f"<tr><th>{esc(k)}</th><td>{esc(_fmt(v))}</td></tr>"
                    for k, v in (metrics.get("plant") or {}).items()
                    if not isinstance(v, list | dict))
    ctrl_rows = "".join(
        f"<tr><th>{esc(name)}</th>" + "".join(
            f"<td>{esc(_fmt(c.get(k)))}</td>"
            for k in ("rms_error", "max_abs_error", "final_error", "settling_time"))
        + "</tr>" for name, c in (metrics.get("controllers") or {}).items())
    return (f'<div class=cols><table class=kv><caption>run</caption>{rows}</table>'
            f'<table class=kv><caption>plant</caption>{plant}</table></div>'
            '<table class=grid id=controllers><caption>controllers</caption><tr><th>controller'
            '</th><th>rms error</th><th>max |error|</th><th>final error</th><th>settling (s)'
            f'</th></tr>{ctrl_rows}</table>')


def _claims(metrics: dict[str, Any]) -> str:
    items = metrics.get("expectations") or []
    if not items:
        return "<p class=note>The config makes no claims (no <code>expect:</code>).</p>"
    passed = sum(bool(e["passed"]) for e in items)
    end = f"not evaluated: the run ends at {round(float(metrics.get('sim_time') or 0), 3)} s"

    def row(e: dict[str, Any]) -> str:
        if e.get("evaluated") is False:  # its window lies after the run's end
            return (f'<tr class="claim na"><td class=mark>n/a</td><td>{esc(e["claim"])}'
                    f'</td><td>{esc(end)}</td></tr>')
        return (f'<tr class="claim {"pass" if e["passed"] else "fail"}"><td class=mark>'
                f'{"pass" if e["passed"] else "FAIL"}</td><td>{esc(e["claim"])}</td>'
                f'<td>{esc(_fmt(e.get("value")))}</td></tr>')

    rows = "".join(row(e) for e in items)
    return (f'<p><b>{passed} of {len(items)}</b> claims hold.</p><table class=grid id=claims>'
            f'<tr><th></th><th>claim</th><th>value</th></tr>{rows}</table>')


def run_page(resolved: Any, metrics: dict[str, Any], columns: dict[str, np.ndarray],
             info: dict[str, Any], svg: str | None, note: str, video: Path | None) -> str:
    """The run's page as one HTML string."""
    from hpct import __version__

    model = resolved.model
    description = " ".join(str(model.description or "").split())
    if svg is not None:
        start = svg.find("<svg")
        diagram = ('<p class=note><button type=button id=zoom>actual size</button> '
                   'the diagram fits the page; the button shows it at full size (scroll '
                   f'to move around)</p><div id=diagram class="diagram fit">{svg[start:]}'
                   '</div>')
    else:
        diagram = f'<p id=diagram class=note>No diagram: {esc(note)}</p>'
    from hpct.experiment import FINISHED

    status = metrics.get("status", "?")
    finished = status in FINISHED  # the duration, or the plant's episode, ran out
    passed = finished and all(e["passed"] for e in metrics.get("expectations") or [])
    verdict = ('<span class="badge pass">passed</span>' if passed
               else f'<span class="badge fail">{esc("failed" if finished else status)}'
               '</span>')
    data = json.dumps(_traces(resolved, columns), separators=(",", ":")).replace("</", "<\\/")
    when = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    body = f"""
<header><h1>{esc(model.name)} {verdict}</h1>
<p class=desc>{esc(description)}</p>
<p class=meta>plant {esc(resolved.spec.key)} · {len(resolved.levels)} levels ·
{sum(len(lv.controllers) for lv in resolved.levels)} controllers · control every
{resolved.control_dt:g} s · seed {esc(metrics.get("seed"))}</p></header>
<section><h2>Reproduce</h2><pre id=command>{esc(info.get("command", ""))}</pre></section>
<section><h2>Claims</h2>{_claims(metrics)}</section>
<section><h2>Hierarchy</h2>{diagram}</section>
<section><h2>Video</h2>{_video_tag(video)}</section>
<section><h2>Traces</h2><p class=note>Perception (solid) and reference (dashed) of each
controller; hover for values, click a legend entry to hide it.</p><div id=traces></div>
</section>
<section><h2>Metrics</h2>{_metrics_tables(metrics)}</section>
<section><h2>Config</h2><details><summary>{esc(info.get("config", ""))}</summary>
<pre>{esc(info.get("config_text", ""))}</pre></details></section>
<footer>hpct {esc(__version__)} · made {when}</footer>
<script type="application/json" id=trace-data>{data}</script>
"""
    return html_page(f"{model.name}: hpct report", body, PLOT_JS)


PLOT_JS = r"""
(function () {
  "use strict";
  var zoom = document.getElementById("zoom"), fig = document.getElementById("diagram");
  if (zoom && fig) {
    zoom.addEventListener("click", function () {
      var fit = fig.classList.toggle("fit");
      zoom.textContent = fit ? "actual size" : "fit to page";
    });
  }
  var holder = document.getElementById("traces");
  var src = document.getElementById("trace-data");
  if (!holder || !src) { return; }
  var D = JSON.parse(src.textContent);
  var NS = "http://www.w3.org/2000/svg";
  var COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
  function el(name, attrs, parent) {
    var e = document.createElementNS(NS, name);
    for (var k in attrs) { e.setAttribute(k, attrs[k]); }
    if (parent) { parent.appendChild(e); }
    return e;
  }
  function fmt(v) {
    if (v === null || v === undefined) { return "-"; }
    var a = Math.abs(v);
    return (a !== 0 && (a < 1e-3 || a >= 1e4)) ? v.toExponential(2)
      : String(parseFloat(v.toPrecision(4)));
  }
  function ticks(lo, hi, n) {
    var span = hi - lo, step = Math.pow(10, Math.floor(Math.log10(span / n)));
    var err = n / span * step;
    if (err <= 0.15) { step *= 10; } else if (err <= 0.35) { step *= 5; }
    else if (err <= 0.75) { step *= 2; }
    var out = [];
    for (var v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) {
      out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    }
    return out;
  }
  function panel(title, lines, wide) {
    var W = wide ? 1100 : 360, H = wide ? 230 : 170, L = 52, R = 10, T = 22, B = 24;
    var box = document.createElement("div");
    box.className = "panel";
    holder.appendChild(box);
    var svg = el("svg", {width: W, height: H, viewBox: "0 0 " + W + " " + H,
                         role: "img", "aria-label": title}, box);
    var lo = Infinity, hi = -Infinity, t = D.t;
    lines.forEach(function (ln) {
      ln.data.forEach(function (v) {
        if (v !== null) { if (v < lo) { lo = v; } if (v > hi) { hi = v; } }
      });
    });
    if (!isFinite(lo)) { lo = -1; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
    var pad = 0.06 * (hi - lo); lo -= pad; hi += pad;
    var t0 = t[0], t1 = t[t.length - 1] > t0 ? t[t.length - 1] : t0 + 1;
    function X(v) { return L + (v - t0) / (t1 - t0) * (W - L - R); }
    function Y(v) { return T + (hi - v) / (hi - lo) * (H - T - B); }
    el("text", {x: L, y: 14, "font-size": 12, "font-weight": 600}, svg).textContent = title;
    ticks(lo, hi, 4).forEach(function (v) {
      el("line", {x1: L, x2: W - R, y1: Y(v), y2: Y(v), stroke: "#e8ecf0"}, svg);
      el("text", {x: L - 4, y: Y(v) + 4, "font-size": 10, "text-anchor": "end",
                  fill: "#555"}, svg).textContent = fmt(v);
    });
    ticks(t0, t1, wide ? 10 : 5).forEach(function (v) {
      el("line", {x1: X(v), x2: X(v), y1: T, y2: H - B, stroke: "#f0f2f5"}, svg);
      el("text", {x: X(v), y: H - B + 13, "font-size": 10, "text-anchor": "middle",
                  fill: "#555"}, svg).textContent = v.toFixed(t1 - t0 < 5 ? 1 : 0);
    });
    var paths = lines.map(function (ln) {
      var d = "", pen = false;
      for (var i = 0; i < t.length; i++) {
        var v = ln.data[i];
        if (v === null) { pen = false; continue; }
        d += (pen ? "L" : "M") + X(t[i]).toFixed(1) + "," + Y(v).toFixed(1);
        pen = true;
      }
      return el("path", {d: d, fill: "none", stroke: ln.color, "stroke-width": ln.width,
                         "stroke-dasharray": ln.dash ? "5,3" : "none"}, svg);
    });
    var cursor = el("line", {y1: T, y2: H - B, stroke: "#888", visibility: "hidden"}, svg);
    var readout = el("text", {"class": "readout", x: W - R, y: 14, "font-size": 11,
                              "text-anchor": "end",
                              fill: "#333"}, svg);
    var hit = el("rect", {x: L, y: T, width: W - L - R, height: H - T - B,
                          fill: "transparent"}, svg);
    hit.addEventListener("mousemove", function (ev) {
      var r = svg.getBoundingClientRect();
      var px = (ev.clientX - r.left) * W / r.width;
      var tv = t0 + (px - L) / (W - L - R) * (t1 - t0);
      var i = 0, a = 0, b = t.length - 1;
      while (b - a > 1) { i = (a + b) >> 1; if (t[i] < tv) { a = i; } else { b = i; } }
      i = (tv - t[a] < t[b] - tv) ? a : b;
      cursor.setAttribute("x1", X(t[i])); cursor.setAttribute("x2", X(t[i]));
      cursor.setAttribute("visibility", "visible");
      readout.textContent = "t " + t[i].toFixed(2) + " s  " + lines.slice(0, 4).map(
        function (ln) { return ln.label + " " + fmt(ln.data[i]); }).join("  ");
    });
    hit.addEventListener("mouseleave", function () {
      cursor.setAttribute("visibility", "hidden"); readout.textContent = "";
    });
    var legend = document.createElement("div");
    legend.className = "legend";
    lines.forEach(function (ln, k) {
      if (ln.nolegend) { return; }
      var s = document.createElement("span");
      s.style.color = ln.color;
      s.textContent = (ln.dash ? "- - " : "— ") + ln.label;
      s.addEventListener("click", function () {
        var off = s.classList.toggle("off");
        paths[k].setAttribute("visibility", off ? "hidden" : "visible");
      });
      legend.appendChild(s);
    });
    box.appendChild(legend);
  }
  D.levels.forEach(function (lv) {
    var head = document.createElement("div");
    head.className = "lvl";
    head.textContent = "level " + lv.name;
    holder.appendChild(head);
    if (lv.controllers.length > D.per_panel) {
      var lines = [];
      lv.controllers.forEach(function (c, j) {
        var col = COLORS[j % COLORS.length];
        lines.push({label: c.name, data: c.perception, color: col, width: 1.1});
        lines.push({label: c.name + " ref", data: c.reference, color: col, width: 0.8,
                    dash: true, nolegend: true});
      });
      panel(lv.controllers.length + " controllers", lines, true);
      return;
    }
    lv.controllers.forEach(function (c) {
      panel(c.name, [
        {label: "perception", data: c.perception, color: COLORS[0], width: 1.5},
        {label: "reference", data: c.reference, color: COLORS[1], width: 1.2, dash: true}
      ], false);
    });
  });
  if (D.actuators.length) {
    var head = document.createElement("div");
    head.className = "lvl";
    head.textContent = "actuators";
    holder.appendChild(head);
    panel("commands", D.actuators.map(function (a, j) {
      return {label: a.name, data: a.command, color: COLORS[j % COLORS.length], width: 1.1};
    }), true);
  }
})();
"""
