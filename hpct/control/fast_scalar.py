"""The generated tick's float statements (:mod:`hpct.control.fast`): a controller of a
small level as Python floats, term by term as :meth:`ControllerBank.update` computes it,
and a rate blend (:class:`hpct.control.perception.RateBlend`) as :meth:`RateBlend.perceive`
computes it."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from hpct.control.bank import ControllerBank
from hpct.control.fast_code import lit
from hpct.control.perception import RateBlend


def scalar_update(emit: Callable[[str], None], state: list[str], bank: ControllerBank,
                   i: int, k: int, y: str) -> None:
    """Controller ``i`` of ``bank`` as float statements: ``r{k}`` and the perception ``y``
    in, ``o{k}`` out. Mirrors :meth:`ControllerBank.update` term by term (zero terms
    dropped)."""
    gains = bank.gains
    kp, ki, kd = float(gains.kp[i]), float(gains.ki[i]), float(gains.kd[i])
    low, high = float(gains.low[i]), float(gains.high[i])
    bias = float(bank.bias[i])
    ff = 0.0 if gains.feedforward is None else float(gains.feedforward[i])
    limited = bool(np.isfinite(low) or np.isfinite(high))
    error = f"(r{k} - {y})"
    if bias == 0.0 and ff == 0.0 and kd == 0.0 and ki == 0.0 and not limited:  # P
        emit(f"o{k} = " + ("0.0" if kp == 0.0 else error if kp == 1.0
                           else f"{lit(kp)} * {error}"))
        return
    emit(f"e = {error[1:-1]}")
    emit("u = " + ("0.0" if kp == 0.0 else "e" if kp == 1.0 else f"{lit(kp)} * e"))
    if bias != 0.0:
        emit(f"u += {lit(bias)}")
    if ff != 0.0:
        emit(f"u += {lit(ff)} * r{k}")
    if kd != 0.0:
        f = f"F{k}"
        state.append(f)
        emit(f"if not started: {f} = {y}")
        emit(f"prev = {f}")
        emit(f"{f} += {lit(bank._alpha[i])} * ({y} - {f})")
        emit(f"u -= {lit(kd)} * ({f} - prev) / {lit(bank.dt)}")
    if ki != 0.0:
        _scalar_integral(emit, state, bank, i, k)
    elif limited:
        _clip(emit, "u", f"o{k}", low, high)
    else:
        emit(f"o{k} = u")


def _clip(emit: Callable[[str], None], x: str, out: str, low: float, high: float,
          indent: str = "") -> None:
    """``out = x`` within [low, high]: maximum, then minimum, as numpy (a NaN stays NaN)."""
    if x != out:
        emit(f"{indent}{out} = {x}")
    if np.isfinite(low):
        emit(f"{indent}if {out} < {lit(low)}: {out} = {lit(low)}")
    if np.isfinite(high):
        emit(f"{indent}if {out} > {lit(high)}: {out} = {lit(high)}")


def _scalar_integral(emit: Callable[[str], None], state: list[str], bank: ControllerBank,
                     i: int, k: int) -> None:
    """Controller ``i``'s integral (capped, held while a limited output pushes past its
    limit) and its output ``o{k}``."""
    gains = bank.gains
    ki, low, high = float(gains.ki[i]), float(gains.low[i]), float(gains.high[i])
    integral = f"I{k}"
    state.append(integral)
    emit(f"t = {integral} + e * {lit(bank.dt)}")
    cap = float(bank._i_cap[i])
    if np.isfinite(cap):
        emit(f"if t < {lit(-cap)}: t = {lit(-cap)}")
        emit(f"if t > {lit(cap)}: t = {lit(cap)}")
    emit(f"un = u + {lit(ki)} * t")
    if np.isfinite(low) or np.isfinite(high):
        _clip(emit, "un", f"o{k}", low, high)
        emit(f"if o{k} != un and ((un > {lit(high)} and e * {lit(ki)} > 0) or "
             f"(un < {lit(low)} and e * {lit(ki)} < 0)):")
        emit(f"    t = {integral}")
        emit(f"    o{k} = u + {lit(ki)} * t")
        _clip(emit, f"o{k}", f"o{k}", low, high, indent="    ")
    else:
        emit(f"o{k} = un")
    emit(f"{integral} = t")


Blend = tuple[float, int, float]  # a controller's rate blend: (weight, signal, beta)


def blend_plan(blend: RateBlend) -> list[Blend | None] | None:
    """Each controller's blend as (weight, signal, beta), None where it has none (beta 0),
    or None if a blended controller's second signal is not one weighted signal."""
    out: list[Blend | None] = []
    for row, beta in zip(blend.rows, blend._beta.tolist(), strict=True):
        nz = np.flatnonzero(row)
        if beta == 0.0:
            out.append(None)
        elif nz.size == 1:
            out.append((float(row[nz[0]]), int(nz[0]), beta))
        else:
            return None
    return out


def scalar_blend(emit: Callable[[str], None], state: list[str], plan: Blend, k: int,
                 dt: float) -> str:
    """Controller ``k``'s blended perception ``p{k}`` from its perception ``y{k}`` and the
    signal list ``s``, as :meth:`RateBlend.perceive` computes it (its previous second
    signal ``XP{k}`` and its correction ``XC{k}`` kept as state); returns its name."""
    wt, j, beta = plan
    x = f"s[{j}]" if wt == 1.0 else f"{lit(wt)} * s[{j}]"
    state += [f"XP{k}", f"XC{k}"]
    emit(f"x = {x}")
    emit(f"q = (x - XP{k}) / {lit(dt)} if started else y{k}")
    emit(f"XP{k} = x")
    emit(f"XC{k} += {lit(beta)} * ((q - y{k}) - XC{k})")
    emit(f"p{k} = y{k} + XC{k}")
    return f"p{k}"
