"""A config's hierarchy as text: levels, perceptions, gains, linkages, actuators.

What `hpct validate --show` prints, so a resolved config can be read against the paper's
diagrams (who perceives what, who sends what to whom, which actuator each loop drives).
"""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.table import Table

from hpct.config.semantic import ControllerSpec, Resolved

MAX_ROWS = 48  # larger linkages are summarised


def _perception(c: ControllerSpec) -> str:
    if len(c.perception) == 1 and next(iter(c.perception.values())) == 1.0:
        return next(iter(c.perception))
    return " ".join(f"{w:+g} {s}" for s, w in c.perception.items())


def gains_text(c: ControllerSpec, at_most: str = "<=") -> str:
    """``kp 20, ki 1, |out| <= 0.6``: a controller's non-zero gains and its output limits."""
    parts = [f"{k} {getattr(c, k):g}" for k in ("kp", "ki", "kd") if getattr(c, k)]
    if c.low == -c.high:
        if c.high < float("inf"):
            parts.append(f"|out| {at_most} {c.high:g}")
    else:
        parts.append(f"out in [{c.low:g}, {c.high:g}]")
    return ", ".join(parts)


def reference_text(resolved: Resolved, name: str) -> str:
    """A controller's own reference: its number, or the kind of signal (``steps``)."""
    ref = resolved.references.get(name)
    if ref is None:
        return ""
    if isinstance(ref, int | float):
        return f"{ref:g}"
    return type(ref).__name__.removesuffix("Ref").lower()


def show(resolved: Resolved, console: Console) -> None:
    """Print the resolved hierarchy, top level first."""
    iface = resolved.interface
    console.print(f"plant {resolved.spec.key}; physics_dt {resolved.physics_dt:g} s, "
                  f"control_dt {resolved.control_dt:g} s", markup=False)
    for index, level in enumerate(resolved.levels):
        if index > 0:
            _linkage(resolved, index, console)
        if level.gait is not None:
            g = level.gait
            cyc, step, rec = g.cycle, g.step, g.recovery
            console.print(f"level {level.name}: gait, period {cyc.period:g} s, duty "
                          f"{cyc.duty:g}, step height {step.step_height:g} m, reach "
                          f"{step.reach:g} m, lifts with >= {cyc.min_support} others down, "
                          f"from {cyc.start:g} s; phase offsets "
                          f"{', '.join(f'{o:g}' for o in cyc.offsets)}"
                          + ("; turned feet rotated about the footprint centre, heading lead"
                             if step.turn == "rotate" else "")
                          + ("; groups lift whole" if rec.recover else "")
                          + ("; regroups when a leg is lost" if rec.regroup else "")
                          + (f"; then rehomes {rec.rehome:g} of the way under the body"
                             if rec.rehome is not None else ""),
                          markup=False)
        table = Table("controller", "perceives", "gains", "reference", "output to",
                      title=f"level {level.name}" + (" (top)" if index == 0 else ""),
                      title_justify="left")
        for c in level.controllers:
            target = c.actuator or ""
            if c.drives:
                below = resolved.levels[index + 1].names
                target = "\n".join(
                    f"{d.gain:+g} x {below[d.controller]}.{d.param}" if d.param != "linkage"
                    else f"{d.gain:+g} x linkage entry {d.entry}" for d in c.drives)
            table.add_row(c.name, _perception(c), gains_text(c), reference_text(resolved, c.name),
                          target)
        console.print(table)
    driven = {c.actuator for c in resolved.levels[-1].controllers}
    idle = [a for a in iface.actuators if a not in driven]
    if idle:
        console.print(f"actuators not driven (held at zero): {', '.join(idle)}", markup=False)


def _linkage(resolved: Resolved, index: int, console: Console) -> None:
    upper, lower = resolved.levels[index - 1], resolved.levels[index]
    link = lower.linkage
    assert link is not None
    noise = f", noise {link.noise.model_dump(exclude_defaults=True)}" if link.noise else ""
    if link.kind == "jacobian" or lower.matrix is None:
        console.print(f"linkage {upper.name} -> {lower.name}: jacobian d(perception)/d(joint), "
                      f"every {link.update_every} tick(s), normalize {link.normalize}"
                      f"{', frozen' if link.frozen else ''}{noise}", markup=False)
        return
    title = f"linkage {upper.name} -> {lower.name} ({link.kind}{noise})"
    matrix: Any = lower.matrix
    names = upper.names
    # show the patterned rows; say where the others come from
    evaluated = [(lower.jacobian_rows, "the plant's jacobian"),
                 (lower.velocity_rows, "the joint rates that move the body at a unit rate "
                  f"over its feet (damping {link.velocity_damping:g} m)")]
    for rows, source in evaluated:
        if rows:
            console.print(f"{title}: rows of {', '.join(names[i] for i in rows[:3])}"
                          f"{' ...' if len(rows) > 3 else ''} ({len(rows)} in all) from "
                          f"{source} every {link.update_every} tick(s)", markup=False)
    keep = [i for i in range(len(names))
            if i not in lower.jacobian_rows and i not in lower.velocity_rows]
    matrix, names = matrix[keep], [names[i] for i in keep]
    if index >= 2 and resolved.levels[index - 2].gait is not None:
        console.print(f"{title}: switched per leg by the stance outputs of gait level "
                      f"{resolved.levels[index - 2].name!r} (support rows x stance, foot rows "
                      "x (1 - stance))", markup=False)
    if matrix.shape[1] > MAX_ROWS:
        console.print(f"{title}: {matrix.shape[0]} x {matrix.shape[1]}, "
                      f"{int((matrix != 0).sum())} non-zero entries", markup=False)
        return
    # one row per lower controller: its reference is this weighted sum of upper outputs
    table = Table(f"reference of {lower.name}", *names,
                  title=f"{title}: r = L.T o", title_justify="left")
    for name, column in zip(lower.names, matrix.T, strict=True):
        table.add_row(name, *(f"{w:g}" if w else "." for w in column))
    console.print(table)
