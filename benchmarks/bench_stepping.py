"""A run stepped by hand against ``hpct run``'s loop: µs per control tick (issue 28: at
most 10 % more).

Run: python benchmarks/bench_stepping.py [--rounds 7] [--only loop]
(``--only loop`` times the whole-run loop alone, so another checkout's loop can be timed
by the same script: ``PYTHONPATH=OTHER python benchmarks/bench_stepping.py --only loop``.)

Each case is timed in alternating rounds; a round is one whole run from building the plant
to the metrics: ``Experiment.run()`` (the loop of ``hpct run``), ``Simulation.step()``
until done then ``result()``, and the split tick a Gymnasium policy uses (``observe()``,
then ``act()``). The best round of each is kept (the machine may be shared).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import hpct

CASES = [("pendulum", ["timing.duration=10"]), ("quadruped", ["timing.duration=2"])]


def by_loop(name: str, overrides: list[str]) -> int:
    experiment = hpct.load(name, overrides)
    result = experiment.run()
    return round(result.metrics["sim_time"] / experiment.resolved.control_dt)


def by_step(name: str, overrides: list[str]) -> int:
    sim = hpct.Simulation(name, overrides=overrides)
    while not sim.done:
        sim.step()
    sim.result()
    sim.close()
    return sim.ticks


def by_split(name: str, overrides: list[str]) -> int:
    sim = hpct.Simulation(name, overrides=overrides)
    while not sim.done:
        sim.observe()
        sim.act()
    sim.result()
    sim.close()
    return sim.ticks


def best(fn: Callable[[str, list[str]], int], name: str, overrides: list[str]) -> float:
    started = time.perf_counter()
    ticks = fn(name, overrides)
    return 1e6 * (time.perf_counter() - started) / ticks


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--only", choices=["loop"], default=None)
    args = parser.parse_args()
    ways: dict[str, Callable[[str, list[str]], int]] = {"hpct run loop": by_loop}
    if args.only is None:
        ways |= {"step()": by_step, "observe()+act()": by_split}
    for name, overrides in CASES:
        for fn in ways.values():
            fn(name, overrides)  # warm up: imports, world caches
        times: dict[str, list[float]] = {w: [] for w in ways}
        for _ in range(args.rounds):
            for way, fn in ways.items():
                times[way].append(best(fn, name, overrides))
        base = min(times["hpct run loop"])
        parts = [f"{way} {min(t):.1f} us/tick ({min(t) / base:.3f}x)"
                 for way, t in times.items()]
        print(f"{name} {' '.join(overrides)}: " + "; ".join(parts), flush=True)


if __name__ == "__main__":
    main()
