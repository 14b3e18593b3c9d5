"""Speed-up of a CPU-bound sweep with 2 local workers over 1 (goal >= 1.8x).

Runs the same sweep (the two-level point mass over 16 values of rho, 40 s simulated each)
into fresh stores with 1 and with 2 workers and prints both wall times (worker start-up
included) and their ratio. It also prints the CPU time the workers used and the cores
that amounts to (CPU / wall): on a machine shared with other jobs, fewer than 2 cores for
the 2-worker sweep means the speed-up was limited by the competition, not the pool.

Usage: python benchmarks/bench_sweep.py [RUNS] [REPEATS]  (best of REPEATS, default 1)
"""

from __future__ import annotations

import os
import resource
import sys
import tempfile
import time
from pathlib import Path

from hpct.sweep.executors import LocalExecutor
from hpct.sweep.plan import build
from hpct.sweep.runner import run_sweep

CONFIG = Path(__file__).resolve().parent.parent / "configs" / "two_level.yaml"


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(workers: int, runs: int, store: Path) -> tuple[float, float]:
    """(wall s, worker CPU s) of one full sweep into a fresh store."""
    sweep = build(CONFIG, grid=[f"levels.velocity.defaults.kp=linspace(2, 10, {runs})"],
                  sets=["timing.duration=40"])
    cpu0 = _children_cpu()
    t0 = time.perf_counter()
    report = run_sweep(sweep, store, LocalExecutor(workers))
    wall = time.perf_counter() - t0
    assert report.ok == runs, f"{report.failed} runs failed"
    return wall, _children_cpu() - cpu0


def main() -> None:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 16
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    print(f"CPU-bound sweep: {runs} runs of configs/two_level.yaml (40 s simulated each); "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} before")
    best: dict[int, tuple[float, float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(repeats):
            for workers in (1, 2):
                wall, cpu = timed(workers, runs, Path(tmp) / f"r{rep}w{workers}.sqlite")
                if workers not in best or wall < best[workers][0]:
                    best[workers] = (wall, cpu)
    for workers, (wall, cpu) in sorted(best.items()):
        print(f"{workers} worker{'s' if workers > 1 else ' '}: {wall:7.2f} s wall "
              f"({wall / runs:.3f} s per run), workers' CPU {cpu:6.2f} s = "
              f"{cpu / wall:.2f} cores")
    ratio = best[1][0] / best[2][0]
    print(f"speed-up : {ratio:.2f}x  (goal >= 1.8x: {'met' if ratio >= 1.8 else 'NOT met'}); "
          f"load average {os.getloadavg()[0]:.2f} after")


if __name__ == "__main__":
    main()
