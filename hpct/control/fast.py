"""A generated straight-line tick (the general tick's fast path).

At the first tick of a hierarchy (after construction or ``reset``) :func:`compile_tick`
writes the whole tick out as Python source, with the gains and static linkages as
constants and the zero terms left out. What can change from tick to tick is computed as
the general tick computes it: a jacobian linkage is updated and read each tick, a gait's
role switch and driven linkage entries rewrite the linkage on a copy, and a level whose
bank is not a fixed :class:`ControllerBank` (a gait sequencer, parameters a level above
drives, a moving bias) is called through its bank's ``update(r, y)`` or the hierarchy's
driven update. Small levels
(see ``SCALAR_MAX``) become statements on Python floats, which avoids
numpy's per-call cost on 1-element arrays (a chain is a few float operations a level);
wider levels become the bank's numpy calls with its flags resolved, into preallocated
arrays. The tick writes the perceptions, references and outputs in one buffer write.

The results are the general tick's, bit for bit: each float operation is the one
:meth:`ControllerBank.update` does, in its order; a perception or reference that sums
several products is the general tick's own matrix product (BLAS may group a sum
differently from a loop); only terms that are exactly zero are skipped, so a non-finite
value does not spread through a zero weight as it does through a matrix product.
``tests/test_fast_tick.py`` checks this against the general tick on random hierarchies.
The generated tick keeps the integral and filter state itself, not in the banks' arrays.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from hpct.control.bank import ControllerBank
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
    return type(bank) is not ControllerBank or bool(level.drives) or bank._bias_moving


def _lit(x: float) -> str:
    x = float(x)
    if np.isfinite(x):
        return repr(x)
    return "INF" if x > 0 else "-INF"


def _terms(weights: np.ndarray, names: list[str]) -> str | None:
    """``w0 * a + w1 * b`` over the non-zero weights (left to right), None if all zero."""
    parts = []
    for w, name in zip(weights.tolist(), names, strict=True):
        if w != 0.0:
            parts.append(name if w == 1.0 else f"{_lit(w)} * {name}")
    return " + ".join(parts) if parts else None


class _Source:
    def __init__(self) -> None:
        self.consts: dict[str, object] = {"np": np, "INF": np.inf}

    def const(self, name: str, value: object) -> str:
        self.consts[name] = value
        return name


def compile_tick(h: Hierarchy) -> tuple[Tick, str]:
    """(tick, source) for a plain hierarchy, starting from zero state; ``tick`` writes
    ``h``'s perceptions, references and outputs (views of one buffer) and returns the
    actuator commands."""
    src = _Source()
    buf = src.const("buf", h.buffer)
    assert h.buffer.dtype == np.float64 and h.buffer.flags.c_contiguous
    n = h.levels[-1].span.stop
    scalar = [not _opaque(lv) and _scalar(lv.size, lv.bank) for lv in h.levels]
    singles = [_single_rows(lv.perception) for lv in h.levels]
    state: list[str] = []  # state variables (closure cells), zeroed by reset
    body: list[str] = []
    emit = body.append
    if any(sc and one is not None for sc, one in zip(scalar, singles, strict=True)):
        emit("s = signals.tolist()")
    if any(scalar):
        emit("w = own.tolist()")
    written: list[tuple[int, str]] = []  # (buffer index, scalar name) written at the end
    above_kind = None  # "list" (names) or "array" (the level above's output view)
    above_names: list[str] = []
    outputs_of: list[str] = []  # each level's outputs as an array expression
    for li, level in enumerate(h.levels):
        a, b = level.span.start, level.span.stop
        linked = li > 0 and level.linkage is not None
        switched = linked and level.role_switch is not None
        entries = linked and bool(level.entry_drives)
        dynamic = linked and (switched or entries
                              or type(level.linkage) is not StaticLinkage)
        matrix = level.linkage.matrix.copy() if linked else None  # type: ignore[union-attr]
        link_expr = None  # the linkage matrix as the code names it
        if dynamic and type(level.linkage) is not StaticLinkage:
            # re-evaluated (or not) by the linkage itself, as in the general tick
            emit(f"{src.const(f'LK{li}', level.linkage)}.update(ticks)")
            link_expr = f"LK{li}.matrix"
            if "ticks" not in state:
                state.append("ticks")
        elif linked:
            link_expr = src.const(f"L{li}", matrix)
        if switched:  # a gait's rewrite, from the outputs two levels up, as the general tick
            emit(f"lm = {src.const(f'RS{li}', level.role_switch)}.apply({link_expr}, "
                 f"{outputs_of[li - 2]})")
            link_expr = "lm"
        if entries:  # driven entries on a copy, as Hierarchy.linkage_matrix does
            emit(f"lm = {link_expr}.copy()")
            emit(f"tu = {outputs_of[li - 2]}")
            for d in level.entry_drives:  # a "set" entry starts from zero
                if d.mode == "set":
                    emit(f"lm[{d.upper}, {d.lower}] = 0.0")
            for d in level.entry_drives:
                emit(f"lm[{d.upper}, {d.lower}] += {_lit(d.gain)} * tu[{d.source}]")
            link_expr = "lm"
        one = singles[li]
        y = src.const(f"Y{li}", h.perceptions[a:b])
        if one is None:  # as the general tick: the level's own matrix product
            emit(f"np.matmul({src.const(f'P{li}', level.perception.copy())}, signals, "
                 f"out={y})")
        elif not scalar[li]:  # one signal a row: picked (and weighted), as exact
            emit(f"np.take(signals, {src.const(f'J{li}', np.array([j for _, j in one]))}, "
                 f"out={y})")
            if any(wt != 1.0 for wt, _ in one):
                emit(f"np.multiply({y}, {src.const(f'WT{li}', np.array([wt for wt, _ in one]))}"
                     f", out={y})")
        if not scalar[li]:
            if (linked or level.drives) and li > 0 and above_kind == "list":
                emit(f"up = np.array([{', '.join(above_names)}])")
            elif (linked or level.drives) and li > 0:
                emit(f"up = O{li - 1}")
            if _opaque(level):
                _opaque_update(src, emit, h, li, link_expr)
            else:
                _vector_update(src, emit, state, h, li, link_expr)
            above_kind = "array"
            outputs_of.append(f"O{li}")
            continue
        if one is None:
            emit(f"yl = {y}.tolist()")
        sums = dynamic or (matrix is not None
                           and bool((np.count_nonzero(matrix, axis=0) > 1).any()))
        if sums:  # a sum of several products: the general tick's matrix product, exactly
            up = f"np.array([{', '.join(above_names)}])" if above_kind == "list" \
                else f"O{li - 1}"
            emit(f"lk = ({up} @ {link_expr}).tolist()")
        elif linked and above_kind == "array":
            emit(f"ul = O{li - 1}.tolist()")
            above_names = [f"ul[{i}]" for i in range(h.levels[li - 1].size)]
        names: list[str] = []
        for i in range(level.size):
            k = a + i
            if one is None:
                emit(f"y{k} = yl[{i}]")
            else:
                wt, j = one[i]
                emit(f"y{k} = " + (f"s[{j}]" if wt == 1.0 else f"{_lit(wt)} * s[{j}]"))
                written.append((k, f"y{k}"))
            if sums:
                emit(f"r{k} = w[{k}] + lk[{i}]")
            else:
                link = _terms(matrix[:, i], above_names) if linked else None  # type: ignore[index]
                emit(f"r{k} = w[{k}]" + (f" + {link}" if link else ""))
            written.append((n + k, f"r{k}"))
            _scalar_update(emit, state, level.bank, i, k)
            written.append((2 * n + k, f"o{k}"))
            names.append(f"o{k}")
        above_names, above_kind = names, "list"
        outputs_of.append(f"np.array([{', '.join(names)}])")
    written.sort()
    runs: list[list[tuple[int, str]]] = []  # contiguous stretches of the buffer
    for index, name in written:
        if runs and runs[-1][-1][0] == index - 1:
            runs[-1].append((index, name))
        else:
            runs.append([(index, name)])
    if runs:
        src.const("MV", memoryview(h.buffer).cast("B"))  # type: ignore[arg-type]
    for ri, run in enumerate(runs):  # struct writes the floats straight into the buffer
        packer = src.const(f"S{ri}", struct.Struct(f"{len(run)}d"))
        emit(f"{packer}.pack_into(MV, {8 * run[0][0]}, {', '.join(v for _, v in run)})")
    if any(v.startswith("F") for v in state):
        emit("started = True")
    if "ticks" in state:
        emit("ticks += 1")
    command = 2 * n + h.levels[-1].span.start + np.asarray(h.actuator_index, dtype=int)
    emit(f"return {buf}[{src.const('CMD', command)}]")
    if any(v.startswith("F") for v in state):
        state.append("started")
    cells = ", ".join(state)
    lines = ["def factory():"]
    lines += [f"    {v} = {_initial(v)}" for v in state]
    lines.append("    def tick(signals, own):")
    if state:
        lines.append(f"        nonlocal {cells}")
    lines += [f"        {line}" for line in body if line]
    lines.append("    return tick")
    source = "\n".join(lines) + "\n"
    namespace = dict(src.consts)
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


def _opaque_update(src: _Source, emit: Callable[[str], None], h: Hierarchy, li: int,
                   link: str | None) -> None:
    """Level ``li``'s references as the general tick computes them, then its bank's own
    ``update``, into the level's outputs."""
    level = h.levels[li]
    a, b = level.span.start, level.span.stop
    r = src.const(f"R{li}", h.references[a:b])
    o = src.const(f"O{li}", h.outputs[a:b])
    if link is None:
        emit(f"{r}[:] = own[{a}:{b}]")
    else:
        emit(f"np.add(own[{a}:{b}], up @ {link}, out={r})")
    if level.drives and li > 0:  # the general tick's driven update, references included
        emit(f"{o}[:], {r}[:] = {src.const('DRIVEN', h._driven_update)}("
             f"{src.const(f'LV{li}', level)}, {r}.copy(), Y{li}, up)")
    else:
        emit(f"{o}[:] = {src.const(f'B{li}', level.bank)}.update({r}, Y{li})")


