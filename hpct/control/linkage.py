"""Linkages: how a level's outputs become the references of the level below.

``r_lower = L.T @ o_upper`` with ``L`` of shape (n_upper, n_lower). A static linkage is a
fixed matrix (identity, explicit or generated), perturbed once by its seeded noise. A
jacobian linkage re-evaluates ``L[i, j] = d(upper perception i)/d(joint of lower j)`` from
the plant every ``update_every`` ticks; a velocity linkage, the joint rates that move a
legged body at a unit velocity over its planted feet (the inverse direction: resolved rate).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

JacobianFn = Callable[[Sequence[str], Sequence[str]], np.ndarray]
RatesFn = Callable[[Sequence[str], Sequence[str], float], np.ndarray]


@dataclass(frozen=True)
class NoiseSpec:
    replace: int | None = None
    scale: float | None = None
    additive: float | None = None
    resample: bool = False


class Noise:
    """Seeded perturbation; factors are drawn once unless ``resample``."""

    def __init__(self, spec: NoiseSpec | None, shape: tuple[int, int],
                 rng: np.random.Generator) -> None:
        self.spec = spec or NoiseSpec()
        self.shape = shape
        self.rng = rng
        self._draw()

    def _draw(self) -> None:
        s, n = self.spec, self.shape[0] * self.shape[1]
        self.factor = (1.0 + self.rng.uniform(-s.scale, s.scale, self.shape)) if s.scale \
            else None
        self.offset = self.rng.normal(0.0, s.additive, self.shape) if s.additive else None
        self.replaced: tuple[np.ndarray, ...] | None
        if s.replace:
            flat = self.rng.choice(n, size=s.replace, replace=False)
            self.replaced = np.unravel_index(flat, self.shape)
            self.values = self.rng.uniform(-1.0, 1.0, s.replace)
        else:
            self.replaced = None

    @property
    def active(self) -> bool:
        return self.factor is not None or self.offset is not None or self.replaced is not None

    def apply(self, matrix: np.ndarray, fresh: bool = False) -> np.ndarray:
        if fresh and self.spec.resample:
            self._draw()
        out = matrix.copy()
        if self.factor is not None:
            out *= self.factor
        if self.offset is not None:
            out += self.offset
        if self.replaced is not None:
            out[self.replaced] = self.values
        return out


class StaticLinkage:
    def __init__(self, matrix: np.ndarray, noise: Noise | None = None) -> None:
        self.nominal = np.asarray(matrix, dtype=float)
        self.matrix = noise.apply(self.nominal) if noise and noise.active else self.nominal.copy()

    def update(self, tick: int) -> None:
        """Static: nothing to do."""


class JacobianLinkage:
    """Rows: upper perceptions as weights over base kinematic names; columns: joints."""

    def __init__(self, jacobian: JacobianFn, base: Sequence[str], weights: np.ndarray,
                 joints: Sequence[str], every: int = 1, normalize: str = "none",
                 frozen: bool = False, noise: Noise | None = None) -> None:
        self.jacobian = jacobian
        self.base = tuple(base)
        self.weights = weights  # (n_upper, n_base)
        self.joints = tuple(joints)  # one coordinate per lower controller
        self.every = every
        self.normalize = normalize
        self.frozen = frozen
        self.noise = noise if noise and noise.active else None
        self.matrix = np.zeros((weights.shape[0], len(self.joints)))
        self.evaluations = 0
        # one row per base name (a walking robot's foot rows): the plant's matrix as it is
        self._identity = weights.shape[0] == weights.shape[1] and bool(
            np.array_equal(weights, np.eye(weights.shape[0])))

    def update(self, tick: int) -> None:
        if (self.frozen and self.evaluations) or tick % self.every:
            return
        raw = np.array(self.jacobian(self.base, self.joints), dtype=float)  # own copy
        if not self._identity:
            raw = self.weights @ raw
        if self.normalize == "rows":
            scale = np.max(np.abs(raw), axis=1, keepdims=True)
            raw = raw / np.where(scale > 0, scale, 1.0)
        elif self.normalize == "max":
            scale = float(np.max(np.abs(raw)))
            raw = raw / (scale if scale > 0 else 1.0)
        self.matrix = self.noise.apply(raw, fresh=True) if self.noise else raw
        self.evaluations += 1


class VelocityLinkage:
    """Rows of joint rates that move a legged body at a unit rate of each upper perception
    over feet that stay put (the plant's ``body_rates``, damped resolved rate), evaluated
    every ``every`` ticks."""

    def __init__(self, rates: RatesFn, perceptions: Sequence[str], joints: Sequence[str],
                 every: int = 1, damping: float = 0.05) -> None:
        self.rates = rates
        self.perceptions = tuple(perceptions)
        self.joints = tuple(joints)
        self.every = every
        self.damping = damping
        self.matrix = np.zeros((len(self.perceptions), len(self.joints)))
        self.evaluations = 0

    def update(self, tick: int) -> None:
        if tick % self.every:
            return
        self.matrix = np.array(self.rates(self.perceptions, self.joints, self.damping),
                               dtype=float)
        self.evaluations += 1


class PartialJacobianLinkage:
    """A static matrix some of whose rows come from linkages evaluated from the plant (a
    walking robot's foot rows from a jacobian linkage, its body velocity rows from a
    velocity linkage, beside its patterned rows). ``rows, part``: the rows ``part``
    fills; further pairs in ``more``."""

    def __init__(self, static: np.ndarray, rows: Sequence[int],
                 jacobian: JacobianLinkage | VelocityLinkage,
                 *more: tuple[Sequence[int], JacobianLinkage | VelocityLinkage]) -> None:
        self.matrix = np.asarray(static, dtype=float).copy()
        self.parts = [(_rows(r), p) for r, p in ((rows, jacobian), *more)]
        self._seen = [-1] * len(self.parts)

    def update(self, tick: int) -> None:
        for k, (rows, part) in enumerate(self.parts):
            part.update(tick)
            if part.evaluations != self._seen[k]:
                self._seen[k] = part.evaluations
                self.matrix[rows] = part.matrix


def _rows(rows: Sequence[int]) -> np.ndarray | slice:
    """Row indexes as a slice when they are consecutive (a cheaper assignment)."""
    index = np.asarray(rows, dtype=int)
    if index.size and bool((np.diff(index) == 1).all()):
        return slice(int(index[0]), int(index[-1]) + 1)
    return index


Linkage = StaticLinkage | JacobianLinkage | VelocityLinkage | PartialJacobianLinkage


def dependent_rows(matrix: np.ndarray, tol: float = 1e-9) -> list[tuple[int, ...]]:
    """Sets of rows of a static linkage that are linearly dependent.

    Pairs of non-zero rows that are multiples of each other come first (two upper
    controllers acting on the same combination of lower ones); then, if the rank is still
    short, the rows that take part in one remaining null-space combination. All-zero rows
    are left out: such a controller drives something other than the linkage (a gait
    parameter) or nothing.
    """
    m = np.asarray(matrix, dtype=float)
    live = [i for i in range(m.shape[0]) if np.abs(m[i]).max(initial=0.0) > tol]
    found: list[tuple[int, ...]] = []
    unit = {i: m[i] / np.linalg.norm(m[i]) for i in live}
    paired: set[int] = set()
    for a_pos, a in enumerate(live):
        for b in live[a_pos + 1:]:
            if abs(abs(float(unit[a] @ unit[b])) - 1.0) < tol:
                found.append((a, b))
                paired.add(b)
    rest = [i for i in live if i not in paired]
    if rest and np.linalg.matrix_rank(m[rest], tol=tol * max(1.0, np.abs(m).max())) < len(rest):
        _, _, vt = np.linalg.svd(m[rest].T)
        coeffs = vt[-1]
        found.append(tuple(i for i, c in zip(rest, coeffs, strict=True) if abs(c) > 1e-6))
    return found
