"""Linear analysis of a config: the closed-loop state matrix and its eigenvalues.

For plants with ``x' = A x + B u`` and ``signals = C x``, every controller is linear when
its output limits are not reached: ``o = kp e + ki z + kd d``, with ``z' = e`` and the
derivative on the measurement either filtered (state ``y_f' = (y - y_f)/d_filter``,
``d = -(y - y_f)/d_filter``) or exact (``d = -P C A x``, allowed when ``P C B = 0``). A
filtered perception (``p_filter``) is a state too, ``y_p' = (y - y_p)/p_filter``, and the
controller's ``y`` is then ``y_p``. The state of the closed loop is ``[x, z, y_f, y_p]``;
references do not affect its eigenvalues.

A rate blend (``rate_of: s``, ``rate_blend: T``) perceives ``y + c`` with
``c' = (s' - y - c) / T`` and ``c = 0`` at the start. When ``y`` is the rate of ``s``
itself (``P C = S C A`` and ``S C B = 0``, ``S`` picking ``s``), ``s' = y`` and ``c``
stays 0: noise-free and in continuous time the blend is the perception itself, so it adds
no state and no term. (A run differences ``s`` once a tick, which differs from ``y`` by
about half the tick's change of ``y``; the analysis ignores the tick throughout.) A blend
with any other signal is refused.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterator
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
    """The closed-loop state matrix and the names of its states."""
    loop = _build(experiment, [])
    return loop.A, loop.state


@dataclass
class StateSpace:
    """The closed loop as ``x' = A x + B r``, ``y = C x + D r``: inputs ``r`` the top
    level's references, outputs ``y`` its perceptions."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state: list[str]
    inputs: list[str]
    outputs: list[str]

    def as_dict(self) -> dict[str, Any]:
        return {"A": self.A.tolist(), "B": self.B.tolist(), "C": self.C.tolist(),
                "D": self.D.tolist(), "state": self.state, "inputs": self.inputs,
                "outputs": self.outputs}

    def to_control(self) -> Any:
        """A ``control.StateSpace`` (python-control, ``pip install 'hpct[control]'``)."""
        import control

        return control.ss(self.A, self.B, self.C, self.D, states=self.state,
                          inputs=self.inputs, outputs=self.outputs)

    def write(self, path: str | Path) -> None:
        """The matrices to ``.json``, ``.npz`` or ``.mat`` (MATLAB, through scipy)."""
        from hpct.atomic import atomic_path

        path = Path(path)
        if path.suffix not in (".json", ".npz", ".mat"):
            raise AnalysisError(f"{path}: export to .json, .npz or .mat")
        with atomic_path(path) as tmp:
            if path.suffix == ".json":
                Path(tmp).write_text(json.dumps(self.as_dict()) + "\n")
            elif path.suffix == ".npz":
                with open(tmp, "wb") as fh:
                    np.savez(fh, A=self.A, B=self.B, C=self.C, D=self.D,
                             state=self.state, inputs=self.inputs, outputs=self.outputs)
            else:
                from scipy.io import savemat

                savemat(tmp, {"A": self.A, "B": self.B, "C": self.C, "D": self.D,
                              "state": self.state, "inputs": self.inputs,
                              "outputs": self.outputs})


def state_space(config: str | Path | Experiment, overrides: list[str] | None = None, *,
                text: str | None = None) -> Any:
    """The linearised closed loop of a linear plant's hierarchy, from the top level's
    references to its perceptions: a ``control.StateSpace`` when python-control is
    installed, else a :class:`StateSpace` of the matrices."""
    experiment = config if isinstance(config, Experiment) else \
        load(config, overrides or [], text=text)
    matrices = state_space_matrices(experiment)
    try:
        return matrices.to_control()
    except ImportError:
        return matrices


