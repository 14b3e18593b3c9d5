"""What ``--report`` adds to a run: ``hpct run pendulum`` against ``hpct run pendulum
--report DIR --no-report-video`` (the 24 s pendulum, no video), as whole commands.

Both are timed as the user waits for them (process start to exit, the import of hpct
included); runs are interleaved and the best of ``--repeat`` is kept for each (the machine
may be shared). The report writes metrics.json, trace.npz, run.json, diagram.svg (graphviz's
dot, started before the run so it draws while the plant runs) and report.html.
Goal: the report adds at most 20 % to the run's wall time.

    python benchmarks/bench_report.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HPCT = [str(Path(sys.executable).with_name("hpct"))]  # the installed command
GOAL = 0.20


def timed(args: list[str]) -> tuple[float, float]:
    """(command wall s, the run's own wall_time s from its metrics)."""
    start = time.perf_counter()
    done = subprocess.run([*HPCT, *args, "--json"], capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"hpct {' '.join(args)} failed: {done.stderr}")
    return wall, float(json.loads(done.stdout)["wall_time"])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    if shutil.which("dot") is None:
        print("note: graphviz's dot is not installed; the report is made without a diagram")
    plain, report, sim_plain, sim_report = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            w, s = timed(["run", "pendulum"])
            plain.append(w)
            sim_plain.append(s)
            w, s = timed(["run", "pendulum", "--report", str(Path(tmp) / f"r{i}"),
                          "--no-report-video"])
            report.append(w)
            sim_report.append(s)
    base, with_report = min(plain), min(report)
    extra = with_report - base
    print(f"hpct run pendulum:                   {base:.3f} s (best of {args.repeat}; "
          f"the simulation itself {min(sim_plain):.3f} s)")
    print(f"  ... --report DIR --no-report-video: {with_report:.3f} s (simulation "
          f"{min(sim_report):.3f} s)")
    print(f"report overhead: {extra:.3f} s = {100 * extra / base:.1f} % of the run "
          f"(goal <= {100 * GOAL:.0f} %)")
    return 0 if extra <= GOAL * base else 1


if __name__ == "__main__":
    raise SystemExit(main())
