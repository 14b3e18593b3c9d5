"""Control-core speed: µs per hierarchy tick, side by side with ``pct`` 0.1.5 when it is
installed (``pip install -e ".[bench]"``), the tick's cost against the hierarchy's size,
and steps/s of a linear-plant run.

Run: python benchmarks/bench_core.py   (or python benchmarks/run.py core)

Each comparison is the min over ROUNDS alternating rounds (pct, then hpct, ...) of the
mean µs per tick over a round. A pct tick sets its perception variables from the signals,
calls every node top-down and collects the bottom outputs; an hpct tick is
``Hierarchy.tick(signals, references)`` (its fast path; "general" is ``fast=False``).
The goals of issue 16 are checked at the end: one that is not reached prints as XFAIL
with the measured ratio, one that is reached as PASS.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import hpct
from hpct.control.bank import ControllerBank, Gains
from hpct.control.hierarchy import Hierarchy, Level
from hpct.control.linkage import StaticLinkage

ROOT = Path(__file__).resolve().parent.parent
ROUNDS = 7
GOALS = {"A": 10.0, "B": 10.0, "48 over 96": 100.0}  # pct / hpct, issue 16


def _gains(n: int, kp: float, ki: float = 0.0, limit: float = np.inf) -> Gains:
    full = lambda v: np.full(n, float(v))  # noqa: E731
    return Gains(full(kp), full(ki), full(0), full(0), full(-limit), full(limit),
                 full(np.inf), full(0))


# ---------------------------------------------------------------- the hierarchies


def chain_spec(levels: int) -> tuple[np.ndarray, list[np.ndarray], list[float]]:
    """Case A and the chains: one P controller (kp 2) per level, each on its own signal."""
    return np.eye(levels), [np.ones((1, 1))] * (levels - 1), [2.0] * levels


def wide_spec(top: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """``top`` controllers over ``2 top``: the top ones perceive random weighted sums of
    ``4 top`` signals, the lower ones one signal each; a random (-1, 0, 1) linkage."""
    rng = np.random.default_rng(seed)
    return rng.normal(size=(top, 4 * top)), rng.choice([-1.0, 0.0, 1.0], size=(top, 2 * top))


def hpct_chain(levels: int, fast: bool = True) -> Hierarchy:
    out = []
    for i in range(levels):
        perception = np.zeros((1, levels))
        perception[0, i] = 1.0
        link = None if i == 0 else StaticLinkage(np.array([[1.0]]))
        out.append(Level(f"l{i}", ControllerBank(_gains(1, 2.0), 0.001), perception, link,
                         slice(i, i + 1)))
    return Hierarchy(out, np.array([0]), fast=fast)


def hpct_wide(top: int, fast: bool = True) -> Hierarchy:
    """Case B is ``hpct_wide(6)``: P controllers, kp 1 above and 5 below."""
    perception, linkage = wide_spec(top)
    upper = Level("body", ControllerBank(_gains(top, 1.0), 1 / 240), perception, None,
                  slice(0, top))
    lower = Level("joints", ControllerBank(_gains(2 * top, 5.0), 1 / 240),
                  np.eye(2 * top, 4 * top, 2 * top), StaticLinkage(linkage),
                  slice(top, 3 * top))
    return Hierarchy([upper, lower], np.arange(2 * top), fast=fast)


def hpct_legs(legs: int, fast: bool = True) -> Hierarchy:
    """A leg's worth of levels: 6 body controllers over 3 foot controllers per leg over 3
    joint controllers per leg (PI, limited); signals: 6 body, 3 angles and 3 rates a leg."""
    rng = np.random.default_rng(legs)
    n = 3 * legs
    base = 6 + 2 * n
    body_p = np.eye(6, base)
    foot_p = np.zeros((n, base))
    for leg in range(legs):
        rows = slice(3 * leg, 3 * leg + 3)
        foot_p[rows, 6 + 3 * leg:6 + 3 * leg + 3] = rng.normal(size=(3, 3))
    joint_p = np.eye(n, base, 6 + n)
    body_link = rng.normal(size=(6, n))
    foot_link = np.kron(np.eye(legs), np.ones((3, 3)))
    levels = [
        Level("body", ControllerBank(_gains(6, 1.5, 0.5), 1 / 240), body_p, None, slice(0, 6)),
        Level("feet", ControllerBank(_gains(n, 3.0), 1 / 240), foot_p,
              StaticLinkage(body_link), slice(6, 6 + n)),
        Level("joints", ControllerBank(_gains(n, 8.0, 1.0, 20.0), 1 / 240), joint_p,
              StaticLinkage(foot_link), slice(6 + n, 6 + 2 * n)),
    ]
    return Hierarchy(levels, np.arange(n), fast=fast)


def pct_network(perceptions: list[np.ndarray], linkages: list[np.ndarray],
                gains: list[float]) -> tuple[list, list, list]:
    """The same hierarchy in pct: (signal variables, nodes top-down, bottom nodes). A
    perception of one signal is that signal's Variable; others are WeightedSums."""
    from pct.functions import Constant, Proportional, Variable, WeightedSum
    from pct.nodes import PCTNode

    n_signals = perceptions[0].shape[1]
    signals = [Variable(value=0.0) for _ in range(n_signals)]
    nodes: list = []
    above: list = []
    for li, (rows, gain) in enumerate(zip(perceptions, gains, strict=True)):
        level = []
        for i, row in enumerate(rows):
            nz = np.flatnonzero(row)
            perception = signals[int(nz[0])] if nz.size == 1 and row[nz[0]] == 1.0 else \
                WeightedSum(weights=row.tolist(), links=signals)
            if li == 0:
                reference = Constant(0.0)
            else:
                reference = WeightedSum(weights=linkages[li - 1][:, i].tolist(),
                                        links=[n.get_function("output") for n in above])
            node = PCTNode(reference=reference, perception=perception,
                           output=Proportional(gain=gain))
            node.build_links()
            level.append(node)
        nodes += level
        above = level
    return signals, nodes, above