def state_space_matrices(experiment: Experiment) -> StateSpace:
    """:func:`state_space` as plain matrices."""
    top = experiment.resolved.levels[0].controllers
    loop = _build(experiment, [c.name for c in top])
    n = loop.A.shape[0]
    C = np.array([loop.perception(c) for c in top]).reshape(len(top), -1)
    C = np.hstack([C, np.zeros((len(top), n - C.shape[1]))])
    return StateSpace(loop.A[:, :n], loop.A[:, n:], C, np.zeros((len(top), len(top))),
                      loop.state, [c.name for c in top], [c.name for c in top])


@dataclass
class _Loop:
    A: np.ndarray  # (n, n + inputs): the state matrix, then the input columns
    state: list[str]
    perception: Any  # controller -> its perception's row over the plant state


def _check_linear(experiment: Experiment) -> None:
    r = experiment.resolved
    if not r.spec.linear:
        raise AnalysisError(f"{r.spec.key} is not a linear plant; analyze needs backend linear")
    if any(c.drives for lv in r.levels for c in lv.controllers):
        raise AnalysisError("controllers with `drives` make the loop bilinear; not analysable")
    for lv in r.levels[1:]:
        if lv.linkage is not None and (lv.linkage.kind == "jacobian" or lv.linkage.noise):
            raise AnalysisError(f"level {lv.name!r}: only static, noise-free linkages")


def _build(experiment: Experiment, inputs: list[str]) -> _Loop:
    """The closed loop's matrix, with a column per named controller's own reference."""
    _check_linear(experiment)
    r = experiment.resolved
    A, B, C, names = experiment.build_plant().state_space()
    row = {n: i for i, n in enumerate(names)}
    n_x = A.shape[0]
    ctrls = [c for lv in r.levels for c in lv.controllers]
    # integrator and filter states
    z_of = {c.name: i for i, c in enumerate(c for c in ctrls if c.ki != 0)}
    f_of = {c.name: i for i, c in enumerate(c for c in ctrls if c.kd != 0 and c.d_filter > 0)}
    p_of = {c.name: i for i, c in enumerate(c for c in ctrls if c.p_filter > 0)}
    n = n_x + len(z_of) + len(f_of) + len(p_of)
    state = [f"x{i}" for i in range(n_x)]
    state += [f"{name}.integral" for name in z_of] + [f"{name}.filter" for name in f_of]
    state += [f"{name}.perception" for name in p_of]
    width = n + len(inputs)

    def perception(c: Any) -> np.ndarray:
        p = np.zeros(len(names))
        for s, w in c.perception.items():
            if s not in row:
                raise AnalysisError(f"{s!r} is not a state-space signal of {r.spec.key}")
            p[row[s]] += w
        return p @ C  # row over x

    for c in ctrls:
        if c.rate_of is not None:
            _check_blend(c, perception(c), C[row[c.rate_of]] if c.rate_of in row else None,
                         (A, B))
    deriv = np.zeros((n, width))  # filled row by row for z and y_f
    upper: np.ndarray | None = None
    for li, lv in enumerate(r.levels):
        matrix = None if li == 0 else experiment._linkage(li, None, np.random.default_rng(0))
        rows = []
        for ci, c in enumerate(lv.controllers):
            y = np.zeros(width)
            y[:n_x] = perception(c)
            ref = np.zeros(width)
            if upper is not None and matrix is not None:
                ref = matrix.matrix[:, ci] @ upper
            if c.name in inputs:
                ref[n + inputs.index(c.name)] += 1.0
            rows.append(_output_row(c, y, ref, n_x, (z_of, f_of, p_of), deriv, (A, B)))
        upper = np.array(rows)
    U = np.zeros((len(r.interface.actuators), width))
    actuators = list(r.interface.actuators)
    for ci, c in enumerate(r.levels[-1].controllers):
        assert c.actuator is not None  # validated: every bottom controller drives one
        U[actuators.index(c.actuator)] += upper[ci]  # type: ignore[index]
    closed = deriv.copy()
    closed[:n_x] = np.hstack([A, np.zeros((n_x, width - n_x))]) + B @ U
    return _Loop(closed, state, perception)


