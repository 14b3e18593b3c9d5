"""Legged robot: ``hpct run`` physics steps per second against a bare stepSimulation loop.

Both sides use the same standing world (configs/quadruped.yaml started at its target
height): the run executes the whole hierarchy (six body controllers, 3N joint-rate
controllers, the plant's perceptions, torque writes and metrics) every 1/240 s; the bare
loop calls only ``stepSimulation`` on the robot standing on its feet (see
:func:`bare_loop`). Runs are interleaved and the best of ``--repeat`` is kept
for each side (the machine may be shared). A run's time is all of ``Experiment.run``:
building the world, the loop and the final metrics. The "I/O ceiling" column is the
ratio of a loop that also makes, without Python around them, the Bullet calls every plant
of the robot needs each step (read the joints and the base, write the torques): no Python
plant can beat it. Each leg count then gets one
instrumented run split part by part (:func:`breakdown`). Issue 16's goals (ratio >= 0.70
at 4 legs, >= 0.80 at 8) are checked at the end: one reached prints as PASS, one not
reached as XFAIL with the measured ratio (the goal stays).

    python benchmarks/bench_legged.py [--seconds 10] [--repeat 3] [--legs 4 8 12]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "quadruped.yaml"
GOALS = {4: 0.70, 8: 0.80}  # legs: hpct run / bare loop, issue 16 (12 legs: measured)


def overrides(legs: int, seconds: float) -> list[str]:
    return [f"plant.params.body.legs={legs}", "plant.params.body.start_height=0.30",
            f"timing.duration={seconds}"]


def hpct_run(legs: int, seconds: float) -> tuple[float, int, bool]:
    """(wall seconds of Experiment.run, physics steps, stood) for one run."""
    from hpct.experiment import load

    exp = load(CONFIG, overrides(legs, seconds))
    start = time.perf_counter()
    result = exp.run()
    wall = time.perf_counter() - start
    return wall, int(result.metrics["steps"]), not result.metrics["plant"]["fell"]


def bare_loop(legs: int, steps: int, segment: int = 24, io: bool = False) -> float:
    """Wall seconds of ``steps`` bare stepSimulation calls on the same standing world.

    With ``io`` each step also makes the Bullet calls any plant of this robot needs, with
    no Python around them: one ``getJointStates`` of every joint, the base pose, and one
    torque write of every joint (zero torques). That loop is the ceiling of the ratio for
    any Python plant that reads and writes the robot every step.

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
    states, base = pybullet.getJointStates, pybullet.getBasePositionAndOrientation
    motor, torque, zeros = pybullet.setJointMotorControlArray, pybullet.TORQUE_CONTROL, [
        0.0] * len(joints)
    wall, done = 0.0, 0
    while done < steps:
        pybullet.restoreState(saved, physicsClientId=cid)
        n = min(segment, steps - done)
        start = time.perf_counter()
        if io:
            for _ in range(n):
                states(robot, joints, physicsClientId=cid)
                base(robot, physicsClientId=cid)
                motor(robot, joints, torque, forces=zeros, physicsClientId=cid)
                step(physicsClientId=cid)
        else:
            for _ in range(n):
                step(physicsClientId=cid)
        wall += time.perf_counter() - start
        done += n
    plant.close()
    return wall


