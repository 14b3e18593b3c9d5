"""The linkage between each pair of adjacent levels, checked against the resolved
controllers: matrices and their shapes, named patterns, and the Jacobian linkage.
"""

from __future__ import annotations

import fnmatch

import numpy as np

from hpct.backends.base import Interface
from hpct.config.errors import Issue, Loc
from hpct.config.models import ExperimentConfig, Linkage
from hpct.config.resolved import ControllerSpec, LevelSpec
from hpct.control.patterns import ControllerInfo, PatternError, generate
from hpct.suggest import did_you_mean


def _info(level: LevelSpec) -> list[ControllerInfo]:
    return [ControllerInfo(c.name, dict(c.perception)) for c in level.controllers]


def check_linkages(model: ExperimentConfig, levels: list[LevelSpec], interface: Interface,
                    issues: list[Issue]) -> None:
    if levels[0].linkage is not None:
        issues.append(Issue(("levels", 0, "linkage"), "the top level has no level above it: "
                            "remove `linkage` (its references come from `references:`)"))
    for li in range(1, len(levels)):
        upper, lower = levels[li - 1], levels[li]
        loc: Loc = ("levels", li, "linkage")
        link = lower.linkage
        if link is None:
            issues.append(Issue(("levels", li), f"level {lower.name!r} needs a `linkage` from "
                                f"level {upper.name!r}"))
            continue
        shape = (len(upper.controllers), len(lower.controllers))
        for option in ("jacobian_rows", "velocity_rows"):
            if getattr(link, option) is not None and link.kind != "pattern":
                issues.append(Issue((*loc, option), f"{option} goes with a pattern linkage"))
        if link.kind == "identity":
            if shape[0] != shape[1]:
                issues.append(Issue(loc, f"identity linkage needs equal counts; {upper.name!r} "
                                    f"has {shape[0]} controllers, {lower.name!r} has {shape[1]}"))
            else:
                lower.matrix = np.eye(shape[0])
        elif link.kind == "matrix":
            lower.matrix = _matrix(link, upper, lower, loc, issues)
        elif link.kind == "pattern":
            jrows = _jacobian_rows(link, upper, lower, interface, loc, issues)
            rows = jrows + _velocity_rows(link, upper, lower, interface, loc, issues)
            static = [i for i in range(shape[0]) if i not in rows]
            try:
                part = generate(link.pattern or "", [_info(upper)[i] for i in static],
                                _info(lower), link.options, interface)
                lower.matrix = np.zeros(shape)
                lower.matrix[static] = part
            except (PatternError, ImportError) as exc:
                issues.append(Issue((*loc, "pattern"), str(exc)))
        else:
            _check_jacobian(upper, lower, interface, loc, issues)
        if link.noise and link.noise.replace and link.noise.replace > shape[0] * shape[1]:
            issues.append(Issue((*loc, "noise", "replace"), f"cannot replace {link.noise.replace}"
                                f" entries of a {shape[0]}x{shape[1]} matrix"))


def _jacobian_rows(link: Linkage, upper: LevelSpec, lower: LevelSpec, interface: Interface,
                   loc: Loc, issues: list[Issue]) -> list[int]:
    """Rows of ``jacobian_rows`` (upper controllers whose perception matches the glob)."""
    if link.jacobian_rows is None:
        return []
    rows = [i for i, c in enumerate(upper.controllers)
            if all(fnmatch.fnmatchcase(sig, link.jacobian_rows) for sig in c.perception)]
    if not rows:
        issues.append(Issue((*loc, "jacobian_rows"), f"{link.jacobian_rows!r} matches no "
                            f"controller of level {upper.name!r}"))
    sub = LevelSpec(upper.name, [upper.controllers[i] for i in rows], None, None, upper.loc)
    _check_jacobian(sub, lower, interface, loc, issues)
    lower.jacobian_rows = rows
    return rows


