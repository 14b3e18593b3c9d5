"""Runs on a reused pybullet world against runs on a fresh build (issue 16, point 3).

Run: python docs/scripts/check_world_reuse.py [--duration S] [CONFIG ...]
     (CONFIG: a name in configs/; default every pybullet config)

For each config whose world is reused (see hpct.backends.legged.world): run it on a fresh
build (``HPCT_WORLD_REUSE=0``); then, in the same process with reuse on, run it knocked
over (a velocity kick at 0.5 s: the world is left with the robot fallen, far from its
start, in contact) and run it again on the world that left. The metrics (wall time
aside) and the whole trace of the last run must equal the fresh run's. Configs whose
world is never reused (rough ground, stairs, URDF robots) are listed as such. Exits 1 if
any differs.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

import hpct
from hpct.backends.legged.world import ENV, WORLDS
from hpct.config.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]
KICK = "disturbances=[{kind: velocity, target: body, at: 0.5, value: [4.0, 3.0, 1.5]}]"


def run(config: Path, overrides: list[str], reuse: bool) -> tuple[str, Any]:
    os.environ[ENV] = "1" if reuse else "0"
    result = hpct.load(config, overrides=overrides).run()
    metrics = dict(result.metrics)
    metrics.pop("wall_time")
    return json.dumps(metrics, sort_keys=True, default=str), result.rollout


def reused(config: Path) -> bool:
    experiment = hpct.load(config)
    if experiment.resolved.spec.backend != "pybullet":
        return False
    plant = experiment.build_plant()
    plant.scheduled = frozenset(d.kind for d in experiment.resolved.model.disturbances)
    os.environ[ENV] = "1"
    return plant._world_key(experiment.seed) is not None  # type: ignore[attr-defined]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="*")
    ap.add_argument("--duration", type=float, default=3.0)
    args = ap.parse_args()
    paths = [ROOT / "configs" / f"{c.removesuffix('.yaml')}.yaml" for c in args.configs] \
        or sorted((ROOT / "configs").glob("*.yaml"))
    bad = same_n = never = 0
    for path in paths:
        experiment = hpct.load(path)
        if experiment.resolved.spec.backend != "pybullet":
            continue
        if not reused(path):
            print(f"{path.stem:32s} world never reused (built afresh every run)")
            never += 1
            continue
        duration = [f"timing.duration={args.duration:g}"]
        try:
            hpct.load(path, overrides=duration)
        except ConfigError:  # an event of its own after that: its whole duration
            duration = [f"timing.duration={experiment.resolved.model.timing.duration:g}"]
        fresh = run(path, duration, reuse=False)
        WORLDS.clear()
        hits = WORLDS.hits
        run(path, [*duration, KICK], reuse=True)
        again = run(path, duration, reuse=True)
        same = again[0] == fresh[0] and all(
            np.array_equal(getattr(again[1], k), getattr(fresh[1], k))
            for k in ("recorded", "command", "controller_block"))
        took = WORLDS.hits - hits == 1
        bad += not same
        same_n += same
        print(f"{path.stem:32s} {'same' if same else 'DIFFERENT'} as a fresh build"
              + ("" if took else " (the knocked-over run changed the world: not reused)"),
              flush=True)
    print(f"{same_n} configs run on a reused world as on a fresh build, {bad} differ; "
          f"{never} never reuse their world")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