def breakdown(legs: int, seconds: float) -> dict[str, float]:
    """Microseconds per physics step in one instrumented run (the timers add a little):

    * ``physics``: Bullet's stepSimulation;
    * ``plant``: the plant's own Python and its other Bullet calls (reading the joint and
      base states, the pose, torque writes, ``after_tick``'s checks and metrics);
    * ``hierarchy``: ``Hierarchy.tick`` (the control core, :mod:`hpct.control`);
    * ``loop``: the rest of the run loop (the finiteness check, the rollout's rows);
    * ``setup``: everything of ``Experiment.run`` outside the loop (building the world and
      the hierarchy, closing, the final metrics), spread over the steps.
    """
    import hpct.backends.legged.plant as legged
    import hpct.experiment as experiment
    from hpct.experiment import load

    clock = time.perf_counter
    spent = {"physics": 0.0, "plant": 0.0, "hierarchy": 0.0, "loop": 0.0}
    cls, exp_cls = legged.LeggedPlant, experiment.Experiment
    saved = {name: getattr(cls, name) for name in ("reset", "read", "write", "step",
                                                    "after_tick")}
    saved_exp = {name: getattr(exp_cls, name) for name in ("build_hierarchy", "_loop")}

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

    def build_hierarchy(self: Any, *args: object) -> Any:
        hierarchy = saved_exp["build_hierarchy"](self, *args)
        inner = [hierarchy.tick]

        def tick(*tick_args: object) -> Any:
            start = clock()
            out = inner[0](*tick_args)
            spent["hierarchy"] += clock() - start
            now = hierarchy.__dict__.get("tick")
            if now is not tick:  # the first tick put the generated tick in its place
                inner[0] = now
                hierarchy.tick = tick
            return out

        hierarchy.tick = tick
        return hierarchy

    def loop(self: Any, *args: object) -> Any:
        start = clock()
        out = saved_exp["_loop"](self, *args)
        spent["loop"] += clock() - start
        return out

    try:
        cls.reset = reset  # type: ignore[method-assign]
        for name in ("read", "write", "step", "after_tick"):
            setattr(cls, name, wrap(name))
        exp_cls.build_hierarchy = build_hierarchy  # type: ignore[method-assign]
        exp_cls._loop = loop  # type: ignore[method-assign]
        exp = load(CONFIG, overrides(legs, seconds))
        start = clock()
        steps = int(exp.run().metrics["steps"])
        total = clock() - start
    finally:
        for name, fn in saved.items():
            setattr(cls, name, fn)
        for name, fn in saved_exp.items():
            setattr(exp_cls, name, fn)
    us = 1e6 / steps
    return {"physics": spent["physics"] * us,
            "plant": (spent["plant"] - spent["physics"]) * us,
            "hierarchy": spent["hierarchy"] * us,
            "loop": (spent["loop"] - spent["plant"] - spent["hierarchy"]) * us,
            "setup": (total - spent["loop"]) * us, "total": total * us}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3, help="interleaved repeats, best kept")
    ap.add_argument("--legs", type=int, nargs="+", default=[4, 8, 12])
    args = ap.parse_args()
    print(f"{'legs':>4} {'hpct run steps/s':>17} {'bare steps/s':>13} {'ratio':>6}"
          f" {'I/O ceiling':>11}  stood"
          "   per step (us): physics  plant  hierarchy  loop  setup  total")
    ratios = {}
    for legs in args.legs:
        run_best = bare_best = io_best = float("inf")
        steps, stood = 0, True
        for _ in range(args.repeat):
            wall, steps, ok = hpct_run(legs, args.seconds)
            run_best = min(run_best, wall)
            stood = stood and ok
            bare_best = min(bare_best, bare_loop(legs, steps))
            io_best = min(io_best, bare_loop(legs, steps, io=True))
        run_rate, bare_rate = steps / run_best, steps / bare_best
        ratios[legs] = run_rate / bare_rate
        split = breakdown(legs, args.seconds)
        print(f"{legs:>4} {run_rate:>17.0f} {bare_rate:>13.0f} {ratios[legs]:>6.2f}"
              f" {bare_best / io_best:>11.2f}"
              f"  {stood!s:5}  {split['physics']:>21.1f} {split['plant']:>6.1f}"
              f" {split['hierarchy']:>10.1f} {split['loop']:>5.1f} {split['setup']:>6.1f}"
              f" {split['total']:>6.1f}")
    print("issue 16 goals (hpct run / bare loop):")
    for legs, goal in GOALS.items():
        if legs in ratios:
            status = "PASS" if ratios[legs] >= goal else "XFAIL"
            print(f"  {status}  {legs} legs: >= {goal:.2f}  (measured {ratios[legs]:.2f})")


if __name__ == "__main__":
    main()