def _vector_update(src: _Source, emit: Callable[[str], None], state: list[str],
                   h: Hierarchy, li: int, link: str | None) -> None:
    """Level ``li`` as numpy calls into preallocated arrays: the operations of
    :meth:`ControllerBank.update`, in its order, with the level's flags resolved."""
    level = h.levels[li]
    bank, g = level.bank, level.bank.gains
    a, b, m = level.span.start, level.span.stop, level.size
    y = f"Y{li}"
    r = src.const(f"R{li}", h.references[a:b])
    o = src.const(f"O{li}", h.outputs[a:b])
    e = src.const(f"E{li}", np.zeros(m))
    u = src.const(f"U{li}", np.zeros(m))
    dt = _lit(bank.dt)

    def c(name: str, value: np.ndarray) -> str:
        return src.const(f"{name}{li}", np.array(value, dtype=float))

    if link is None:
        emit(f"{r}[:] = own[{a}:{b}]")
    else:
        emit(f"np.add(own[{a}:{b}], up @ {link}, out={r})")
    if not (bank._has_bias or bank._has_ff or bank._has_d or bank._has_i or bank._limited):
        emit(f"np.subtract({r}, {y}, out={e})")  # P controllers: u is the output
        emit(f"np.multiply({c('KP', g.kp)}, {e}, out={o})")
        return
    emit(f"np.subtract({r}, {y}, out={e})")
    emit(f"np.multiply({c('KP', g.kp)}, {e}, out={u})")
    if bank._has_bias:
        emit(f"np.add({u}, {c('BIAS', bank.bias)}, out={u})")
    if bank._has_ff:
        emit(f"np.add({u}, {c('FF', g.feedforward)} * {r}, out={u})")  # type: ignore[arg-type]
    if bank._has_d:
        f = f"F{li}_{m}"
        state.append(f)
        emit(f"if not started: {f}[:] = {y}")
        emit(f"prev = {f}.copy()")
        emit(f"{f} += {c('ALPHA', bank._alpha)} * ({y} - {f})")
        emit(f"np.subtract({u}, {c('KD', g.kd)} * ({f} - prev) / {dt}, out={u})")
    limited = bank._limited
    if bank._has_i:
        integral = f"I{li}_{m}"
        state.append(integral)
        emit(f"t = {integral} + {e} * {dt}")
        if bank._i_capped:
            emit(f"t = np.minimum(np.maximum(t, {c('NCAP', -bank._i_cap)}), "
                 f"{c('CAP', bank._i_cap)})")
        ki = c("KI", g.ki)
        if limited:
            low, high = c("LOW", g.low), c("HIGH", g.high)
            emit(f"un = {u} + {ki} * t")
            emit(f"np.minimum(np.maximum(un, {low}), {high}, out={o})")
            emit(f"if ({o} != un).any():")
            emit(f"    hold = ((un > {high}) & ({e} * {ki} > 0)) | "
                 f"((un < {low}) & ({e} * {ki} < 0))")
            emit(f"    t = np.where(hold, {integral}, t)")
            emit(f"    np.minimum(np.maximum({u} + {ki} * t, {low}), {high}, out={o})")
        else:
            emit(f"np.add({u}, {ki} * t, out={o})")
        emit(f"{integral} = t")
    elif limited:
        emit(f"np.minimum(np.maximum({u}, {c('LOW', g.low)}), {c('HIGH', g.high)}, out={o})")
    else:
        emit(f"{o}[:] = {u}")