def _velocity_rows(link: Linkage, upper: LevelSpec, lower: LevelSpec, interface: Interface,
                   loc: Loc, issues: list[Issue]) -> list[int]:
    """Rows of ``velocity_rows``: upper controllers perceiving one of the plant's body
    velocities (``interface.velocities``) and matching the glob (no jacobian row can:
    those perceive kinematic functions)."""
    glob = link.velocity_rows
    if glob is None:
        return []
    where = (*loc, "velocity_rows")
    if not interface.velocities:
        issues.append(Issue(where, "this plant cannot move its body through its joints "
                            "(velocity_rows needs a legged robot)"))
        return []
    rows, matched, wrong = [], False, []
    for i, c in enumerate(upper.controllers):
        if not all(fnmatch.fnmatchcase(sig, glob) for sig in c.perception):
            continue
        matched = True
        if len(c.perception) != 1 or next(iter(c.perception)) not in interface.velocities:
            wrong.append(repr(c.name))
        else:
            rows.append(i)
    if wrong:
        which = f"controller {wrong[0]}, which does" if len(wrong) == 1 else \
            f"controllers {', '.join(wrong)}, which do"
        issues.append(Issue(where, f"{glob!r} matches {which} not perceive one of "
                            + ", ".join(interface.velocities)))
    if not matched:
        issues.append(Issue(where, f"{glob!r} matches no controller of level {upper.name!r}"))
    if any(not c.perception or not _is_joint_rate(c, interface) for c in lower.controllers):
        issues.append(Issue(where, f"velocity_rows needs level {lower.name!r} to be joint-rate "
                            "controllers (each perceiving one of the plant's joint rates)"))
    lower.velocity_rows = rows
    return rows


def _is_joint_rate(c: ControllerSpec, interface: Interface) -> bool:
    return len(c.perception) == 1 and next(iter(c.perception)) in interface.joint_rates


def _matrix(link: Linkage, upper: LevelSpec, lower: LevelSpec, loc: Loc,
            issues: list[Issue]) -> np.ndarray | None:
    shape = (len(upper.controllers), len(lower.controllers))
    if isinstance(link.matrix, list):
        got = (len(link.matrix), len(link.matrix[0]) if link.matrix else 0)
        if got != shape:
            issues.append(Issue((*loc, "matrix"), f"matrix is {got[0]}x{got[1]} but must be "
                                f"{shape[0]}x{shape[1]} (rows: the {shape[0]} controllers of "
                                f"{upper.name!r}; columns: the {shape[1]} of {lower.name!r})"))
            return None
        return np.array(link.matrix, dtype=float)
    out = np.zeros(shape)
    up, lo = upper.names, lower.names
    for u, row in (link.matrix or {}).items():
        if u not in up:
            issues.append(Issue((*loc, "matrix", u), f"{u!r} is not a controller of level "
                                f"{upper.name!r}{did_you_mean(u, up)}"))
            continue
        for lname, w in row.items():
            if lname not in lo:
                issues.append(Issue((*loc, "matrix", u, lname), f"{lname!r} is not a controller "
                                    f"of level {lower.name!r}{did_you_mean(lname, lo)}"))
                continue
            out[up.index(u), lo.index(lname)] = w
    return out


def _check_jacobian(upper: LevelSpec, lower: LevelSpec, interface: Interface, loc: Loc,
                    issues: list[Issue]) -> None:
    kin = set(interface.kinematics)
    if not kin:
        issues.append(Issue(loc, "this plant provides no kinematic functions for a jacobian "
                            "linkage"))
        return
    for c in upper.controllers:
        bad = [s for s in c.perception if s not in kin]
        if bad:
            issues.append(Issue((*c.loc, "perceive"), f"jacobian linkage: {bad[0]!r} is not a "
                                "kinematic function (kinematics: "
                                f"{', '.join(interface.kinematics)})"))
    rates = set(interface.joint_rates)
    for c in lower.controllers:
        if len(c.perception) != 1 or next(iter(c.perception)) not in rates:
            issues.append(Issue((*c.loc, "perceive"), f"jacobian linkage: {c.name!r} must "
                                "perceive exactly one joint rate "
                                f"({', '.join(interface.joint_rates)})"))
