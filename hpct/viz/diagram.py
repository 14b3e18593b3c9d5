"""A config's hierarchy drawn as a graph (graphviz ``dot``), like the paper's figures.

Top level at the top, one box per controller (name, perception, gains, reference), the
linkage as weighted arrows from each upper output to the lower references, or, when a
linkage has more than :data:`MAX_ARROWS` non-zero entries, as a heat-map table whose
cells carry the entries; ``drives:`` as dashed arrows, the actuators at the bottom.
:func:`dot_source` needs nothing installed; :func:`render` runs the system ``dot``.
"""

from __future__ import annotations

import contextlib
import html
import os
import shutil
import signal
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import IO

import numpy as np

from hpct.config.semantic import ControllerSpec, LevelSpec, Resolved
from hpct.viz.hierarchy import gains_text, reference_text

MAX_ARROWS = 20  # a linkage with more non-zero entries is drawn as a heat-map
FORMATS = {".svg": "svg", ".png": "png", ".pdf": "pdf"}  # rendered by dot
SOURCE_SUFFIXES = (".dot", ".gv")  # written as text, no dot needed
INSTALL_HINT = ("graphviz's `dot` program is not installed (Debian/Ubuntu: "
                "`apt-get install graphviz`; macOS: `brew install graphviz`)")


class DiagramError(RuntimeError):
    """``dot`` is missing or failed."""


def _esc(text: object) -> str:
    return html.escape(str(text), quote=True)


def _perception(c: ControllerSpec) -> str:
    items = list(c.perception.items())
    if len(items) == 1 and items[0][1] == 1.0:
        return items[0][0]
    parts = []
    for i, (s, w) in enumerate(items):
        sign = "-" if w < 0 else ("+" if i else "")
        mag = "" if abs(w) == 1.0 else f"{abs(w):g} "
        parts.append(f"{sign} {mag}{s}".strip() if i else f"{sign}{mag}{s}")
    return " ".join(parts)


def _box(resolved: Resolved, c: ControllerSpec, gait: bool) -> str:
    seen = f"perceives {_esc(_perception(c))}" if c.perception else "a sequence's output"
    rows = [f"<B>{_esc(c.name)}</B>", f'<FONT POINT-SIZE="9">{seen}</FONT>']
    gains = "" if gait else gains_text(c, at_most="≤")
    if gains:
        rows.append(f'<FONT POINT-SIZE="9">{_esc(gains)}</FONT>')
    ref = reference_text(resolved, c.name)
    if ref:
        rows.append(f'<FONT POINT-SIZE="9" COLOR="#1f4e99">reference: {_esc(ref)}</FONT>')
    return "<" + "<BR/>".join(rows) + ">"


def _color(w: float, top: float) -> str:
    """White for 0, blue for positive, red for negative, darker for larger |w|."""
    if w == 0 or top == 0:
        return "#ffffff"
    f = min(1.0, abs(w) / top)
    lo = (215, 230, 250) if w > 0 else (250, 218, 212)
    hi = (60, 110, 190) if w > 0 else (200, 60, 50)
    rgb = [round(a + (b - a) * f) for a, b in zip(lo, hi, strict=True)]
    return "#{:02x}{:02x}{:02x}".format(*rgb)


