"""Speed-up of a CPU-bound sweep with 2 local workers over 1 (goal >= 1.8x).

Runs the same sweep (the two-level point mass over 16 values of rho, 20 s simulated each)
into fresh stores with ``--workers 1`` and ``--workers 2`` and prints both wall times
(worker start-up included) and their ratio. Usage: python benchmarks/bench_sweep.py [RUNS]
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

from hpct.sweep.executors import LocalExecutor
from hpct.sweep.plan import build
from hpct.sweep.runner import run_sweep

CONFIG = Path(__file__).resolve().parent.parent / "configs" / "two_level.yaml"


def timed(workers: int, runs: int, directory: Path) -> float:
    sweep = build(CONFIG, grid=[f"levels.velocity.defaults.kp=linspace(2, 10, {runs})"],
                  sets=["timing.duration=20"])
    t0 = time.perf_counter()
    report = run_sweep(sweep, directory / f"w{workers}.sqlite", LocalExecutor(workers))
    wall = time.perf_counter() - t0
    assert report.ok == runs, f"{report.failed} runs failed"
    return wall


def main() -> None:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 16
    print(f"CPU-bound sweep: {runs} runs of configs/two_level.yaml (20 s simulated each); "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}")
    with tempfile.TemporaryDirectory() as tmp:
        one = timed(1, runs, Path(tmp))
        two = timed(2, runs, Path(tmp))
    print(f"1 worker : {one:7.2f} s  ({one / runs:.3f} s per run)")
    print(f"2 workers: {two:7.2f} s  ({two / runs:.3f} s per run)")
    ratio = one / two
    print(f"speed-up : {ratio:.2f}x  (goal >= 1.8x: {'met' if ratio >= 1.8 else 'NOT met'})")


if __name__ == "__main__":
    main()
