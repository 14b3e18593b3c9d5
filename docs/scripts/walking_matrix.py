"""The walking acceptance matrix of docs/results/walking.md: each walking config at every
commanded speed (ramped over 4 s from the start of walking), backwards, sideways and
turning in place, 60 s runs; prints a markdown table and writes the numbers as JSON.

    python docs/scripts/walking_matrix.py OUT.json [--duration 60] [--only CONFIG ...]
    python docs/scripts/walking_matrix.py --table OUT.json [OUT2.json ...]   # the table
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import hpct

ROOT = Path(__file__).resolve().parents[2]
TOP = {"hexapod_walk": 0.8, "quadruped_trot": 0.8, "octopod_walk": 0.8,
       "quadruped_walk": 0.3, "a1_walk": 1.0}
TURN = {"hexapod_walk": 150.0, "quadruped_trot": 90.0, "quadruped_walk": 90.0,
        "octopod_walk": 90.0, "a1_walk": 90.0}  # deg/s goals of issue 26


def ramp(value: float) -> str:
    return f"{{waypoints: [[2.0, 0.0], [6.0, {value}]]}}"


def cases(config: str) -> list[tuple[str, list[str]]]:
    top = TOP[config]
    speeds = sorted({0.0, 0.1, 0.25, 0.4, round(0.8 * top, 3), top})
    out = [(f"vx {v:g}", [f"references.vx={ramp(v)}"]) for v in speeds if v <= top]
    back = -min(0.4, top)
    out.append((f"vx {back:g}", [f"references.vx={ramp(back)}"]))
    out.append(("vy 0.2", ["references.vx=0.0", f"references.vy={ramp(0.2)}"]))
    w = math.radians(TURN[config])
    out.append((f"yaw_rate {TURN[config]:g} deg/s",
                ["references.vx=0.0", f"references.yaw_rate={ramp(round(w, 4))}"]))
    return out


KEYS = ("fell", "mean_vx", "mean_vy", "mean_yaw_rate_deg", "distance", "lateral_drift",
        "max_rel_tilt_deg", "centroid_drift", "touchdown_error")


def run(config: str, sets: list[str], duration: float, seed: int | None = None,
        keys: tuple[str, ...] = KEYS) -> dict[str, object]:
    """One run of a shipped config with ``sets``: its status and plant metrics ``keys``."""
    result = hpct.load(ROOT / "configs" / f"{config}.yaml", seed=seed,
                       overrides=[*sets, f"timing.duration={duration}"]).run()
    p = result.metrics["plant"]
    return {"status": result.metrics["status"], **{k: p.get(k) for k in keys}}


def table(paths: list[str]) -> str:
    """The markdown table of the rows in ``paths`` (JSON written by a run of this script)."""
    lines = ["| config | command | fell | mean_vx | mean_vy | yaw rate deg/s | max tilt deg "
             "| drift / distance | centroid drift m |", "|---" * 9 + "|"]
    for path in paths:
        for r in json.loads(Path(path).read_text()):
            dist = r["distance"] or 0.0
            straight = dist > 0.5 and r["case"].startswith("vx")
            drift = f"{100 * r['lateral_drift'] / dist:.1f} %" if straight else "-"
            turning = r["case"].startswith("yaw")
            lines.append(
                f"| `{r['config']}` | {r['case']} | {'yes' if r['fell'] else 'no'} "
                f"| {r['mean_vx']:+.3f} | {r['mean_vy']:+.3f} | {r['mean_yaw_rate_deg']:+.1f} "
                f"| {r['max_rel_tilt_deg']:.1f} | {'-' if turning else drift} "
                f"| {r['centroid_drift']:.3f} |" if turning else
                f"| `{r['config']}` | {r['case']} | {'yes' if r['fell'] else 'no'} "
                f"| {r['mean_vx']:+.3f} | {r['mean_vy']:+.3f} | {r['mean_yaw_rate_deg']:+.1f} "
                f"| {r['max_rel_tilt_deg']:.1f} | {drift} | - |")
    return "\n".join(lines)


def main() -> int:
    if sys.argv[1:2] == ["--table"]:
        print(table(sys.argv[2:]))
        return 0
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--only", nargs="*", default=list(TOP))
    a = ap.parse_args()
    rows = []
    for config in a.only:
        for label, sets in cases(config):
            row = {"config": config, "case": label, "set": sets,
                   **run(config, sets, a.duration)}
            rows.append(row)
            print(json.dumps(row), flush=True)
            Path(a.out).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