def _check_blend(c: Any, y: np.ndarray, s: np.ndarray | None,
                 plant: tuple[np.ndarray, np.ndarray]) -> None:
    """Accept ``c``'s rate blend only where it is its perception itself: ``y`` (a row over
    the plant state) the rate of ``s`` (the row of its ``rate_of`` signal), see above."""
    A, B = plant
    if s is not None:
        rate, direct = s @ A, s @ B
        scale = max(float(np.max(np.abs(rate))), float(np.max(np.abs(y))), 1.0)
        if np.allclose(rate, y, rtol=0.0, atol=1e-12 * scale) and \
                np.allclose(direct, 0.0, rtol=0.0, atol=1e-12 * scale):
            return
    raise AnalysisError(f"{c.name!r}: rate_of {c.rate_of!r} is not the signal whose rate "
                        "the controller perceives; only such a blend (the perception "
                        "itself, noise-free) is analysable")


def _output_row(c: Any, y: np.ndarray, ref: np.ndarray, n_x: int,
                states: tuple[dict[str, int], dict[str, int], dict[str, int]],
                deriv: np.ndarray, plant: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """A controller's output as a row over the state (and inputs); fills its integrator's
    and filters' rows of ``deriv``."""
    z_of, f_of, p_of = states
    A, B = plant
    rate = None  # the filtered perception's derivative, a row over the state
    if c.name in p_of:
        k = n_x + len(z_of) + len(f_of) + p_of[c.name]
        filtered = np.zeros(y.size)
        filtered[k] = 1.0
        rate = deriv[k] = (y - filtered) / c.p_filter
        y = filtered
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
            filt = np.zeros(y.size)
            filt[k] = 1.0
            deriv[k] = (y - filt) / c.d_filter
            o = o - c.kd * (y - filt) / c.d_filter
        elif rate is not None:
            o = o - c.kd * rate
        else:
            pcb = y[:n_x] @ B
            if np.any(np.abs(pcb) > 1e-12):
                raise AnalysisError(f"{c.name!r}: unfiltered derivative of a signal "
                                    "the input moves directly; set d_filter > 0")
            o = o.copy()
            o[:n_x] -= c.kd * (y[:n_x] @ A)
    return o


def analyse(config: str | Path, overrides: list[str], value: float | None = None, *,
            text: str | None = None) -> Analysis:
    experiment = load(config, overrides, text=text)
    matrix, state = closed_loop(experiment)
    eig = sorted_eigenvalues(matrix[None])[0]
    return Analysis([complex(z) for z in eig], state, matrix, value)


def root_locus(config: str | Path, overrides: list[str], path: str,
               values: list[float]) -> list[Analysis]:
    """:func:`analyse` at each value of ``path`` (from one batched eigenvalue call when the
    closed loop is affine in it, see :func:`grid_matrices`)."""
    family = grid_matrices(config, overrides, [(path, list(values))])
    eig = sorted_eigenvalues(family.matrices)
    return [Analysis([complex(z) for z in row], family.state, m, v)
            for row, m, v in zip(eig, family.matrices, values, strict=True)]


@dataclass
class GridMatrices:
    """Closed-loop matrices of every point of a grid (first axis slowest)."""

    axes: list[tuple[str, list[float]]]
    matrices: np.ndarray  # (points, n, n)
    state: list[str]
    multilinear: bool  # built from the grid's corners (else point by point)

    def points(self) -> Iterator[dict[str, float]]:
        return _grid_points(self.axes)


def _grid_points(axes: list[tuple[str, list[float]]]) -> Iterator[dict[str, float]]:
    """Every point of the grid, first axis slowest (the order of the matrices)."""
    paths = [p for p, _ in axes]
    for combo in itertools.product(*(v for _, v in axes)):
        yield dict(zip(paths, combo, strict=True))


def grid_matrices(config: str | Path, overrides: list[str],
                  axes: list[tuple[str, list[float]]], *, text: str | None = None
                  ) -> GridMatrices:
    """The closed-loop matrix at every point of the grid of ``axes`` (PATH, values).

    The closed loop is multi-affine in the gains and linkage weights of a cascade (each
    appears at most once along any chain of products), so the matrices at the grid's
    2^k corners give every point by multilinear interpolation; this is checked at two
    interior points, and where it does not hold (a plant parameter such as a mass, a
    derivative filter time) every point is built from the config text, read once."""
    if text is None:
        from hpct.config.yaml_doc import read_text
        from hpct.packaged import resolve

        config = resolve(config)  # a packaged config's name, as load() takes it
        text = read_text(Path(config))

    def at(point: dict[str, float]) -> tuple[np.ndarray, list[str]]:
        return closed_loop(load(config, [*overrides, *(f"{p}={v!r}" for p, v in point.items())],
                                text=text))

    paths = [p for p, _ in axes]
    values = [np.asarray(v, dtype=float) for _, v in axes]
    lo = [float(v.min()) for v in values]
    hi = [float(v.max()) for v in values]
    corners = list(itertools.product((0, 1), repeat=len(axes)))
    spans_ok = all(h > low for low, h in zip(lo, hi, strict=True))
    if spans_ok and len(corners) <= 2 ** MAX_MULTILINEAR_AXES:
        at_corner = {c: at({p: (hi[i] if c[i] else lo[i]) for i, p in enumerate(paths)})
                     for c in corners}
        state = next(iter(at_corner.values()))[1]
        _check_size(values, len(state))
        ts = [(v - low) / (h - low) for v, low, h in zip(values, lo, hi, strict=True)]
        stack = _interpolate({c: m for c, (m, _) in at_corner.items()}, ts)
        if _holds_inside(stack, values, at, paths):
            return GridMatrices(list(axes), stack, state, True)
    count = int(np.prod([len(v) for v in values]))
    if count > MAX_POINT_BY_POINT:
        raise AnalysisError(
            f"the closed loop is not multi-affine in {', '.join(paths)} (a plant parameter "
            f"or a filter time), so each point is built on its own: at most "
            f"{MAX_POINT_BY_POINT:,} points, got {count:,}")
    built = [at(point) for point in _grid_points([(p, v.tolist()) for p, v in
                                                  zip(paths, values, strict=True)])]
    return GridMatrices(list(axes), np.stack([m for m, _ in built]), built[0][1], False)


MAX_MULTILINEAR_AXES = 6  # 64 corners
MAX_POINT_BY_POINT = 10_000  # points built one by one (a few ms each)
MAX_GRID_BYTES = 2 * 1024**3  # the stack of closed-loop matrices


def _check_size(values: list[np.ndarray], n: int) -> None:
    from hpct.config.limits import size_text

    count = int(np.prod([len(v) for v in values]))
    size = count * n * n * 8
    if size > MAX_GRID_BYTES:
        raise AnalysisError(f"{count:,} points of a {n}x{n} closed loop need {size_text(size)} "
                            f"(limit {size_text(MAX_GRID_BYTES)}): use fewer points")


def _interpolate(corners: dict[tuple[int, ...], np.ndarray], ts: list[np.ndarray]
                 ) -> np.ndarray:
    """Sum over corners of the corner's matrix times its multilinear weight at each point."""
    shape = tuple(len(t) for t in ts)
    n = next(iter(corners.values())).shape[0]
    stack = np.zeros((int(np.prod(shape)), n, n))
    for c, m in corners.items():
        w = np.ones(shape)
        for i, t in enumerate(ts):
            axis_w = t if c[i] else 1.0 - t
            w = w * axis_w.reshape([-1 if j == i else 1 for j in range(len(ts))])
        stack += w.reshape(-1, 1, 1) * m
    return stack


def _holds_inside(stack: np.ndarray, values: list[np.ndarray], at: Any,
                  paths: list[str]) -> bool:
    """The interpolated matrices equal the built ones at two interior grid points."""
    shape = tuple(len(v) for v in values)
    for frac in (1 / 3, 2 / 3):
        index = tuple(min(len(v) - 1, int(frac * len(v))) for v in values)
        built, _ = at({p: float(values[i][index[i]]) for i, p in enumerate(paths)})
        got = stack[np.ravel_multi_index(index, shape)]
        if not np.allclose(got, built, rtol=1e-9, atol=1e-9 * (1 + np.abs(built).max())):
            return False
    return True


def sorted_eigenvalues(matrices: np.ndarray) -> np.ndarray:
    """Eigenvalues of each matrix of a stack in one call, each row sorted by (real, imag)
    as :func:`analyse` sorts them."""
    eig = np.linalg.eigvals(matrices).astype(complex)
    order = np.lexsort((eig.imag, eig.real), axis=-1)
    return np.take_along_axis(eig, order, axis=-1)


def dominant_time_constants(eig: np.ndarray) -> np.ndarray:
    """Per row: 1/|Re| of the slowest eigenvalue, NaN where any is not stable."""
    re = eig.real
    stable = np.all(re < -1e-12, axis=-1)
    with np.errstate(divide="ignore"):
        tau = np.max(-1.0 / np.where(re < -1e-12, re, -np.inf), axis=-1)
    return np.where(stable, tau, np.nan)


@dataclass
class GridAnalysis:
    """Eigenvalues at every point of a grid, and what a reader asks of them first."""

    family: GridMatrices
    eigenvalues: np.ndarray  # (points, n), each row sorted

    @property
    def dominant_time_constants(self) -> np.ndarray:
        return dominant_time_constants(self.eigenvalues)

    def summary(self) -> dict[str, Any]:
        """Points, how many are stable, and the fastest and slowest stable points."""
        tau = self.dominant_time_constants
        stable = ~np.isnan(tau)
        out: dict[str, Any] = {
            "axes": [{"path": p, "values": len(v)} for p, v in self.family.axes],
            "points": len(tau), "stable": int(stable.sum()),
            "multilinear": self.family.multilinear,
        }
        if stable.any():
            points = self.family.axes
            shape = tuple(len(v) for _, v in points)
            for key, index in (("fastest", np.nanargmin(tau)), ("slowest_stable",
                                                               np.nanargmax(tau))):
                where = np.unravel_index(int(index), shape)
                out[key] = {"dominant_time_constant": float(tau[index]),
                            "point": {p: float(v[i]) for (p, v), i in zip(points, where,
                                                                         strict=True)}}
        return out

    def write_csv(self, path: str | Path) -> None:
        """One row per point: the axis values, stable, dominant time constant, eigenvalues."""
        from hpct.atomic import atomic_path

        n = self.eigenvalues.shape[1]
        head = [p for p, _ in self.family.axes] + ["stable", "dominant_time_constant"]
        head += [f"eig{i}_{part}" for i in range(n) for part in ("re", "im")]
        tau = self.dominant_time_constants
        grid = np.array([list(p.values()) for p in self.family.points()], float)
        parts = np.empty((len(tau), 2 * n))
        parts[:, 0::2], parts[:, 1::2] = self.eigenvalues.real, self.eigenvalues.imag
        table = np.column_stack([grid, ~np.isnan(tau), tau, parts])
        with atomic_path(Path(path)) as tmp:
            np.savetxt(tmp, table, delimiter=",", header=",".join(head), comments="",
                       fmt="%.17g")


def analyse_grid(config: str | Path, overrides: list[str],
                 axes: list[tuple[str, list[float]]]) -> GridAnalysis:
    """Eigenvalues of the closed loop at every point of the grid, in one batched call."""
    family = grid_matrices(config, overrides, axes)
    return GridAnalysis(family, sorted_eigenvalues(family.matrices))