def _heatmap(node: str, upper: LevelSpec, lower: LevelSpec, matrix: np.ndarray,
             evaluated: dict[int, str], title: str) -> str:
    """An HTML-table node: one row per lower reference, one column per upper output (the
    rows ``evaluated`` from the plant marked with their letter)."""
    top = float(np.max(np.abs(matrix))) if matrix.size else 0.0
    cols = len(upper.controllers)
    head = ['<TR><TD BORDER="0"><I>r = Lᵀ o</I></TD>'
            + "".join(f'<TD PORT="u{i}" BGCOLOR="#eef3fb"><FONT POINT-SIZE="8">'
                      f'{_esc(c.name)}</FONT></TD>' for i, c in enumerate(upper.controllers))
            + "</TR>"]
    body = []
    for j, c in enumerate(lower.controllers):
        cells = [f'<TD ALIGN="RIGHT" BGCOLOR="#eef3fb"><FONT POINT-SIZE="8">{_esc(c.name)}'
                 '</FONT></TD>']
        for i in range(cols):
            if i in evaluated:
                cells.append(f'<TD PORT="e{i}_{j}" BGCOLOR="#e4e4e4">'
                             f'<FONT POINT-SIZE="8">{evaluated[i]}</FONT></TD>')
                continue
            w = float(matrix[i, j])
            ink = "#999999" if w == 0 else ("#ffffff" if abs(w) >= 0.6 * top else "#000000")
            cells.append(f'<TD PORT="e{i}_{j}" BGCOLOR="{_color(w, top)}">'
                         f'<FONT POINT-SIZE="9" COLOR="{ink}">{w:g}</FONT></TD>')
        body.append("<TR>" + "".join(cells) + "</TR>")
    table = ('<<TABLE BORDER="0" CELLBORDER="1" CELLSPACING="0" CELLPADDING="3">'
             + "".join(head + body)
             + f'<TR><TD COLSPAN="{cols + 1}" BORDER="0"><B>{_esc(title)}</B></TD></TR>'
             + "</TABLE>>")
    return f"  {node} [shape=plaintext, style=\"\", label={table}];"


def dot_source(resolved: Resolved) -> str:
    """The hierarchy as graphviz DOT text."""
    levels = resolved.levels
    ids = [[f"c{li}_{ci}" for ci in range(len(lv.controllers))] for li, lv in enumerate(levels)]
    lines = [
        "digraph hierarchy {",
        '  graph [rankdir=TB, compound=true, newrank=true, nodesep=0.2, ranksep=0.5, '
        'fontname="Helvetica", fontsize=11, '
        f'label=<<B>{_esc(resolved.model.name)}</B> ({_esc(resolved.spec.key)})>, '
        "labelloc=t];",
        '  node [shape=box, style="rounded,filled", fillcolor="#eef3fb", color="#4a6fa5", '
        'fontname="Helvetica", fontsize=10, margin="0.08,0.04"];',
        '  edge [fontname="Helvetica", fontsize=9, color="#4a4a4a", arrowsize=0.7];',
    ]
    heat: dict[int, str] = {}  # level index -> heat-map node of its linkage
    for li, lv in enumerate(levels):
        title = f"level {lv.name}" + (" (top)" if li == 0 else "")
        if lv.gait is not None:
            g = lv.gait
            title += (f": gait, period {g.cycle.period:g} s, duty {g.cycle.duty:g}, "
                      f"step height {g.step.step_height:g} m")
        lines += [f"  subgraph cluster_{li} {{",
                  f"    label=<{_esc(title)}>; labeljust=l; style=\"rounded,dashed\"; "
                  'color="#9aa7b8"; fontsize=10;',
                  "    rank=same;" if len(lv.controllers) > 1 else ""]
        fill = ', fillcolor="#f1ecf9"' if lv.gait is not None else ""
        for cid, c in zip(ids[li], lv.controllers, strict=True):
            lines.append(f"    {cid} [label={_box(resolved, c, lv.gait is not None)}{fill}];")
        lines.append("  }")
        if li == 0:
            continue
        lines += _linkage_lines(resolved, li, ids, heat)
    lines += _drive_lines(resolved, ids, heat)
    lines += _actuator_lines(resolved, ids[-1])
    lines.append("}")
    return "\n".join(line for line in lines if line) + "\n"


