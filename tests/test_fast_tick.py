"""The generated tick (hpct.control.fast) against the general tick, on random hierarchies."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import hpct
from hpct.control import fast
from hpct.control.bank import ControllerBank, Gains
from hpct.control.hierarchy import EntryDrive, Hierarchy, Level, ParamDrive, RoleSwitch
from hpct.control.linkage import JacobianLinkage, Noise, NoiseSpec, StaticLinkage
from hpct.control.perception import RateBlend

KINDS = ("P", "PI", "PID", "mixed")


def _gains(rng: np.random.Generator, n: int, kind: str) -> Gains:
    def pick(values: list[float], p_zero: float = 0.0) -> np.ndarray:
        out = rng.choice(values, size=n)
        return np.where(rng.random(n) < p_zero, 0.0, out)

    kp = pick([0.5, 1.0, 2.0, 7.5], 0.1)
    ki = pick([0.3, 1.0, 4.0], 0.2 if kind == "mixed" else 0.0) if kind != "P" else np.zeros(n)
    kd = pick([0.05, 0.2], 0.3 if kind == "mixed" else 0.0) if kind in ("PID", "mixed") \
        else np.zeros(n)
    d_filter = pick([0.0, 0.01, 0.05])
    limit = pick([0.5, 2.0, np.inf])
    low = np.where(rng.random(n) < 0.3, -np.inf, -limit)
    high = np.where(rng.random(n) < 0.3, np.inf, limit * rng.choice([0.5, 1.0], size=n))
    i_limit = pick([0.2, 1.0, np.inf])
    bias = pick([0.1, -0.3], 0.6)
    ff = pick([0.5, 1.0], 0.6) if rng.random() < 0.5 else None
    return Gains(kp, ki, kd, d_filter, low, high, i_limit, bias, ff)


def _jacobian(shape: tuple[int, int]) -> Callable[[object, object], np.ndarray]:
    """A plant's jacobian stand-in: a new matrix at each evaluation, the same sequence for
    every hierarchy built from one seed."""
    calls = [0]
    grid = np.arange(shape[0] * shape[1], dtype=float).reshape(shape)

    def jacobian(base: object, joints: object) -> np.ndarray:
        calls[0] += 1
        return np.sin(0.7 * grid + 0.3 * calls[0])

    return jacobian


def random_hierarchy(seed: int, fast_path: bool = True) -> tuple[Hierarchy, int]:
    """Levels of 1 to 24 controllers (scalar and vector levels both), P / PI / PID / mixed
    gains with limits, i_limit, filters, bias and feedforward; perceptions of one signal
    (weighted or not) and of several; sparse and dense static linkages, and jacobian ones
    (re-evaluated, some with resampled noise)."""
    rng = np.random.default_rng(seed)
    n_levels = int(rng.integers(1, 6))
    sizes = [int(rng.choice([1, 1, 2, 3, 6, 12, 20, 24])) for _ in range(n_levels)]
    n_base = int(rng.integers(3, 30))
    levels, start = [], 0
    for li, n in enumerate(sizes):
        perception = np.zeros((n, n_base))
        for i in range(n):
            if rng.random() < 0.6:
                perception[i, rng.integers(n_base)] = rng.choice([1.0, -0.5, 2.0])
            else:
                mask = rng.random(n_base) < 0.4
                perception[i, mask] = rng.normal(size=int(mask.sum()))
        link: StaticLinkage | JacobianLinkage | None = None
        if li > 0 and rng.random() < 0.3:  # re-evaluated every tick or every third
            shape = (sizes[li - 1], n)
            noise = Noise(NoiseSpec(scale=0.2, resample=True), shape, rng) \
                if rng.random() < 0.5 else None
            link = JacobianLinkage(_jacobian(shape), [f"b{i}" for i in range(shape[0])],
                                   np.eye(shape[0]), [f"j{i}" for i in range(n)],
                                   int(rng.choice([1, 3])), str(rng.choice(["none", "rows"])),
                                   noise=noise)
        elif li > 0:
            matrix = rng.normal(size=(sizes[li - 1], n))
            matrix[rng.random(matrix.shape) < rng.choice([0.0, 0.5, 0.9])] = 0.0
            if rng.random() < 0.3:
                matrix = np.where(matrix != 0, 1.0, 0.0)
            link = StaticLinkage(matrix)
        bank = ControllerBank(_gains(rng, n, str(rng.choice(KINDS))),
                              float(rng.choice([0.001, 1 / 240, 0.01])))
        levels.append(Level(f"l{li}", bank, perception, link, slice(start, start + n)))
        start += n
    order = rng.permutation(sizes[-1])
    return Hierarchy(levels, order, fast=fast_path), n_base


def run_both(a: Hierarchy, b: Hierarchy, n_base: int, ticks: int, seed: int,
             scale: float = 3.0) -> float:
    """Tick both with the same random signals and references; the largest difference
    (relative above 1) in the commands and in every perception, reference and output."""
    rng = np.random.default_rng(seed)
    worst = 0.0
    n = a.levels[-1].span.stop
    refs = rng.normal(scale=scale, size=(ticks, n))
    for k in range(ticks):
        signals = rng.normal(scale=scale, size=n_base)
        ca, cb = a.tick(signals, refs[k]), b.tick(signals, refs[k])
        for x, y in ((ca, cb), (a.perceptions, b.perceptions), (a.references, b.references),
                     (a.outputs, b.outputs)):
            worst = max(worst, float(np.max(np.abs(x - y) / np.maximum(1.0, np.abs(y)))))
    return worst


@pytest.mark.parametrize("scalar_max", [0, 16, 1000])
def test_fast_tick_equals_general_tick(monkeypatch: pytest.MonkeyPatch,
                                       scalar_max: int) -> None:
    """All-vector, mixed and all-scalar generated ticks, 40 random hierarchies each."""
    monkeypatch.setattr(fast, "SCALAR_MAX", scalar_max)
    for seed in range(40):
        quick, n_base = random_hierarchy(seed)
        general, _ = random_hierarchy(seed, fast_path=False)
        assert run_both(quick, general, n_base, 150, seed) <= 1e-12, seed
        assert quick.fast_source is not None and general.fast_source is None
        quick.reset()  # reset: both start again from zero state, alike
        general.reset()
        assert run_both(quick, general, n_base, 60, seed + 100) <= 1e-12, seed


def _chain(seed: int, fast_path: bool) -> Hierarchy:
    rng = np.random.default_rng(seed)
    levels = []
    for li in range(8):
        perception = np.zeros((1, 8))
        perception[0, li] = 1.0
        link = None if li == 0 else StaticLinkage(np.array([[rng.choice([1.0, 0.7])]]))
        bank = ControllerBank(_gains(rng, 1, str(rng.choice(KINDS))), 0.001)
        levels.append(Level(f"l{li}", bank, perception, link, slice(li, li + 1)))
    return Hierarchy(levels, np.array([0]), fast=fast_path)


def test_single_signal_chains_are_bit_for_bit() -> None:
    """Chains whose perceptions and linkages have one entry each: no sum is regrouped."""
    for seed in range(10):
        assert run_both(_chain(seed, True), _chain(seed, False), 8, 300, seed) == 0.0


def _with_drive(seed: int, fast_path: bool) -> tuple[Hierarchy, int]:
    """The second level's parameters driven by the first's outputs: added to, and (for
    some controllers) set."""
    h, n_base = random_hierarchy(seed, fast_path)
    below, above = h.levels[1], h.levels[0]
    shape = (below.size, above.size)
    rng = np.random.default_rng(seed + 3)
    for name in ("bias_rate", "kp", "reference", "bias", "ki")[seed % 3:seed % 3 + 3]:
        mask = rng.random(below.size) < 0.3
        below.drives[name] = ParamDrive(rng.normal(scale=0.1, size=shape),
                                        rng.normal(scale=0.1, size=shape) * mask[:, None],
                                        mask)
    return h, n_base


def _with_entry_drive(seed: int, fast_path: bool) -> tuple[Hierarchy, int]:
    """Linkage entries under the third level driven from the first level, one added to and
    one set (with a role switch on the same linkage for odd seeds)."""
    h, n_base = random_hierarchy(seed, fast_path)
    top, middle, lower = h.levels[0], h.levels[1], h.levels[2]
    h.levels[2].entry_drives += [EntryDrive(0, 0, 0, 0.5, "add"),
                                 EntryDrive(middle.size - 1, lower.size - 1, top.size - 1,
                                            -1.5, "set")]
    if seed % 2:
        lower.role_switch = RoleSwitch(np.full(lower.size, top.size - 1),
                                       np.ones((middle.size, 1), dtype=bool))
    return h, n_base


def test_driven_parameters_and_linkage_entries_take_the_fast_tick() -> None:
    seeds = [s for s in range(60) if len(random_hierarchy(s)[0].levels) >= 3][:4]
    for seed in seeds:
        quick, n_base = _with_drive(seed, True)
        general, _ = _with_drive(seed, False)
        assert run_both(quick, general, n_base, 50, seed) == 0.0
        assert quick.fast_source is not None and "DRIVEN(LV1" in quick.fast_source
        quick, n_base = _with_entry_drive(seed, True)
        general, _ = _with_entry_drive(seed, False)
        assert run_both(quick, general, n_base, 50, seed) == 0.0
        assert quick.fast_source is not None and "tu[" in quick.fast_source


class _Sequencer(ControllerBank):
    """A bank the generated tick does not write out (as a gait sequencer): it is called."""

    def update(self, r: np.ndarray, y: np.ndarray, **kwargs: object) -> np.ndarray:
        return np.tanh(super().update(r, y)) + 0.1 * r


def _switched(seed: int, fast_path: bool, opaque: bool) -> tuple[Hierarchy, int]:
    """A random hierarchy whose third level's linkage a role switch rewrites from the
    first level's outputs (each column scaled by one of them, or by 1), and whose second
    level is optionally a bank the tick calls."""
    h, n_base = random_hierarchy(seed, fast_path)
    rng = np.random.default_rng(seed + 7)
    top, middle, lower = h.levels[0], h.levels[1], h.levels[2]
    lower.role_switch = RoleSwitch(rng.integers(-1, top.size, size=lower.size),
                                   rng.random((middle.size, 1)) < 0.5)
    if opaque:
        bank = _Sequencer(middle.bank.gains, middle.bank.dt)
        middle.bank = bank
    return h, n_base


@pytest.mark.parametrize("scalar_max", [0, 16])
@pytest.mark.parametrize("opaque", [False, True])
def test_role_switches_and_called_banks_take_the_fast_tick(
        monkeypatch: pytest.MonkeyPatch, scalar_max: int, opaque: bool) -> None:
    """A gait's linkage rewrite and a sequencer level, as the general tick computes them."""
    monkeypatch.setattr(fast, "SCALAR_MAX", scalar_max)
    seeds = [s for s in range(80) if len(random_hierarchy(s)[0].levels) >= 3][:8]
    for seed in seeds:
        quick, n_base = _switched(seed, True, opaque)
        general, _ = _switched(seed, False, opaque)
        assert run_both(quick, general, n_base, 80, seed) <= 1e-12, seed
        assert quick.fast_source is not None and "RS2.apply" in quick.fast_source
        assert ("B1.update" in quick.fast_source) == opaque