def pct_of(case: str) -> tuple[list, list, list]:
    if case == "A":
        p, links, g = chain_spec(4)
        return pct_network([p[i:i + 1] for i in range(4)], links, g)
    top = 6 if case == "B" else int(case.split()[0])
    perception, linkage = wide_spec(top)
    lower = np.eye(2 * top, 4 * top, 2 * top)
    return pct_network([perception, lower], [linkage], [1.0, 5.0])


def hpct_of(case: str, fast: bool = True) -> Hierarchy:
    if case == "A":
        return hpct_chain(4, fast)
    if case == "B":
        return hpct_wide(6, fast)
    return hpct_wide(int(case.split()[0]), fast)


# ---------------------------------------------------------------- timing


def _time(step: Callable[[], object], ticks: int) -> float:
    start = time.perf_counter()
    for _ in range(ticks):
        step()
    return (time.perf_counter() - start) / ticks * 1e6


def hpct_step(h: Hierarchy) -> Callable[[], object]:
    n_signals = h.levels[0].perception.shape[1]
    signals = np.linspace(0.1, 0.9, n_signals)
    refs = np.zeros((1, h.levels[-1].span.stop))
    return lambda: h.tick(signals, refs[0])


def pct_step(net: tuple[list, list, list]) -> Callable[[], object]:
    signals, nodes, bottom = net
    values = np.linspace(0.1, 0.9, len(signals)).tolist()

    def step() -> list[float]:
        for variable, value in zip(signals, values, strict=True):
            variable.value = value
        for node in nodes:
            node()
        return [node.output for node in bottom]

    return step


def side_by_side(steps: dict[str, Callable[[], object]], ticks: dict[str, int]) -> dict:
    """Min over ROUNDS alternating rounds of each step's µs per tick."""
    best = {k: np.inf for k in steps}
    for s in steps.values():
        s()
    for _ in range(ROUNDS):
        for k, s in steps.items():
            best[k] = min(best[k], _time(s, ticks[k]))
    return best


def linear_run_steps_per_s() -> tuple[float, int]:
    experiment = hpct.load(ROOT / "configs" / "two_level.yaml")
    experiment.run()  # warm up
    best = 0.0
    steps = 0
    for _ in range(3):
        result = experiment.run()
        steps = result.metrics["steps"]
        best = max(best, steps / result.metrics["wall_time"])
    return best, steps


