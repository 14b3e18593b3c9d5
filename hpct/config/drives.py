"""Drives: an upper controller's output routed to a parameter of a controller one level
down (one of :data:`hpct.control.drivable.DRIVABLE`) or to an entry of the linkage
under that level.
"""

from __future__ import annotations

from typing import Any

from hpct.config.errors import Issue, Loc
from hpct.config.models import ExperimentConfig
from hpct.config.resolved import Drive, LevelSpec
from hpct.control.drivable import DRIVABLE
from hpct.suggest import did_you_mean


def check_drives(model: ExperimentConfig, levels: list[LevelSpec], issues: list[Issue]) -> None:
    for li, level in enumerate(levels):
        raw_level = model.levels[li]
        if level.gait is not None:
            continue  # generated channels drive nothing themselves
        for c in level.controllers:
            index = int(c.loc[-1])
            raw: Any = raw_level.controllers[index] if c.loc[-3] != "sequence" \
                else raw_level.sequence.channels[index]  # type: ignore[union-attr]
            for di, d in enumerate(raw.drives):
                dloc: Loc = (*c.loc, "drives", di, "target")
                if li + 1 >= len(levels):
                    issues.append(Issue(dloc, "the bottom level has no level below to drive"))
                    continue
                below = levels[li + 1]
                drive = _drive_target(d.target, below, levels[li + 2] if li + 2 < len(levels)
                                      else None, dloc, issues)
                if drive is not None:
                    drive.gain, drive.mode = d.gain, d.mode
                    c.drives.append(drive)


def _drive_target(target: str, below: LevelSpec, under: LevelSpec | None, loc: Loc,
                  issues: list[Issue]) -> Drive | None:
    parts = target.split(".")
    if parts[0] == "linkage":
        if under is None or len(parts) != 3:
            issues.append(Issue(loc, "`linkage.UPPER.LOWER` names an entry of the linkage "
                                f"below level {below.name!r}" + ("" if under else
                                                                 " (there is none)")))
            return None
        link = under.linkage
        if link is None or link.kind == "jacobian":
            issues.append(Issue(loc, f"the linkage into {under.name!r} cannot be driven "
                                "(it is missing or a jacobian)"))
            return None
        if parts[1] not in below.names or parts[2] not in under.names:
            bad, pool = (parts[1], below.names) if parts[1] not in below.names else \
                (parts[2], under.names)
            issues.append(Issue(loc, f"no controller {bad!r}{did_you_mean(bad, pool)}"))
            return None
        return Drive(1.0, "add", "linkage",
                     entry=(below.names.index(parts[1]), under.names.index(parts[2])))
    if len(parts) != 2 or parts[1] not in DRIVABLE:
        issues.append(Issue(loc, f"target must be CONTROLLER.PARAM with PARAM one of "
                            f"{', '.join(DRIVABLE)}, or linkage.UPPER.LOWER"))
        return None
    if parts[0] not in below.names:
        issues.append(Issue(loc, f"{parts[0]!r} is not a controller of the level below "
                            f"({below.name!r}){did_you_mean(parts[0], below.names)}"))
        return None
    return Drive(1.0, "add", parts[1], controller=below.names.index(parts[0]))