def test_shipped_linear_config_takes_the_fast_tick() -> None:
    experiment = hpct.load(Path(__file__).parent.parent / "configs" / "two_level.yaml")
    plant = experiment.build_plant()
    plant.reset(0)
    h = experiment.build_hierarchy(plant, np.random.default_rng(0))
    h.tick(np.zeros(len(experiment.base_signals)), np.zeros(h.levels[-1].span.stop))
    assert h.fast_source is not None and "def tick" in h.fast_source
    plant.close()


def _filtered(seed: int, fast_path: bool) -> tuple[Hierarchy, int]:
    """A random hierarchy whose top level's controllers filter their perceptions."""
    h, n_base = random_hierarchy(seed, fast_path)
    top = h.levels[0]
    g = top.bank.gains
    g.p_filter = np.random.default_rng(seed + 3).choice([0.0, 0.01, 0.05], size=top.size)
    g.p_filter[0] = 0.02
    top.bank = ControllerBank(g, top.bank.dt)
    return h, n_base


def test_filtered_perceptions_take_the_fast_tick() -> None:
    """A level with ``p_filter`` is called (its bank keeps the filter's state)."""
    for seed in range(8):
        quick, n_base = _filtered(seed, True)
        general, _ = _filtered(seed, False)
        assert run_both(quick, general, n_base, 80, seed) <= 1e-12, seed
        assert quick.fast_source is not None and "B0.update" in quick.fast_source
        quick.reset()
        general.reset()
        assert run_both(quick, general, n_base, 40, seed + 100) <= 1e-12, seed


