"""The building blocks of the generated tick's source (:mod:`hpct.control.fast`): the
constants it names, and float literals and sums as Python text."""

from __future__ import annotations

import numpy as np


def lit(x: float) -> str:
    x = float(x)
    if np.isfinite(x):
        return repr(x)
    return "INF" if x > 0 else "-INF"


def terms(weights: np.ndarray, names: list[str]) -> str | None:
    """``w0 * a + w1 * b`` over the non-zero weights (left to right), None if all zero."""
    parts = []
    for w, name in zip(weights.tolist(), names, strict=True):
        if w != 0.0:
            parts.append(name if w == 1.0 else f"{lit(w)} * {name}")
    return " + ".join(parts) if parts else None


class Source:
    def __init__(self) -> None:
        self.consts: dict[str, object] = {"np": np, "INF": np.inf}

    def const(self, name: str, value: object) -> str:
        self.consts[name] = value
        return name



def single_rows(perception: np.ndarray) -> list[tuple[float, int]] | None:
    """(weight, signal) of each row if every row reads exactly one signal, else None."""
    out = []
    for row in perception:
        nz = np.flatnonzero(row)
        if nz.size != 1:
            return None
        out.append((float(row[nz[0]]), int(nz[0])))
    return out

