"""Sweep throughput: scaling over workers, and runs per second of a legged sweep.

Two parts (both by default):

``--scaling``: the same CPU-bound sweep (the two-level point mass over 16 values of
``kp``, 40 s simulated each) into fresh stores with 1 and with 2 local workers; both wall
times (worker start-up included), their ratio (goal >= 1.8x), and the CPU the workers used
as cores (CPU / wall: fewer than 2 for the 2-worker sweep means the machine's other jobs
limited it, not the pool).

``--reuse``: issue 16's acceptance 5, 200 runs of ``configs/quadruped.yaml`` at 2 s each
(20 values of the height controller's kp x 10 height references) on 2 workers, in
alternating rounds of ``fresh`` (``HPCT_WORLD_REUSE=0``: every run builds its world) and
``reuse`` (a worker restores the world the previous run left), and with ``--base DIR``
also ``base``: the same sweep run by the hpct source tree in DIR (e.g. a checkout of the
commit before, ``git archive COMMIT | tar -x -C DIR``). Each mode of a round is a fresh
process; its wall time is ``run_sweep``'s (the workers' start-up included). It prints runs
per second (best of the rounds), each round's ratio, the workers' CPU per run, and a digest
of every run's metrics (wall times left out): equal digests are identical results. With
``--base`` the goal (>= 1.5x base's runs per second) is checked: XFAIL while it is not
reached (see ``XFAIL``); it exits 1 if the digests differ or the check is FAIL or XPASS.

Usage: python benchmarks/bench_sweep.py [--scaling] [--reuse] [--runs N] [--rounds K]
                                        [--workers W] [--base DIR]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
TWO_LEVEL = ROOT / "configs" / "two_level.yaml"
QUADRUPED = ROOT / "configs" / "quadruped.yaml"
GOAL = 1.5  # issue 16, acceptance 5: legged sweep runs per second against a28e8bf's
# a strict xfail's reason while the goal is not reached (a PASS while one is set is
# reported as XPASS and exits 1); met since the merge of world reuse with the plant's
# per-tick work (docs/performance.md, "World reuse and the legged sweep")
XFAIL: str | None = None


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


# --------------------------------------------------------------------------- scaling


def timed(workers: int, runs: int, store: Path) -> tuple[float, float]:
    """(wall s, worker CPU s) of one full two-level sweep into a fresh store."""
    from hpct.sweep.executors import LocalExecutor
    from hpct.sweep.plan import build
    from hpct.sweep.runner import run_sweep

    sweep = build(TWO_LEVEL, grid=[f"levels.velocity.defaults.kp=linspace(2, 10, {runs})"],
                  sets=["timing.duration=40"])
    cpu0 = _children_cpu()
    t0 = time.perf_counter()
    report = run_sweep(sweep, store, LocalExecutor(workers))
    wall = time.perf_counter() - t0
    assert report.ok == runs, f"{report.failed} runs failed"
    return wall, _children_cpu() - cpu0


def scaling(runs: int, repeats: int) -> None:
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


# --------------------------------------------------------------------------- reuse


def legged_sweep(runs: int, workers: int) -> dict[str, Any]:
    """One legged sweep in this process (the child of a round): wall, runs/s, digest."""
    t_start = time.perf_counter()
    from hpct.sweep.executors import LocalExecutor
    from hpct.sweep.plan import build
    from hpct.sweep.runner import run_sweep
    from hpct.sweep.store import Store

    refs = max(1, runs // 20)
    kps = runs // refs
    sweep = build(QUADRUPED, grid=[
        f"levels.body.controllers.height.kp=linspace(16, 24, {kps})",
        f"references.height=linspace(0.27, 0.31, {refs})"], sets=["timing.duration=2"])
    with tempfile.TemporaryDirectory() as tmp:
        store_path = Path(tmp) / "bench.sqlite"
        cpu0 = _children_cpu()
        t0 = time.perf_counter()
        report = run_sweep(sweep, store_path, LocalExecutor(workers))
        wall = time.perf_counter() - t0
        cpu = _children_cpu() - cpu0  # the workers' (joined when the sweep ends)
        with Store(store_path, create=False) as store:
            rows = store.runs()
    lines = []
    in_runs = sum(row.wall_time or 0.0 for row in rows)
    for row in rows:
        metrics = dict(row.metrics or {})
        metrics.pop("wall_time", None)
        lines.append(json.dumps([row.point, row.seed, row.status, metrics], sort_keys=True))
    digest = hashlib.sha256("\n".join(sorted(lines)).encode()).hexdigest()[:16]
    import hpct

    return {"runs": len(sweep.runs), "ok": report.ok, "wall": wall, "in_runs": in_runs, "cpu": cpu,
            "process": time.perf_counter() - t_start, "digest": digest,
            "hpct": str(Path(hpct.__file__).parent.parent)}


def reuse(runs: int, rounds: int, workers: int, base: Path | None) -> None:
    modes = (["base"] if base is not None else []) + ["fresh", "reuse"]
    print(f"legged sweep: {runs} runs of configs/quadruped.yaml (2 s simulated each) on "
          f"{workers} workers, {rounds} alternating rounds of {', '.join(modes)}; "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} before")
    best: dict[str, dict[str, Any]] = {}
    digests: dict[str, set[str]] = {m: set() for m in modes}
    runs_of: dict[str, list[dict[str, Any]]] = {m: [] for m in modes}
    for rnd in range(rounds):
        for mode in modes:
            env = dict(os.environ, HPCT_WORLD_REUSE="0" if mode != "reuse" else "1")
            env["PYTHONPATH"] = str(base if mode == "base" else ROOT)  # not the installed
            with tempfile.NamedTemporaryFile(suffix=".json") as out:
                subprocess.run([sys.executable, __file__, "--child", out.name, "--runs",
                                str(runs), "--workers", str(workers)], env=env, check=True,
                               cwd=str(base if mode == "base" else ROOT))
                result = json.loads(Path(out.name).read_text())
            assert result["ok"] == result["runs"], f"{mode}: runs failed"
            digests[mode].add(str(result["digest"]))
            runs_of[mode].append(result)
            per_run, cpu = (1e3 * result[k] / result["runs"] for k in ("in_runs", "cpu"))
            print(f"  round {rnd + 1} {mode:5s}: {result['wall']:6.2f} s "
                  f"({result['runs'] / result['wall']:5.2f} runs/s; a run {per_run:5.1f} ms "
                  f"in a worker, workers' CPU {cpu:5.1f} ms a run), digest "
                  f"{result['digest']}, hpct from {result['hpct']}", flush=True)
            if mode not in best or result["wall"] < best[mode]["wall"]:
                best[mode] = result
    print("best of the rounds:")
    for mode in modes:
        r = best[mode]
        low = min(1e3 * x["cpu"] / x["runs"] for x in runs_of[mode])
        print(f"  {mode:5s}: {r['wall']:6.2f} s wall, {r['runs'] / r['wall']:5.2f} runs/s "
              f"(the whole process {r['process']:.2f} s); workers' CPU {low:5.1f} ms a run "
              "(least of the rounds)")
    ref = "base" if base is not None else "fresh"
    ratio = best[ref]["wall"] / best["reuse"]["wall"]
    same = len(set().union(*digests.values())) == 1
    by_round = [x["wall"] / y["wall"] for x, y in zip(runs_of[ref], runs_of["reuse"], strict=True)]
    print(f"reuse / {ref}: {ratio:.2f}x runs per second (round by round: "
          f"{', '.join(f'{x:.2f}' for x in by_round)}); results "
          f"{'identical' if same else 'DIFFERENT'} across modes and rounds; "
          f"load average {os.getloadavg()[0]:.2f} after")
    if not same:
        print("FAIL: the runs' metrics differ between modes or rounds")
        raise SystemExit(1)
    if "fresh" in best and ref != "fresh":
        print(f"reuse / fresh: {best['fresh']['wall'] / best['reuse']['wall']:.2f}x "
              "(the world build's share)")
    if base is None:
        return
    print("issue 16 goal (runs per second of the sweep against a28e8bf's):")
    met = ratio >= GOAL
    status = ("XPASS" if met else "XFAIL") if XFAIL else ("PASS" if met else "FAIL")
    print(f"  {status}  reuse / {ref} >= {GOAL}x (measured {ratio:.2f}x)"
          + (f"; xfail: {XFAIL}" if XFAIL else ""))
    if status in ("XPASS", "FAIL"):  # strict: a reached goal drops its xfail
        raise SystemExit(1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scaling", action="store_true", help="only the 1-vs-2-worker part")
    ap.add_argument("--reuse", action="store_true", help="only the legged runs/s part")
    ap.add_argument("--runs", type=int, default=None, help="runs (16 scaling, 200 reuse)")
    ap.add_argument("--rounds", type=int, default=1, help="rounds / repeats (best of)")
    ap.add_argument("--workers", type=int, default=2, help="reuse: workers")
    ap.add_argument("--base", type=Path, default=None, help="reuse: also this hpct tree")
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        result = legged_sweep(args.runs, args.workers)
        Path(args.child).write_text(json.dumps(result))
        return
    both = not (args.scaling or args.reuse)
    if args.scaling or both:
        scaling(args.runs or 16, args.rounds)
    if args.reuse or both:
        reuse(args.runs or 200, args.rounds, args.workers,
              None if args.base is None else args.base.resolve())


if __name__ == "__main__":
    main()