def _scalar(size: int, bank: ControllerBank) -> bool:
    """Whether a level of ``size`` controllers is computed on floats."""
    costly = bank._has_i or bank._limited or bank._has_d
    return size <= (3 * SCALAR_MAX if costly else SCALAR_MAX)


def _single_rows(perception: np.ndarray) -> list[tuple[float, int]] | None:
    """(weight, signal) of each row if every row reads exactly one signal, else None."""
    out = []
    for row in perception:
        nz = np.flatnonzero(row)
        if nz.size != 1:
            return None
        out.append((float(row[nz[0]]), int(nz[0])))
    return out


def _scalar_update(emit: Callable[[str], None], state: list[str], bank: ControllerBank,
                   i: int, k: int) -> None:
    """Controller ``i`` of ``bank`` as float statements: ``r{k}``, ``y{k}`` in, ``o{k}``
    out. Mirrors :meth:`ControllerBank.update` term by term (zero terms dropped)."""
    gains = bank.gains
    kp, ki, kd = float(gains.kp[i]), float(gains.ki[i]), float(gains.kd[i])
    low, high = float(gains.low[i]), float(gains.high[i])
    bias = float(bank.bias[i])
    ff = 0.0 if gains.feedforward is None else float(gains.feedforward[i])
    limited = bool(np.isfinite(low) or np.isfinite(high))
    error = f"(r{k} - y{k})"
    if bias == 0.0 and ff == 0.0 and kd == 0.0 and ki == 0.0 and not limited:  # P
        emit(f"o{k} = " + ("0.0" if kp == 0.0 else error if kp == 1.0
                           else f"{_lit(kp)} * {error}"))
        return
    emit(f"e = {error[1:-1]}")
    emit("u = " + ("0.0" if kp == 0.0 else "e" if kp == 1.0 else f"{_lit(kp)} * e"))
    if bias != 0.0:
        emit(f"u += {_lit(bias)}")
    if ff != 0.0:
        emit(f"u += {_lit(ff)} * r{k}")
    if kd != 0.0:
        f = f"F{k}"
        state.append(f)
        emit(f"if not started: {f} = y{k}")
        emit(f"prev = {f}")
        emit(f"{f} += {_lit(bank._alpha[i])} * (y{k} - {f})")
        emit(f"u -= {_lit(kd)} * ({f} - prev) / {_lit(bank.dt)}")

    def clip(x: str, out: str) -> None:
        emit(f"{out} = {x}")
        if np.isfinite(low):  # maximum, then minimum, as numpy (a NaN stays NaN)
            emit(f"if {out} < {_lit(low)}: {out} = {_lit(low)}")
        if np.isfinite(high):
            emit(f"if {out} > {_lit(high)}: {out} = {_lit(high)}")

    if ki != 0.0:
        integral = f"I{k}"
        state.append(integral)
        emit(f"t = {integral} + e * {_lit(bank.dt)}")
        cap = float(bank._i_cap[i])
        if np.isfinite(cap):
            emit(f"if t < {_lit(-cap)}: t = {_lit(-cap)}")
            emit(f"if t > {_lit(cap)}: t = {_lit(cap)}")
        emit(f"un = u + {_lit(ki)} * t")
        if limited:
            clip("un", f"o{k}")
            emit(f"if o{k} != un and ((un > {_lit(high)} and e * {_lit(ki)} > 0) or "
                 f"(un < {_lit(low)} and e * {_lit(ki)} < 0)):")
            emit(f"    t = {integral}")
            emit(f"    o{k} = u + {_lit(ki)} * t")
            if np.isfinite(low):
                emit(f"    if o{k} < {_lit(low)}: o{k} = {_lit(low)}")
            if np.isfinite(high):
                emit(f"    if o{k} > {_lit(high)}: o{k} = {_lit(high)}")
        else:
            emit(f"o{k} = un")
        emit(f"{integral} = t")
    elif limited:
        clip("u", f"o{k}")
    else:
        emit(f"o{k} = u")
