"""A generated straight-line tick (the general tick's fast path).

At the first tick of a hierarchy (after construction or ``reset``) :func:`compile_tick`
writes the whole tick out as Python source, with the gains and static linkages as
constants and the zero terms left out. What can change from tick to tick is computed as
the general tick computes it: a jacobian linkage is updated and read each tick, a gait's
role switch and driven linkage entries rewrite the linkage on a copy, and a level whose
bank is not a fixed :class:`ControllerBank` (a gait sequencer, parameters a level above
drives, a moving bias, a filtered perception) is called through its bank's
``update(r, y)`` or the hierarchy's driven update. Small levels
(see ``SCALAR_MAX``) become statements on Python floats, which avoids
numpy's per-call cost on 1-element arrays (a chain is a few float operations a level);
wider levels become the bank's numpy calls with its flags resolved, into preallocated
arrays. A level's rate blends (``rate_of``) are float statements in a small level (each
blend of one weighted signal) and the blend's own ``perceive`` otherwise. The tick writes
the perceptions, references and outputs in one buffer write.

The results are the general tick's, bit for bit: each float operation is the one
:meth:`ControllerBank.update` (or :meth:`RateBlend.perceive`) does, in its order; a
perception or reference that sums several products is the general tick's own matrix
product (BLAS may group a sum differently from a loop); only terms that are exactly zero
are skipped, so a non-finite value does not spread through a zero weight as it does
through a matrix product (a blend of time constant 0 is no blend).
``tests/test_fast_tick.py`` checks this against the general tick on random hierarchies.
The generated tick keeps the integral, filter and blend state itself, not in the banks'
arrays. This module writes the tick level by level; the statements come from
:mod:`hpct.control.fast_scalar` (floats) and :mod:`hpct.control.fast_vector` (numpy
calls, called banks), their names and literals from :mod:`hpct.control.fast_code`.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from hpct.control.bank import ControllerBank
from hpct.control.fast_code import Source, lit, single_rows, terms
from hpct.control.fast_scalar import blend_plan, scalar_blend, scalar_update
from hpct.control.fast_vector import opaque_update, vector_update
from hpct.control.linkage import StaticLinkage

if TYPE_CHECKING:
    from hpct.control.hierarchy import Hierarchy, Level

SCALAR_MAX = 16  # levels up to this many controllers are computed on Python floats,
# integrating or limited ones up to three times as many: their numpy form takes some 15
# calls a tick (docs/performance.md, "Hierarchy tick", measures the break-even)

Tick = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _opaque(level: Level) -> bool:
    """A level the generated tick calls (its bank's ``update``, or the hierarchy's driven
    update) rather than writes out."""
    bank = level.bank
    return type(bank) is not ControllerBank or bool(level.drives) or bank._bias_moving \
        or bank._has_p



class _TickWriter:
    """Writes the tick's body level by level: the state variables it keeps (closure
    cells, zeroed by ``reset``), the statements, and the buffer slots written at the end."""

    def __init__(self, h: Hierarchy) -> None:
        assert h.buffer.dtype == np.float64 and h.buffer.flags.c_contiguous
        self.h = h
        self.src = Source()
        self.buf = self.src.const("buf", h.buffer)
        self.n = h.levels[-1].span.stop
        # each controller's rate blend as (weight, signal, beta), None for none; None for
        # a level without blends or one whose blends the float statements cannot take
        self.blends = [None if lv.blend is None else blend_plan(lv.blend) for lv in h.levels]
        self.scalar = [not _opaque(lv) and _scalar(lv.size, lv.bank)
                       and (lv.blend is None or plan is not None)
                       for lv, plan in zip(h.levels, self.blends, strict=True)]
        self.singles = [single_rows(lv.perception) for lv in h.levels]
        self.state: list[str] = []  # state variables (closure cells), zeroed by reset
        self.body: list[str] = []
        self.emit = self.body.append
        self.written: list[tuple[int, str]] = []  # (buffer index, scalar name) at the end
        self.above_kind: str | None = None  # "list" (names) or "array" (the output view)
        self.above_names: list[str] = []
        self.outputs_of: list[str] = []  # each level's outputs as an array expression

    def prelude(self) -> None:
        """The plant's signals and the own references as Python floats, if any level reads
        them that way."""
        if any(sc and (one is not None or plan is not None) for sc, one, plan
               in zip(self.scalar, self.singles, self.blends, strict=True)):
            self.emit("s = signals.tolist()")
        if any(self.scalar):
            self.emit("w = own.tolist()")

    def level(self, li: int) -> None:
        """Level ``li``: its linkage as used this tick, its perceptions, then its update
        (numpy calls, or float statements for a scalar level)."""
        link_expr, dynamic, matrix = self._linkage(li)
        self._perceive(li)
        if not self.scalar[li]:
            self._vector_level(li, link_expr)
        else:
            self._scalar_level(li, link_expr, dynamic, matrix)

    def _linkage(self, li: int) -> tuple[str | None, bool, np.ndarray | None]:
        """(the linkage matrix as the code names it, whether it changes from tick to
        tick, its static matrix) for level ``li``; emits its update and rewrites."""
        level = self.h.levels[li]
        linked = li > 0 and level.linkage is not None
        switched = linked and level.role_switch is not None
        entries = linked and bool(level.entry_drives)
        dynamic = linked and (switched or entries
                              or type(level.linkage) is not StaticLinkage)
        matrix = level.linkage.matrix.copy() if linked else None  # type: ignore[union-attr]
        link_expr = None
        if dynamic and type(level.linkage) is not StaticLinkage:
            # re-evaluated (or not) by the linkage itself, as in the general tick
            self.emit(f"{self.src.const(f'LK{li}', level.linkage)}.update(ticks)")
            link_expr = f"LK{li}.matrix"
            if "ticks" not in self.state:
                self.state.append("ticks")
        elif linked:
            link_expr = self.src.const(f"L{li}", matrix)
        if switched:  # a gait's rewrite, from the outputs two levels up, as the general tick
            self.emit(f"lm = {self.src.const(f'RS{li}', level.role_switch)}.apply("
                      f"{link_expr}, {self.outputs_of[li - 2]})")
            link_expr = "lm"
        if entries:
            self._entry_drives(li, link_expr)
            link_expr = "lm"
        return link_expr, dynamic, matrix

    def _entry_drives(self, li: int, link_expr: str | None) -> None:
        """Driven entries on a copy ``lm``, as :meth:`Hierarchy.linkage_matrix` does."""
        drives = self.h.levels[li].entry_drives
        self.emit(f"lm = {link_expr}.copy()")
        self.emit(f"tu = {self.outputs_of[li - 2]}")
        for d in drives:  # a "set" entry starts from zero
            if d.mode == "set":
                self.emit(f"lm[{d.upper}, {d.lower}] = 0.0")
        for d in drives:
            self.emit(f"lm[{d.upper}, {d.lower}] += {lit(d.gain)} * tu[{d.source}]")

    def _perceive(self, li: int) -> None:
        """Level ``li``'s perceptions into its view of the buffer, unless a scalar level
        reads single signals itself."""
        level, one = self.h.levels[li], self.singles[li]
        a, b = level.span.start, level.span.stop
        y = self.src.const(f"Y{li}", self.h.perceptions[a:b])
        if one is None:  # as the general tick: the level's own matrix product
            self.emit(f"np.matmul({self.src.const(f'P{li}', level.perception.copy())}, "
                      f"signals, out={y})")
        elif not self.scalar[li]:  # one signal a row: picked (and weighted), as exact
            rows = self.src.const(f"J{li}", np.array([j for _, j in one]))
            self.emit(f"np.take(signals, {rows}, out={y})")
            if any(wt != 1.0 for wt, _ in one):
                weights = self.src.const(f"WT{li}", np.array([wt for wt, _ in one]))
                self.emit(f"np.multiply({y}, {weights}, out={y})")

    def _vector_level(self, li: int, link_expr: str | None) -> None:
        """A level as numpy calls: the outputs of the level above as ``up``, then its
        bank's update (called, or written out)."""
        level = self.h.levels[li]
        linked = li > 0 and level.linkage is not None
        if (linked or level.drives) and li > 0 and self.above_kind == "list":
            self.emit(f"up = np.array([{', '.join(self.above_names)}])")
        elif (linked or level.drives) and li > 0:
            self.emit(f"up = O{li - 1}")
        if _opaque(level):
            opaque_update(self.src, self.emit, self.h, li, link_expr)
        else:
            vector_update(self.src, self.emit, self.state, self.h, li, link_expr)
        self.above_kind = "array"
        self.outputs_of.append(f"O{li}")

    def _scalar_level(self, li: int, link_expr: str | None, dynamic: bool,
                      matrix: np.ndarray | None) -> None:
        """A level as float statements: each controller's perception, reference and
        output (``y{k}``, ``r{k}``, ``o{k}``), written to the buffer at the end."""
        level, one = self.h.levels[li], self.singles[li]
        linked = li > 0 and level.linkage is not None
        if one is None:
            self.emit(f"yl = Y{li}.tolist()")
        sums = dynamic or (matrix is not None
                           and bool((np.count_nonzero(matrix, axis=0) > 1).any()))
        if sums:  # a sum of several products: the general tick's matrix product, exactly
            up = f"np.array([{', '.join(self.above_names)}])" if self.above_kind == "list" \
                else f"O{li - 1}"
            self.emit(f"lk = ({up} @ {link_expr}).tolist()")
        elif linked and self.above_kind == "array":
            self.emit(f"ul = O{li - 1}.tolist()")
            self.above_names = [f"ul[{i}]" for i in range(self.h.levels[li - 1].size)]
        names: list[str] = []
        for i in range(level.size):
            k = level.span.start + i
            self._scalar_perception(one, i, k)
            y = self._scalar_blend(li, i, k)
            if sums:
                self.emit(f"r{k} = w[{k}] + lk[{i}]")
            else:
                link = terms(matrix[:, i], self.above_names) if linked else None  # type: ignore[index]
                self.emit(f"r{k} = w[{k}]" + (f" + {link}" if link else ""))
            self.written.append((self.n + k, f"r{k}"))
            scalar_update(self.emit, self.state, level.bank, i, k, y)
            self.written.append((2 * self.n + k, f"o{k}"))
            names.append(f"o{k}")
        self.above_names, self.above_kind = names, "list"
        self.outputs_of.append(f"np.array([{', '.join(names)}])")

    def _scalar_blend(self, li: int, i: int, k: int) -> str:
        """The name of controller ``k``'s perception as its update takes it: ``y{k}``, or
        its blended perception."""
        blend, plan = self.h.levels[li].blend, self.blends[li]
        one = None if plan is None else plan[i]
        if blend is None or one is None:
            return f"y{k}"
        return scalar_blend(self.emit, self.state, one, k, blend.dt)

    def _scalar_perception(self, one: list[tuple[float, int]] | None, i: int, k: int) -> None:
        if one is None:
            self.emit(f"y{k} = yl[{i}]")
            return
        wt, j = one[i]
        self.emit(f"y{k} = " + (f"s[{j}]" if wt == 1.0 else f"{lit(wt)} * s[{j}]"))
        self.written.append((k, f"y{k}"))

    def finish(self) -> None:
        """The floats written to the buffer (one struct write per contiguous stretch), the
        state's bookkeeping, and the actuator commands returned."""
        runs: list[list[tuple[int, str]]] = []  # contiguous stretches of the buffer
        for index, name in sorted(self.written):
            if runs and runs[-1][-1][0] == index - 1:
                runs[-1].append((index, name))
            else:
                runs.append([(index, name)])
        if runs:
            self.src.const("MV", memoryview(self.h.buffer).cast("B"))  # type: ignore[arg-type]
        for ri, run in enumerate(runs):  # struct writes the floats straight into the buffer
            packer = self.src.const(f"S{ri}", struct.Struct(f"{len(run)}d"))
            self.emit(f"{packer}.pack_into(MV, {8 * run[0][0]}, "
                      f"{', '.join(v for _, v in run)})")
        if any(v.startswith(("F", "XP")) for v in self.state):
            self.emit("started = True")
        if "ticks" in self.state:
            self.emit("ticks += 1")
        h = self.h
        command = 2 * self.n + h.levels[-1].span.start + np.asarray(h.actuator_index, dtype=int)
        self.emit(f"return {self.buf}[{self.src.const('CMD', command)}]")
        if any(v.startswith(("F", "XP")) for v in self.state):
            self.state.append("started")

    def source(self) -> str:
        """The factory that holds the state as closure cells and returns the tick."""
        cells = ", ".join(self.state)
        lines = ["def factory():"]
        lines += [f"    {v} = {_initial(v)}" for v in self.state]
        lines.append("    def tick(signals, own):")
        if self.state:
            lines.append(f"        nonlocal {cells}")
        lines += [f"        {line}" for line in self.body if line]
        lines.append("    return tick")
        return "\n".join(lines) + "\n"


def compile_tick(h: Hierarchy) -> tuple[Tick, str]:
    """(tick, source) for a plain hierarchy, starting from zero state; ``tick`` writes
    ``h``'s perceptions, references and outputs (views of one buffer) and returns the
    actuator commands."""
    writer = _TickWriter(h)
    writer.prelude()
    for li in range(len(h.levels)):
        writer.level(li)
    writer.finish()
    source = writer.source()
    namespace = dict(writer.src.consts)
    exec(compile(source, "<hpct fast tick>", "exec"), namespace)
    tick = namespace["factory"]()  # type: ignore[operator]
    return tick, source


def _initial(name: str) -> str:
    """A state variable's initial value: ``started``, a scalar's 0.0 or a zeroed array."""
    if name == "started":
        return "False"
    if name == "ticks":
        return "0"
    return f"np.zeros({name.split('_')[1]})" if "_" in name else "0.0"




def _scalar(size: int, bank: ControllerBank) -> bool:
    """Whether a level of ``size`` controllers is computed on floats."""
    costly = bank._has_i or bank._limited or bank._has_d
    return size <= (3 * SCALAR_MAX if costly else SCALAR_MAX)