def _blended(seed: int, fast_path: bool, mixed: bool = False) -> tuple[Hierarchy, int]:
    """A random hierarchy whose bottom level blends in other signals' rates (rate_of), of
    one signal each, weighted or not (``mixed``: one blend of two signals)."""
    h, n_base = random_hierarchy(seed, fast_path)
    bottom = h.levels[-1]
    rng = np.random.default_rng(seed + 5)
    rows = np.zeros((bottom.size, n_base))
    rows[np.arange(bottom.size), rng.integers(n_base, size=bottom.size)] = \
        rng.choice([1.0, 1.0, -0.5, 2.0], size=bottom.size)
    tau = rng.choice([0.0, 0.01, 0.05], size=bottom.size)
    tau[0] = 0.02
    if mixed:
        rows[0, :2] += 1.0
    bottom.blend = RateBlend(rows, tau, bottom.bank.dt)
    return h, n_base


@pytest.mark.parametrize("scalar_max", [0, 16, 1000])
def test_blended_perceptions_take_the_fast_tick(monkeypatch: pytest.MonkeyPatch,
                                                scalar_max: int) -> None:
    """A level with rate blends: written out as float statements (a small level; its blends
    of one signal each) or through the blend's ``perceive`` (a wide level, or a blend of
    two signals); the buffer keeps the weighted sums in both ticks, equal bit for bit."""
    monkeypatch.setattr(fast, "SCALAR_MAX", scalar_max)
    for seed in range(8):
        for mixed in (False, True):
            quick, n_base = _blended(seed, True, mixed)
            general, _ = _blended(seed, False, mixed)
            assert run_both(quick, general, n_base, 80, seed) == 0.0, seed
            assert quick.fast_source is not None
            written = fast._scalar(quick.levels[-1].size, quick.levels[-1].bank) and not mixed
            assert ("perceive(" in quick.fast_source) != written
            assert ("XC" in quick.fast_source) == written
            quick.reset()
            general.reset()
            assert run_both(quick, general, n_base, 40, seed + 100) == 0.0, seed
