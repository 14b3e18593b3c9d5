"""Advice on a valid config: things that run but are probably not what was meant.

Today one check: two rows of a static linkage that are linearly dependent (of the upper
level's controllers: a sequence's channels close no loop). The paper's
condition for controlling every upper perception at once is that no two rows of the
linkage act on the same combination of lower controllers; with dependent rows the
upper controllers fight over one direction and some other direction is not controlled.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from hpct.config.errors import Problem

if TYPE_CHECKING:
    from hpct.config.semantic import Resolved


def dependent_linkage_rows(resolved: Resolved) -> list[tuple[int, tuple[str, ...]]]:
    """(level index, names of the rows) for every dependent set of rows of a static linkage
    (rows evaluated from the plant and gait-switched linkages are left out, and so are a
    sequence's channels: they output a state's values and close no loop to fight over)."""
    from hpct.control.linkage import dependent_rows

    found: list[tuple[int, tuple[str, ...]]] = []
    for index, level in enumerate(resolved.levels):
        if level.matrix is None or level.jacobian_rows or level.velocity_rows:
            continue
        if index >= 2 and resolved.levels[index - 2].gait is not None:
            continue  # switched per leg at run time
        upper = resolved.levels[index - 1]
        loops = upper.sequence.offset if upper.sequence is not None else len(upper.names)
        found += [(index, tuple(upper.names[i] for i in rows))
                  for rows in dependent_rows(level.matrix[:loops])]
    return found


def warnings(path: str | Path, resolved: Resolved, overrides: list[str] | None = None) -> list[str]:
    """One line per finding, ``FILE:LINE:COL: levels.NAME.linkage: warning: ...``."""
    found = dependent_linkage_rows(resolved)
    if not found:
        return []
    from hpct.config.loader import read_document

    doc = read_document(path, overrides)  # the reference parse: it knows every line
    lines = []
    for index, rows in found:
        level = resolved.levels[index]
        upper = resolved.levels[index - 1].name
        what = (f"rows {rows[0]} and {rows[1]} of the linkage ({upper} -> {level.name}) are "
                f"linearly dependent: they act on the same combination of the {level.name} "
                "level's controllers, so the two fight over one direction and the other "
                "goes uncontrolled") if len(rows) == 2 else (
                f"rows {', '.join(rows)} of the linkage ({upper} -> {level.name}) are "
                "linearly dependent: fewer directions are controlled than there are "
                f"{upper} controllers")
        problem: Problem = doc.problem((*level.loc, "linkage"), f"warning: {what}")
        lines.append(str(problem))
    return lines