def compare() -> dict[str, float]:
    try:
        from importlib.metadata import version

        import pct  # noqa: F401
        pct_version = version("pct")
    except ImportError:
        print("pct is not installed: the side-by-side comparison is skipped "
              "(pip install -e \".[bench]\" installs pct 0.1.5)")
        return {}
    print(f"pct {pct_version} against hpct, µs per tick (min of {ROUNDS} alternating rounds)")
    print(f"{'hierarchy':<34} {'pct':>9} {'hpct':>8} {'general':>8} {'pct/hpct':>9}")
    labels = {"A": "A: 4-level chain, P per level", "B": "B: 6 over 12 (6x12 matrix)",
              "48 over 96": "48 over 96", "96 over 192": "96 over 192"}
    ratios = {}
    for case, label in labels.items():
        h = hpct_of(case)
        g = hpct_of(case, fast=False)
        net = pct_of(case)
        hs, ps = hpct_step(h), pct_step(net)
        n = h.levels[-1].span.stop
        check_equal(h, g, n)
        expected = hs()
        got = ps()
        assert np.allclose(expected, got, rtol=1e-9, atol=1e-9), (case, expected, got)
        ticks_h = 20000 if n < 50 else 5000
        ticks_p = max(20, int(ticks_h * 5 / max(n, 5)))
        best = side_by_side({"pct": ps, "hpct": hs, "general": hpct_step(g)},
                            {"pct": ticks_p, "hpct": ticks_h, "general": ticks_h})
        ratios[case] = best["pct"] / best["hpct"]
        print(f"{label:<34} {best['pct']:9.2f} {best['hpct']:8.2f} {best['general']:8.2f} "
              f"{ratios[case]:8.1f}x")
    return ratios


def check_equal(fast: Hierarchy, general: Hierarchy, n: int) -> None:
    """The benchmark's hierarchies tick alike on both paths (to 1e-12)."""
    rng = np.random.default_rng(3)
    n_signals = fast.levels[0].perception.shape[1]
    for _ in range(50):
        s, r = rng.normal(size=n_signals), rng.normal(size=n)
        a, b = fast.tick(s, r), general.tick(s, r)
        assert np.allclose(a, b, rtol=1e-12, atol=1e-12)
    fast.reset()
    general.reset()


def sizes() -> None:
    print("hpct tick against size, µs per tick (min of rounds; general = fast=False)")
    print(f"{'hierarchy':<34} {'controllers':>11} {'hpct':>8} {'general':>8} {'µs/ctrl':>8}")
    rows: list[tuple[str, Callable[[bool], Hierarchy]]] = []
    rows += [(f"chain of {k} levels", lambda f, k=k: hpct_chain(k, f)) for k in (2, 4, 8, 16)]
    rows += [(f"{k} legs' worth (6 / {3 * k} / {3 * k})", lambda f, k=k: hpct_legs(k, f))
             for k in (4, 8, 16, 32)]
    rows += [("96 over 192", lambda f: hpct_wide(96, f))]
    for label, make in rows:
        h, g = make(True), make(False)
        n = h.levels[-1].span.stop
        check_equal(h, g, n)
        best = side_by_side({"hpct": hpct_step(h), "general": hpct_step(g)},
                            {"hpct": 10000, "general": 10000})
        print(f"{label:<34} {n:>11} {best['hpct']:8.2f} {best['general']:8.2f} "
              f"{best['hpct'] / n:8.3f}")


