"""Wall time of ``hpct validate configs/*.yaml`` (issue 2's claim: under 1 s for all configs).

Runs the installed console script on every shipped config, as a user's shell would
(interpreter start and imports included, compiled modules cached), and prints the best
and the median of ROUNDS runs and the load average before, against the 1 s claim. The
suite checks what validate says and that it imports no physics engine; how fast it is
depends on what else the machine runs, so it is measured here, not in a test.

Usage: python benchmarks/bench_validate.py [ROUNDS]   (default 7)
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CLAIM = 1.0  # s


def main() -> int:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    configs = sorted(str(p) for p in (ROOT / "configs").glob("*.yaml"))
    exe = shutil.which("hpct", path=str(Path(sys.executable).parent)) or "hpct"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    print(f"hpct validate on {len(configs)} configs; {os.cpu_count()} CPUs, load average "
          f"{os.getloadavg()[0]:.2f} before")
    walls = []
    for _ in range(rounds):
        start = time.perf_counter()
        proc = subprocess.run([exe, "validate", *configs], capture_output=True, text=True,
                              cwd=ROOT, env=env)
        walls.append(time.perf_counter() - start)
        if proc.returncode != 0:
            print(proc.stdout + proc.stderr)
            return 1
    best, median = min(walls), statistics.median(walls)
    print(f"best {best:.3f} s, median {median:.3f} s over {rounds} runs "
          f"({1000 * best / len(configs):.1f} ms a config, imports included); "
          f"claim < {CLAIM:.1f} s: {'holds' if best < CLAIM else 'NOT met'}")
    return 0 if best < CLAIM else 1


if __name__ == "__main__":
    raise SystemExit(main())
