"""The generated tick's numpy statements (:mod:`hpct.control.fast`): a level wider than
the float statements of :mod:`hpct.control.fast_scalar` take, as its bank's operations into
preallocated arrays, and a level the tick calls (its bank's ``update``)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hpct.control.bank import ControllerBank
from hpct.control.fast_code import Source, lit

if TYPE_CHECKING:
    from hpct.control.hierarchy import Hierarchy

def opaque_update(src: Source, emit: Callable[[str], None], h: Hierarchy, li: int,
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
    y = f"Y{li}"
    if level.blend is not None:  # as the general tick: the buffer keeps the plain sums
        emit(f"yb = {src.const(f'BL{li}', level.blend)}.perceive(Y{li}, signals)")
        y = "yb"
    if level.drives and li > 0:  # the general tick's driven update, references included
        emit(f"{o}[:], {r}[:] = {src.const('DRIVEN', h._driven_update)}("
             f"{src.const(f'LV{li}', level)}, {r}.copy(), {y}, up)")
    else:
        emit(f"{o}[:] = {src.const(f'B{li}', level.bank)}.update({r}, {y})")


def vector_update(src: Source, emit: Callable[[str], None], state: list[str],
                   h: Hierarchy, li: int, link: str | None) -> None:
    """Level ``li`` as numpy calls into preallocated arrays: the operations of
    :meth:`ControllerBank.update`, in its order, with the level's flags resolved."""
    level = h.levels[li]
    bank, g = level.bank, level.bank.gains
    a, b, m = level.span.start, level.span.stop, level.size
    y = f"Y{li}"
    if level.blend is not None:  # as the general tick: the buffer keeps the plain sums
        emit(f"yb = {src.const(f'BL{li}', level.blend)}.perceive(Y{li}, signals)")
        y = "yb"
    v = _Vector(src, emit, li, y, src.const(f"R{li}", h.references[a:b]),
                src.const(f"O{li}", h.outputs[a:b]), src.const(f"E{li}", np.zeros(m)),
                src.const(f"U{li}", np.zeros(m)))
    if link is None:
        emit(f"{v.r}[:] = own[{a}:{b}]")
    else:
        emit(f"np.add(own[{a}:{b}], up @ {link}, out={v.r})")
    if not (bank._has_bias or bank._has_ff or bank._has_d or bank._has_i or bank._limited):
        emit(f"np.subtract({v.r}, {v.y}, out={v.e})")  # P controllers: u is the output
        emit(f"np.multiply({v.c('KP', g.kp)}, {v.e}, out={v.o})")
        return
    emit(f"np.subtract({v.r}, {v.y}, out={v.e})")
    emit(f"np.multiply({v.c('KP', g.kp)}, {v.e}, out={v.u})")
    _vector_terms(v, state, bank, m)
    if bank._has_i:
        _vector_integral(v, state, bank, m)
    elif bank._limited:
        emit(f"np.minimum(np.maximum({v.u}, {v.c('LOW', g.low)}), {v.c('HIGH', g.high)}, "
             f"out={v.o})")
    else:
        emit(f"{v.o}[:] = {v.u}")


@dataclass
class _Vector:
    """The names a vector level's statements use: its perception, reference, output,
    error and pre-integral output arrays."""

    src: Source
    emit: Callable[[str], None]
    li: int
    y: str
    r: str
    o: str
    e: str
    u: str

    def c(self, name: str, value: np.ndarray) -> str:
        """A constant array of the level, named ``name<li>``."""
        return self.src.const(f"{name}{self.li}", np.array(value, dtype=float))


def _vector_terms(v: _Vector, state: list[str], bank: ControllerBank, m: int) -> None:
    """The bias, feed-forward and derivative terms added to ``u``."""
    g, emit = bank.gains, v.emit
    if bank._has_bias:
        emit(f"np.add({v.u}, {v.c('BIAS', bank.bias)}, out={v.u})")
    if bank._has_ff:
        emit(f"np.add({v.u}, {v.c('FF', g.feedforward)} * {v.r}, out={v.u})")  # type: ignore[arg-type]
    if bank._has_d:
        f = f"F{v.li}_{m}"
        state.append(f)
        emit(f"if not started: {f}[:] = {v.y}")
        emit(f"prev = {f}.copy()")
        emit(f"{f} += {v.c('ALPHA', bank._alpha)} * ({v.y} - {f})")
        emit(f"np.subtract({v.u}, {v.c('KD', g.kd)} * ({f} - prev) / {lit(bank.dt)}, "
             f"out={v.u})")


def _vector_integral(v: _Vector, state: list[str], bank: ControllerBank, m: int) -> None:
    """The integral term (capped, held while a limited output pushes past its limit) and
    the output."""
    g, emit = bank.gains, v.emit
    integral = f"I{v.li}_{m}"
    state.append(integral)
    emit(f"t = {integral} + {v.e} * {lit(bank.dt)}")
    if bank._i_capped:
        emit(f"t = np.minimum(np.maximum(t, {v.c('NCAP', -bank._i_cap)}), "
             f"{v.c('CAP', bank._i_cap)})")
    ki = v.c("KI", g.ki)
    if bank._limited:
        low, high = v.c("LOW", g.low), v.c("HIGH", g.high)
        emit(f"un = {v.u} + {ki} * t")
        emit(f"np.minimum(np.maximum(un, {low}), {high}, out={v.o})")
        emit(f"if ({v.o} != un).any():")
        emit(f"    hold = ((un > {high}) & ({v.e} * {ki} > 0)) | "
             f"((un < {low}) & ({v.e} * {ki} < 0))")
        emit(f"    t = np.where(hold, {integral}, t)")
        emit(f"    np.minimum(np.maximum({v.u} + {ki} * t, {low}), {high}, out={v.o})")
    else:
        emit(f"np.add({v.u}, {ki} * t, out={v.o})")
    emit(f"{integral} = t")