def breakdown() -> None:
    """Where case A's tick goes: its parts timed alone (the rest is float arithmetic)."""
    import struct

    h = hpct_chain(4)
    step = hpct_step(h)
    step()
    signals, refs = np.linspace(0.1, 0.9, 4), np.zeros(4)
    packer, view = struct.Struct("12d"), memoryview(h.buffer).cast("B")
    index = np.array([8])
    x = 0.5

    def call(a: object, b: object) -> None:
        return None

    parts = {
        "the call (an empty function of two arguments)": lambda: call(signals, refs),
        "reading signals and references (two tolist)": lambda: (signals.tolist(),
                                                                refs.tolist()),
        "writing the 12 values (one struct.pack_into)": lambda: packer.pack_into(
            view, 0, x, x, x, x, x, x, x, x, x, x, x, x),
        "the command array (buffer[index])": lambda: h.buffer[index],
    }
    steps = {"loop": lambda: None, "tick": step, **parts}
    best = side_by_side(steps, dict.fromkeys(steps, 20000))
    best = {k: v - best["loop"] for k, v in best.items()}  # net of the timing loop
    print("case A's hpct tick, part by part (µs, min of rounds, net of the timing loop):")
    print(f"  {'the whole tick':<48} {best['tick']:6.2f}")
    for name in parts:
        print(f"  {name:<48} {best[name]:6.2f}")
    rest = best["tick"] - sum(best[name] for name in parts)
    print(f"  {'the rest (16 float operations, locals)':<48} {rest:6.2f}")


SHIPPED = ["quadruped", "quadruped_walk", "quadruped_trot", "hexapod_walk", "hexapod_food",
           "octopod_walk", "biped2d"]


def shipped(seconds: float = 2.0, rounds: int = 3) -> None:
    """The hierarchy tick of shipped configs in their own closed loop: each config is run
    for ``seconds`` with the generated tick and with the general tick (alternating, min of
    ``rounds``), without its disturbances, timing only ``Hierarchy.tick``; both runs must
    give the same commands."""
    import hpct.experiment as experiment

    print(f"shipped configs: µs per hierarchy tick in a {seconds:g} s run "
          "(min of rounds; general = fast=False)")
    print(f"{'config':<16} {'controllers':>11} {'hpct':>8} {'general':>8} {'general / hpct':>15}")
    build = experiment.Experiment.build_hierarchy
    for name in SHIPPED:
        best = {True: float("inf"), False: float("inf")}
        commands: dict[bool, np.ndarray] = {}
        size = 0
        for _ in range(rounds):
            for fast in (True, False):
                spent = [0.0, 0]

                def timed(self: experiment.Experiment, *args: object,
                          fast: bool = fast, spent: list = spent) -> Hierarchy:
                    h = build(self, *args)
                    h.fast = fast
                    inner = [h.tick]

                    def tick(*tick_args: object) -> object:
                        start = time.perf_counter()
                        out = inner[0](*tick_args)
                        spent[0] += time.perf_counter() - start
                        spent[1] += 1
                        now = h.__dict__.get("tick")
                        if now is not tick:  # the first tick put the generated one in place
                            inner[0] = now
                            h.tick = tick  # type: ignore[method-assign]
                        return out

                    h.tick = tick  # type: ignore[method-assign]
                    return h

                experiment.Experiment.build_hierarchy = timed  # type: ignore[method-assign]
                try:
                    exp = experiment.load(ROOT / "configs" / f"{name}.yaml",
                                          [f"timing.duration={seconds}",
                                           "disturbances=[]"])
                    result = exp.run()
                finally:
                    experiment.Experiment.build_hierarchy = build  # type: ignore[method-assign]
                commands[fast] = result.rollout.command
                size = result.rollout.controller_block.shape[1] // 3
                best[fast] = min(best[fast], 1e6 * spent[0] / max(1, spent[1]))
        if not np.array_equal(commands[True], commands[False]):
            raise AssertionError(f"{name}: the generated tick's commands differ")
        print(f"{name:<16} {size:>11} {best[True]:8.1f} {best[False]:8.1f} "
              f"{best[False] / best[True]:14.2f}x")


def goals(ratios: dict[str, float]) -> None:
    if not ratios:
        return
    print("issue 16 goals (pct / hpct):")
    for case, goal in GOALS.items():
        got = ratios[case]
        status = "PASS" if got >= goal else "XFAIL"
        print(f"  {status}  {case}: >= {goal:.0f}x  (measured {got:.1f}x)")


def main() -> None:
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    ratios = compare()
    breakdown()
    sizes()
    shipped()
    rate, steps = linear_run_steps_per_s()
    print(f"linear plant run (two_level.yaml, {steps} steps): {rate:10.0f} steps/s")
    goals(ratios)


if __name__ == "__main__":
    main()
