"""Batched linear analysis (issue 16, point 4): 10^5 eigen-analysis points of
``configs/two_level.yaml`` (claim: <= 1 s) and ``hpct analyze --locus`` of 1000 points
(claim: <= 0.5 s), against the point-by-point analysis they replace.

In-process times are best of ROUNDS after one warm-up (imports and the first config parse
excluded); the command is timed whole, and ``hpct --version`` beside it shows how much of
that is the interpreter starting and importing the CLI.

Usage: python benchmarks/bench_analysis.py [ROUNDS]   (default 5)
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "configs" / "two_level.yaml"
RHO = "levels.velocity.defaults.kp"
KX = "levels.position.controllers.x.kp"


def _best(fn: object, rounds: int) -> float:
    times = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        fn()  # type: ignore[operator]
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> int:
    from hpct.analysis import analyse, analyse_grid, root_locus

    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    print(f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} before")
    rho = [0.5 + 9.5 * i / 999 for i in range(1000)]
    kx = [0.1 + 1.9 * i / 99 for i in range(100)]
    analyse_grid(CONFIG, [], [(RHO, rho[:10]), (KX, kx[:10])])  # warm-up
    grid = _best(lambda: analyse_grid(CONFIG, [], [(RHO, rho), (KX, kx)]), rounds)
    locus = _best(lambda: root_locus(CONFIG, [], RHO, rho), rounds)
    one = _best(lambda: [analyse(CONFIG, [f"{RHO}={v!r}"]) for v in rho[:50]], 1) / 50
    print(f"10^5 grid points (1000 x 100), batched: {grid:.3f} s (claim <= 1 s: "
          f"{'holds' if grid <= 1.0 else 'NOT met'}); point by point they would take "
          f"{one * 1e5:.0f} s ({1e3 * one:.2f} ms a point, measured on 50)")
    print(f"root locus of 1000 points, in process: {locus:.3f} s (point by point "
          f"{one * 1000:.2f} s)")
    exe = shutil.which("hpct", path=str(Path(sys.executable).parent)) or "hpct"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    command = [exe, "analyze", str(CONFIG), "--locus", f"{RHO}=0.5:10:1000"]
    walls, starts = [], []
    for _ in range(rounds):  # alternating, so both see the same machine
        t0 = time.perf_counter()
        subprocess.run(command, capture_output=True, check=True, env=env)
        walls.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        subprocess.run([exe, "--version"], capture_output=True, check=True, env=env)
        starts.append(time.perf_counter() - t0)
    wall, start = min(walls), min(starts)
    print(f"`hpct analyze --locus ...:1000` whole command: {wall:.3f} s, of which starting "
          f"hpct (`hpct --version`) {start:.3f} s: {wall - start:.3f} s for the locus "
          f"(claim <= 0.5 s: {'holds' if wall <= 0.5 else 'NOT met'} for the whole command, "
          f"{'holds' if wall - start <= 0.5 else 'NOT met'} after start-up)")
    return 0 if grid <= 1.0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