def _linkage_lines(resolved: Resolved, li: int, ids: list[list[str]],
                   heat: dict[int, str]) -> list[str]:
    upper, lower = resolved.levels[li - 1], resolved.levels[li]
    link = lower.linkage
    assert link is not None
    lines: list[str] = []
    first_lower = ids[li][len(ids[li]) // 2]
    if link.kind == "jacobian" or lower.matrix is None:
        node = f"jac{li}"
        frozen = ", frozen" if link.frozen else ""
        lines.append(f'  {node} [shape=note, fillcolor="#fff7e0", color="#b08a2e", '
                     f'label=<jacobian linkage<BR/><FONT POINT-SIZE="9">r = Jᵀ o, '
                     f"J = ∂perception/∂joint from the plant every {link.update_every} "
                     f"tick(s){frozen}</FONT>>];")
        for cid in ids[li - 1]:
            lines.append(f"  {cid} -> {node};")
        lines.append(f"  {node} -> {first_lower} [lhead=cluster_{li}];")
        return lines
    matrix = np.asarray(lower.matrix, dtype=float)
    rows = list(lower.jacobian_rows) + list(lower.velocity_rows)
    links = int(np.count_nonzero(np.delete(matrix, rows, axis=0))) if rows else \
        int(np.count_nonzero(matrix))
    switched = li >= 2 and resolved.levels[li - 2].gait is not None
    if links <= MAX_ARROWS and not rows and not switched:
        for i, j in zip(*np.nonzero(matrix), strict=True):
            w = float(matrix[i, j])
            style = ', color="#c0392b", fontcolor="#c0392b"' if w < 0 else ""
            lines.append(f'  {ids[li - 1][i]} -> {ids[li][j]} [label=" {w:g}"{style}];')
        return lines
    node = f"heat{li}"
    heat[li] = node
    title = f"linkage {upper.name} → {lower.name} ({link.kind}"
    title += ", noisy)" if link.noise is not None else ")"
    if lower.jacobian_rows:
        title += f"; J: rows from the plant's jacobian every {link.update_every} tick(s)"
    if lower.velocity_rows:
        title += ("; V: rows of the joint rates that move the body at a unit velocity over "
                  f"its feet, every {link.update_every} tick(s)")
    if switched:
        title += f"; switched per leg by the stance outputs of level {resolved.levels[li - 2].name}"
    evaluated = {**dict.fromkeys(lower.jacobian_rows, "J"),
                 **dict.fromkeys(lower.velocity_rows, "V")}
    lines.append(_heatmap(node, upper, lower, matrix, evaluated, title))
    for i, cid in enumerate(ids[li - 1]):
        lines.append(f"  {cid} -> {node}:u{i}:n;")
    lines.append(f"  {node} -> {first_lower} [lhead=cluster_{li}, penwidth=1.6, "
                 'label=" references"];')
    return lines


def _drive_lines(resolved: Resolved, ids: list[list[str]], heat: dict[int, str]) -> list[str]:
    lines = []
    style = 'style=dashed, color="#7d3c98", fontcolor="#7d3c98", constraint=false'
    for li, lv in enumerate(resolved.levels):
        for ci, c in enumerate(lv.controllers):
            for d in c.drives:
                label = f"{d.gain:+g} × "
                if d.param == "linkage":
                    u, low = d.entry
                    target_level = li + 2
                    label += "linkage entry"
                    if target_level in heat:
                        target = f"{heat[target_level]}:e{u}_{low}"
                    else:
                        target = ids[target_level][low]
                        label += f" from {resolved.levels[li + 1].controllers[u].name}"
                else:
                    target = ids[li + 1][d.controller]
                    label += d.param + (" (set)" if d.mode == "set" else "")
                lines.append(f'  {ids[li][ci]} -> {target} [{style}, label="{_esc(label)}"];')
    return lines


def _actuator_lines(resolved: Resolved, bottom: list[str]) -> list[str]:
    lines = ['  subgraph cluster_actuators {',
             '    label=<actuators>; labeljust=l; style="rounded,dashed"; color="#c8a27a"; '
             "fontsize=10; rank=same;"]
    edges = []
    spec_of = {c.actuator: i for i, c in enumerate(resolved.levels[-1].controllers)
               if c.actuator}
    for k, name in enumerate(resolved.interface.actuators):
        driven = name in spec_of
        fill = "#f7ebdc" if driven else "#f2f2f2"
        note = "" if driven else '<BR/><FONT POINT-SIZE="8">not driven (held at 0)</FONT>'
        if not driven and len(resolved.interface.actuators) > 12:
            continue  # a large plant's idle actuators would only crowd the picture
        lines.append(f'    a{k} [shape=box, style="filled", fillcolor="{fill}", '
                     f'color="#a0522d", label=<{_esc(name)}{note}>];')
        if driven:
            edges.append(f"  {bottom[spec_of[name]]} -> a{k};")
    lines.append("  }")
    return lines + edges


def dot_command() -> str:
    """The path of graphviz's ``dot`` (DiagramError with how to install it if absent)."""
    path = shutil.which("dot")
    if path is None:
        raise DiagramError(INSTALL_HINT)
    return path


DOT_TIMEOUT = 60.0  # seconds dot may take, from the start of finish()
DOT_OUTPUT_LIMIT = 256 << 20  # bytes dot may write


@dataclass
class DotJob:
    """A ``dot`` started by :func:`start`: it reads its input from a file and writes to
    files (no pipe to block on), in its own process group (killed whole on a timeout)."""

    proc: subprocess.Popen[bytes]
    out: IO[bytes]
    err: IO[bytes]


def _limit_output() -> None:  # in the child, before exec: dot's files stay bounded
    import resource

    hard = resource.getrlimit(resource.RLIMIT_FSIZE)[1]  # a lower one hpct runs under
    limit = DOT_OUTPUT_LIMIT if hard == resource.RLIM_INFINITY else min(hard, DOT_OUTPUT_LIMIT)
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))


