"""Linear analysis of a config: the closed-loop state matrix and its eigenvalues.

For plants with ``x' = A x + B u`` and ``signals = C x``, every controller is linear when
its output limits are not reached: ``o = kp e + ki z + kd d``, with ``z' = e`` and the
derivative on the measurement either filtered (state ``y_f' = (y - y_f)/d_filter``,
``d = -(y - y_f)/d_filter``) or exact (``d = -P C A x``, allowed when ``P C B = 0``). The
state of the closed loop is ``[x, z, y_f]``; references do not affect its eigenvalues.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hpct.experiment import Experiment, load


class AnalysisError(ValueError):
    """The config is not a linear system this analysis can build."""


@dataclass
class Analysis:
    eigenvalues: list[complex]
    state: list[str]
    matrix: np.ndarray
    value: float | None = None  # the varied parameter, for a root locus

    @property
    def damping(self) -> list[float | None]:
        return [(-z.real / abs(z)) if abs(z) > 1e-12 else None for z in self.eigenvalues]

    @property
    def time_constants(self) -> list[float | None]:
        return [(-1.0 / z.real) if z.real < -1e-12 else None for z in self.eigenvalues]

    @property
    def stable(self) -> bool:
        return all(z.real < -1e-12 for z in self.eigenvalues)

    @property
    def dominant_time_constant(self) -> float | None:
        """1/|Re| of the slowest eigenvalue; None if any eigenvalue is not stable."""
        if not self.stable:
            return None
        return max(-1.0 / z.real for z in self.eigenvalues)

    def as_dict(self) -> dict[str, Any]:
        return {
            "value": self.value,
            "state": self.state,
            "eigenvalues": [[z.real, z.imag] for z in self.eigenvalues],
            "damping": self.damping,
            "time_constants": self.time_constants,
            "stable": self.stable,
            "dominant_time_constant": self.dominant_time_constant,
        }


def closed_loop(experiment: Experiment) -> tuple[np.ndarray, list[str]]:
    r = experiment.resolved
    if not r.spec.linear:
        raise AnalysisError(f"{r.spec.key} is not a linear plant; analyze needs backend linear")
    plant = experiment.build_plant()
    A, B, C, names = plant.state_space()
    row = {n: i for i, n in enumerate(names)}
    n_x = A.shape[0]
    actuators = list(r.interface.actuators)

    ctrls = [c for lv in r.levels for c in lv.controllers]
    if any(c.drives for c in ctrls):
        raise AnalysisError("controllers with `drives` make the loop bilinear; not analysable")
    for lv in r.levels[1:]:
        if lv.linkage is not None and (lv.linkage.kind == "jacobian" or lv.linkage.noise):
            raise AnalysisError(f"level {lv.name!r}: only static, noise-free linkages")
    # integrator and filter states
    z_of = {c.name: i for i, c in enumerate(c for c in ctrls if c.ki != 0)}
    f_of = {c.name: i for i, c in enumerate(c for c in ctrls if c.kd != 0 and c.d_filter > 0)}
    n = n_x + len(z_of) + len(f_of)
    state = [f"x{i}" for i in range(n_x)]
    state += [f"{name}.integral" for name in z_of] + [f"{name}.filter" for name in f_of]

    def perception(c: Any) -> np.ndarray:
        p = np.zeros(len(names))
        for s, w in c.perception.items():
            if s not in row:
                raise AnalysisError(f"{s!r} is not a state-space signal of {r.spec.key}")
            p[row[s]] += w
        return p @ C  # row over x

    deriv = np.zeros((n, n))  # filled row by row for z and y_f
    outputs: list[np.ndarray] = []  # per level: (n_ctrl, n) rows of output over the state
    upper: np.ndarray | None = None
    for li, lv in enumerate(r.levels):
        rows = []
        matrix = None if li == 0 else experiment._linkage(li, None, np.random.default_rng(0))
        for ci, c in enumerate(lv.controllers):
            y = np.zeros(n)
            y[:n_x] = perception(c)
            ref = np.zeros(n)
            if upper is not None and matrix is not None:
                ref = matrix.matrix[:, ci] @ upper
            e = ref - y
            o = c.kp * e
            if c.name in z_of:
                k = n_x + z_of[c.name]
                o = o.copy()
                o[k] += c.ki
                deriv[k] = e
            if c.kd != 0:
                if c.name in f_of:
                    k = n_x + len(z_of) + f_of[c.name]
                    filt = np.zeros(n)
                    filt[k] = 1.0
                    deriv[k] = (y - filt) / c.d_filter
                    o = o - c.kd * (y - filt) / c.d_filter
                else:
                    pcb = y[:n_x] @ B
                    if np.any(np.abs(pcb) > 1e-12):
                        raise AnalysisError(f"{c.name!r}: unfiltered derivative of a signal "
                                            "the input moves directly; set d_filter > 0")
                    o = o.copy()
                    o[:n_x] -= c.kd * (y[:n_x] @ A)
            rows.append(o)
        upper = np.array(rows)
        outputs.append(upper)
    bottom = r.levels[-1]
    U = np.zeros((len(actuators), n))
    for ci, c in enumerate(bottom.controllers):
        assert c.actuator is not None  # validated: every bottom controller drives one
        U[actuators.index(c.actuator)] += outputs[-1][ci]
    closed = deriv.copy()
    closed[:n_x] = np.hstack([A, np.zeros((n_x, n - n_x))]) + B @ U
    return closed, state


def analyse(config: str | Path, overrides: list[str], value: float | None = None, *,
            text: str | None = None) -> Analysis:
    experiment = load(config, overrides, text=text)
    matrix, state = closed_loop(experiment)
    eig = np.linalg.eigvals(matrix)
    order = np.lexsort((eig.imag, eig.real))
    return Analysis([complex(z) for z in eig[order]], state, matrix, value)


def root_locus(config: str | Path, overrides: list[str], path: str,
               values: list[float]) -> list[Analysis]:
    return [analyse(config, [*overrides, f"{path}={v!r}"], v) for v in values]
