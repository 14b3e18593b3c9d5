"""Legged robot: ``hpct run`` physics steps per second against a bare stepSimulation loop.

Both sides use the same standing world (configs/quadruped.yaml started at its target
height): the run executes the whole hierarchy (six body controllers, 3N joint-rate
controllers, the plant's perceptions, torque writes and metrics) every 1/240 s; the bare
loop calls only ``stepSimulation`` on the robot standing on its feet (see
:func:`bare_loop`). Runs are interleaved and the best of ``--repeat`` is kept
for each side (the machine may be shared). Goal: ratio >= 0.70.

    python benchmarks/bench_legged.py [--seconds 5] [--repeat 3] [--legs 4 6 8]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "quadruped.yaml"


def overrides(legs: int, seconds: float) -> list[str]:
    return [f"plant.params.legs={legs}", "plant.params.start_height=0.30",
            f"timing.duration={seconds}"]


def hpct_run(legs: int, seconds: float) -> tuple[float, int, bool]:
    """(wall seconds of Experiment.run, physics steps, stood) for one run."""
    from hpct.experiment import load

    exp = load(CONFIG, overrides(legs, seconds))
    start = time.perf_counter()
    result = exp.run()
    wall = time.perf_counter() - start
    return wall, int(result.metrics["steps"]), not result.metrics["plant"]["fell"]


def bare_loop(legs: int, steps: int, segment: int = 24) -> float:
    """Wall seconds of ``steps`` bare stepSimulation calls on the same standing world.

    The robot is settled onto its feet by pybullet's position motors, which are then
    switched off (as the plant does); without torques it would sag, so the timed steps run
    in segments of ``segment`` steps (0.1 s), each restarting from the saved standing
    state (restoring is not timed). The contacts are those of the standing robot.
    """
    import pybullet

    from hpct.experiment import load

    exp = load(CONFIG, overrides(legs, 1.0))
    plant = exp.build_plant()
    plant.reset(0)
    cid, robot = plant._cid, plant.robot
    joints = list(range(3 * legs))
    hold = [pybullet.getJointState(robot, j, physicsClientId=cid)[0] for j in joints]
    pybullet.setJointMotorControlArray(robot, joints, pybullet.POSITION_CONTROL,
                                       targetPositions=hold, forces=[60.0] * len(joints),
                                       physicsClientId=cid)
    step = pybullet.stepSimulation
    for _ in range(240):  # settle onto the feet
        step(physicsClientId=cid)
    pybullet.setJointMotorControlArray(robot, joints, pybullet.VELOCITY_CONTROL,
                                       forces=[0.0] * len(joints), physicsClientId=cid)
    saved = pybullet.saveState(physicsClientId=cid)
    wall, done = 0.0, 0
    while done < steps:
        pybullet.restoreState(saved, physicsClientId=cid)
        n = min(segment, steps - done)
        start = time.perf_counter()
        for _ in range(n):
            step(physicsClientId=cid)
        wall += time.perf_counter() - start
        done += n
    plant.close()
    return wall


def breakdown(legs: int, seconds: float) -> dict[str, float]:
    """Microseconds per physics step in one instrumented run: Bullet's stepSimulation, the
    plant's Python (perceptions, torque writes, metrics) and everything else (hierarchy,
    loop, rollout, build and final metrics). The timers add a little to the total."""
    import hpct.backends.pybullet_legged as legged
    from hpct.experiment import load

    clock = time.perf_counter
    spent = {"physics": 0.0, "plant": 0.0}
    cls = legged.LeggedPlant
    saved = {name: getattr(cls, name) for name in ("reset", "read", "write", "step",
                                                    "after_tick")}

    def reset(self: legged.LeggedPlant, seed: int) -> None:
        saved["reset"](self, seed)
        raw = self._step

        def timed(**kw: int) -> None:
            start = clock()
            raw(**kw)
            spent["physics"] += clock() - start

        self._step = timed

    def wrap(name: str) -> Any:
        def call(self: legged.LeggedPlant, *args: object) -> object:
            start = clock()
            out = saved[name](self, *args)
            spent["plant"] += clock() - start
            return out
        return call

    try:
        cls.reset = reset  # type: ignore[method-assign]
        for name in ("read", "write", "step", "after_tick"):
            setattr(cls, name, wrap(name))
        exp = load(CONFIG, overrides(legs, seconds))
        start = clock()
        steps = int(exp.run().metrics["steps"])
        total = clock() - start
    finally:
        for name, fn in saved.items():
            setattr(cls, name, fn)
    plant = spent["plant"] - spent["physics"]
    return {"physics": spent["physics"] / steps * 1e6, "plant": plant / steps * 1e6,
            "rest": (total - spent["plant"]) / steps * 1e6, "total": total / steps * 1e6}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3, help="interleaved repeats, best kept")
    ap.add_argument("--legs", type=int, nargs="+", default=[4, 6, 8])
    args = ap.parse_args()
    print(f"{'legs':>4} {'hpct run steps/s':>17} {'bare steps/s':>13} {'ratio':>6}  stood"
          "   per step (us): physics  plant  rest  total")
    for legs in args.legs:
        run_best, bare_best, steps, stood = float("inf"), float("inf"), 0, True
        for _ in range(args.repeat):
            wall, steps, ok = hpct_run(legs, args.seconds)
            run_best = min(run_best, wall)
            stood = stood and ok
            bare_best = min(bare_best, bare_loop(legs, steps))
        run_rate, bare_rate = steps / run_best, steps / bare_best
        split = breakdown(legs, args.seconds)
        print(f"{legs:>4} {run_rate:>17.0f} {bare_rate:>13.0f} {run_rate / bare_rate:>6.2f}"
              f"  {stood!s:5}  {split['physics']:>21.1f} {split['plant']:>6.1f}"
              f" {split['rest']:>5.1f} {split['total']:>6.1f}")
    print("goal: ratio >= 0.70")


if __name__ == "__main__":
    main()