def start(source: str, fmt: str = "svg") -> DotJob:
    """Start ``dot`` on ``source`` in the background (collect with :func:`finish`)."""
    command = dot_command()
    with tempfile.TemporaryFile() as src:
        src.write(source.encode())
        src.seek(0)
        out, err = tempfile.TemporaryFile(), tempfile.TemporaryFile()  # noqa: SIM115
        proc = subprocess.Popen([command, f"-T{fmt}"], stdin=src, stdout=out, stderr=err,
                                start_new_session=True, preexec_fn=_limit_output)
    return DotJob(proc, out, err)


def _kill(proc: subprocess.Popen[bytes]) -> None:
    with contextlib.suppress(OSError):
        os.killpg(proc.pid, signal.SIGKILL)
    with contextlib.suppress(OSError):
        proc.kill()
    proc.wait()


def finish(job: DotJob, timeout: float | None = None) -> bytes:
    """The output of a :func:`start`-ed ``dot`` (DiagramError if it failed or took longer
    than ``timeout`` seconds, :data:`DOT_TIMEOUT` by default: it is killed then)."""
    limit = DOT_TIMEOUT if timeout is None else timeout
    try:
        code = job.proc.wait(limit)
    except subprocess.TimeoutExpired:
        _kill(job.proc)
        raise DiagramError(f"dot took longer than {limit:g} s and was stopped") from None
    except BaseException:
        _kill(job.proc)
        raise
    finally:
        with contextlib.suppress(OSError):  # a child it left behind
            os.killpg(job.proc.pid, signal.SIGKILL)
    with job.out, job.err:
        job.err.seek(0)
        problem = job.err.read(2000).decode(errors="replace").strip()
        if code != 0:
            raise DiagramError(f"dot failed ({code}): {' '.join(problem.split())}")
        job.out.seek(0)
        return job.out.read(DOT_OUTPUT_LIMIT)


def render(resolved: Resolved, fmt: str = "svg") -> bytes:
    """The diagram as SVG (or PNG, PDF) bytes."""
    return finish(start(dot_source(resolved), fmt))


def write(resolved: Resolved, path: str | Path) -> None:
    """Write the diagram; the format follows the suffix (.svg .png .pdf, or .dot/.gv)."""
    from hpct.atomic import write_bytes

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in SOURCE_SUFFIXES:
        data = dot_source(resolved).encode()
    elif suffix in FORMATS:
        data = render(resolved, FORMATS[suffix])
    else:
        raise ValueError(f"{path}: unknown diagram format {suffix or '(none)'!r}; use "
                         + ", ".join((*FORMATS, *SOURCE_SUFFIXES)))
    write_bytes(path, data)
