"""The terrain rows of docs/results/walking.md (issue 26, acceptance 4): the general walking
configs, changing only ``plant.params.terrain`` (and the command), on rough ground, slopes,
stairs and under kicks; 60 s runs, the command ramped over 4 s from the start of walking.

    python docs/scripts/walking_terrain.py OUT.json [--duration 60] [--seeds 0 ...] [--only C ...]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from walking_matrix import ramp, run  # the same runs as the speed matrix

COMMAND = {"hexapod_walk": 0.4, "quadruped_trot": 0.4, "quadruped_walk": 0.2}
KEYS = ("fell", "mean_vx", "max_rel_tilt_deg", "climbed", "stairs_cleared", "slope_cleared",
        "lateral_drift")
KICKS = ("disturbances=[{kind: velocity, target: body, "
         "random: {every: 3.0, magnitude: 0.5, axes: [0, 1], start: 3.0}}]")


def terrains() -> list[tuple[str, list[str]]]:
    out = [(f"rough +-{a * 100:g} cm", [f"plant.params.terrain={{kind: rough, amplitude: {a}, "
                                         "cell: 0.15, size: 60.0}"]) for a in (0.04, 0.05)]
    out += [(f"slope {d:+g} deg", [f"plant.params.terrain={{kind: slope, angle_deg: {d}, "
                                   "run_in: 1.5, length: 6.0, landing: 30.0}"])
            for d in (10, -10)]
    for riser in (0.04, 0.06, 0.08):
        for way in ("up", "down"):
            out.append((f"stairs {riser * 100:g} cm {way}", [
                f"plant.params.terrain={{kind: stairs, riser: {riser}, tread: 0.3, count: 5, "
                f"direction: {way}" + (", landing: 30.0}" if way == "up" else "}"),
                "metrics.plant_window=[2.0, null]"]))
    out.append(("kicks 0.5 m/s every 3 s", [KICKS]))
    return out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--seeds", type=int, nargs="*", default=[0])
    ap.add_argument("--only", nargs="*", default=list(COMMAND))
    a = ap.parse_args()
    rows = []
    for config in a.only:
        v = COMMAND[config]
        for label, sets in terrains():
            for seed in a.seeds:
                command = f"references.vx={ramp(v)}"
                row = {"config": config, "case": label, "seed": seed, "command": v,
                       "set": [command, *sets],
                       **run(config, [command, *sets], a.duration, seed, KEYS)}
                rows.append(row)
                print(json.dumps(row), flush=True)
                Path(a.out).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
