"""Trials per minute of `hpct tune` with 2 local workers over 1 (issue 19: goal >= 1.8x).

Runs the same study (tunes/pendulum.yaml: 4 gains, 27 plants per trial, sampler seed 0,
early stopping off so that every trial runs its 27 runs and both studies do the same work)
into fresh stores with 1 and with 2 workers, in ROUNDS alternating rounds (1 then 2, then
2 then 1, ...), and reports the min wall time of each: trials per minute (worker start-up
included) and their ratio. It also prints where the time went: the workers' CPU (cores =
CPU / wall; fewer than 2 for the 2-worker study means the machine, not the pool, was
short) and the study process's own CPU (the sampler, the store), which runs on the same
2 cores as the workers.

The goal is checked at the end: below 1.8x is an expected failure (XFAIL, measured ratio
in XFAIL_REASON; exit 0) until the goal is met, and then XPASS (exit 1: the expected
failure is stale, drop it).

Usage: python benchmarks/bench_tune.py [TRIALS] [ROUNDS]   (default 4 trials, 5 rounds)
"""

from __future__ import annotations

import os
import resource
import sys
import tempfile
import time
from pathlib import Path

from hpct.sweep.executors import LocalExecutor
from hpct.tune.spec import build
from hpct.tune.study import run_study

TUNE = Path(__file__).resolve().parent.parent / "tunes" / "pendulum.yaml"
GOAL = 1.8
# strict expected failure: the measured ratio (docs/tune.md); None once the goal is met
XFAIL_REASON: str | None = None


def _cpu(who: int) -> float:
    r = resource.getrusage(who)
    return r.ru_utime + r.ru_stime


def timed(workers: int, trials: int, store: Path) -> tuple[float, float, float, list[float]]:
    """(wall s, workers' CPU s, study process CPU s, trial values) of one study into a
    fresh store."""
    tune = build(tune_file=TUNE, trials=trials, early_stop=False)
    kids0, self0 = _cpu(resource.RUSAGE_CHILDREN), _cpu(resource.RUSAGE_SELF)
    t0 = time.perf_counter()
    report = run_study(tune, store, LocalExecutor(workers), workers)
    wall = time.perf_counter() - t0
    assert len(report.finished) == trials
    assert all(t.runs_done == 27 for t in report.finished)
    return (wall, _cpu(resource.RUSAGE_CHILDREN) - kids0, _cpu(resource.RUSAGE_SELF) - self0,
            [t.value for t in report.finished])


def check(ratio: float) -> int:
    """The goal as a strict expected failure: 0 if it holds as stated, 1 if not."""
    met = ratio >= GOAL
    if XFAIL_REASON is None:
        print(f"goal >= {GOAL}x: {'met' if met else 'NOT met'}")
        return 0 if met else 1
    if met:
        print(f"XPASS (strict): {ratio:.2f}x >= {GOAL}x; the expected failure "
              f"({XFAIL_REASON}) is stale: remove it")
        return 1
    print(f"XFAIL: {ratio:.2f}x < {GOAL}x ({XFAIL_REASON})")
    return 0


def main() -> int:
    trials = int(sys.argv[1]) if len(sys.argv) > 1 else 4
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    print(f"study tunes/pendulum.yaml, {trials} trials x 27 runs, early stop off, "
          f"{rounds} alternating rounds; {os.cpu_count()} CPUs, load average "
          f"{os.getloadavg()[0]:.2f} before", flush=True)
    best: dict[int, tuple[float, float, float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(rounds):
            for workers in ((1, 2) if r % 2 == 0 else (2, 1)):
                wall, kids, own, _ = timed(workers, trials, Path(tmp) / f"r{r}w{workers}.sqlite")
                print(f"  round {r}, {workers} worker{'s' if workers > 1 else ' '}: "
                      f"{wall:6.2f} s, workers on {kids / wall:.2f} cores", flush=True)
                if workers not in best or wall < best[workers][0]:
                    best[workers] = (wall, kids, own)
    for workers, (wall, kids, own) in sorted(best.items()):
        print(f"{workers} worker{'s' if workers > 1 else ' '}: {wall:6.2f} s wall, "
              f"{trials / wall * 60:5.2f} trials/min; workers' CPU {kids:6.2f} s = "
              f"{kids / wall:.2f} cores, study process {own:5.2f} s = {own / wall:.2f} cores")
    ratio = best[1][0] / best[2][0]
    print(f"speed-up {ratio:.2f}x (min of {rounds} rounds each); load average "
          f"{os.getloadavg()[0]:.2f} after")
    return check(ratio)


if __name__ == "__main__":
    raise SystemExit(main())
