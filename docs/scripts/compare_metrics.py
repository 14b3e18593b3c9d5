"""Every metric of shipped configs, from two checkouts, compared (issue 16: to 1e-9).

Run (one simulation at a time):
    python docs/scripts/compare_metrics.py run TREE OUT.json   # TREE: a checkout's root
    python docs/scripts/compare_metrics.py run TREE OUT.json --all-legged
    python docs/scripts/compare_metrics.py run TREE OUT.json --only quadruped_trot,hexapod_walk
    python docs/scripts/compare_metrics.py diff BEFORE.json AFTER.json

``run`` runs ``hpct run CONFIG --json`` with TREE's ``hpct`` package for every
non-legged config at its own duration and for LEGGED (with ``--all-legged``: every legged
config) at ``timing.duration=5`` (LATE: longer, past their disturbances); ``--only`` runs
the named configs alone (a subset while iterating; ``diff`` reports the others not run).
``diff`` compares every numeric leaf but the wall-clock ones to 1e-9 (relative above 1).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
LEGGED = ["quadruped", "quadruped_walk", "hexapod_walk", "octopod_walk", "quadruped_trot"]
LATE = {"hexapod_walk_leg_loss": 12, "quadruped_leg_loss_push": 8}  # s: past their events
WALL = {"wall_time", "steps_per_s", "realtime_factor"}
# import hpct from TREE (argv[1]), ahead of an editable install of another checkout
LAUNCH = ("import sys\n"
          "sys.meta_path = [f for f in sys.meta_path if 'editable' not in repr(f).lower()]\n"
          "sys.path.insert(0, sys.argv.pop(1))\n")


def configs(all_legged: bool = False) -> list[tuple[str, list[str]]]:
    out = []
    for path in sorted((ROOT / "configs").glob("*.yaml")):
        name = path.stem
        legged = name.startswith(("quadruped", "hexapod", "octopod"))
        if legged and name not in LEGGED and not all_legged:
            continue
        seconds = LATE.get(name, 5)
        out.append((name, ["--set", f"timing.duration={seconds}"] if legged else []))
    return out


def run(tree: str, out: str, all_legged: bool = False, only: set[str] | None = None) -> None:
    results = {}
    main = LAUNCH + "sys.argv[0] = 'hpct'\nfrom hpct.__main__ import main\nmain()\n"
    for name, extra in configs(all_legged or only is not None):
        if only is not None and name not in only:
            continue
        cmd = [sys.executable, "-c", main, tree, "run",
               str(ROOT / "configs" / f"{name}.yaml"), "--json", *extra]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        try:
            results[name] = {"metrics": json.loads(proc.stdout)}
        except json.JSONDecodeError:
            results[name] = {"error": proc.stdout[-500:] + proc.stderr[-500:]}
        print(name, "ok" if "metrics" in results[name] else "error", flush=True)
    Path(out).write_text(json.dumps(results, indent=1))


def leaves(value: object, path: str = "") -> dict[str, object]:
    if isinstance(value, dict):
        out: dict[str, object] = {}
        for k, v in value.items():
            if k not in WALL:
                out.update(leaves(v, f"{path}.{k}" if path else str(k)))
        return out
    if isinstance(value, list):
        out = {}
        for i, v in enumerate(value):
            out.update(leaves(v, f"{path}[{i}]"))
        return out
    return {path: value}


def diff(before: str, after: str) -> int:
    a, b = json.loads(Path(before).read_text()), json.loads(Path(after).read_text())
    bad = 0
    for name in a:
        if name not in b:  # e.g. BEFORE made with --all-legged, AFTER without
            print(f"{name:32s} not run in {after}")
            continue
        la, lb = leaves(a[name].get("metrics", a[name])), leaves(b[name].get("metrics", b[name]))
        worst = 0.0
        for key in la.keys() | lb.keys():
            x, y = la.get(key), lb.get(key)
            if isinstance(x, float | int) and isinstance(y, float | int) \
                    and not isinstance(x, bool):
                worst = max(worst, abs(x - y) / max(1.0, abs(x)))
            elif x != y:
                worst = float("inf")
                print(f"  {name}: {key}: {x!r} != {y!r}")
        ok = worst <= 1e-9
        bad += not ok
        print(f"{name:32s} leaves={len(la):4d} "
              f"max diff {worst:.1e} {'ok' if ok else 'DIFFERS'}")
    return 1 if bad else 0


if __name__ == "__main__":
    if sys.argv[1] == "run":
        rest = sys.argv[4:]
        picked = set(rest[rest.index("--only") + 1].split(",")) if "--only" in rest else None
        run(sys.argv[2], sys.argv[3], "--all-legged" in rest, picked)
    else:
        raise SystemExit(diff(sys.argv[2], sys.argv[3]))
