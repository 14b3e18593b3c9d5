"""Legged robot: ``hpct run`` physics steps per second against a bare stepSimulation loop,
standing and walking, with the tick split part by part.

Standing rows (issue 16): configs/quadruped.yaml started at its target height on 4, 8 and
12 legs. Walking rows (issue 30): ``quadruped_trot`` (trot), ``hexapod_walk`` (tripod),
``quadruped_walk`` (crawl) and ``a1_walk`` (the A1's crawl). Each row times, in
alternating rounds (the machine may be shared; the best of ``--rounds`` is kept):

* ``run``: one whole ``Experiment.run`` (building the world, the loop, the final metrics)
  of this checkout, in a fresh process;
* ``prev``: the same run of another checkout (``--against TREE``, e.g. a worktree of the
  commit before), in a fresh process;
* ``bare``: ``stepSimulation`` alone, as many steps, on the row's world standing on its
  feet (see :func:`bare_loop`); ``io``: that loop plus the Bullet calls any plant of the
  robot makes each step (read the joints and the base, write the torques), the ceiling of
  any Python plant.

Then one instrumented run of each checkout is split (:func:`split`: µs per tick after the
first 2.5 s): physics, Bullet I/O, the plant's Python, the hierarchy (of which the
jacobian callback and the gait sequencer) and the loop.

    python benchmarks/bench_legged.py [--rounds 5] [--seconds 10] [--against TREE]
        [--rows trot tripod crawl a1 stand4 stand8 stand12] [--plant]

``--plant`` times only the plant's own work per tick, alone (:func:`plant_tick`), for
each checkout in alternating rounds.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
# row: (config, overrides besides the duration)
ROWS: dict[str, tuple[str, list[str]]] = {
    "trot": ("quadruped_trot", []),
    "tripod": ("hexapod_walk", []),
    "crawl": ("quadruped_walk", []),
    "a1": ("a1_walk", []),
    **{f"stand{n}": ("quadruped", [f"plant.params.body.legs={n}",
                                   "plant.params.body.start_height=0.30"])
       for n in (4, 8, 12)},
}
# issue 30's goals: row -> least run / bare
GOALS = {"trot": 0.40, "tripod": 0.40, "stand4": 0.60, "stand8": 0.70}
PYTHON_GOALS = {"trot": 50.0, "tripod": 70.0}  # µs of hpct Python per walking tick
SPLIT_FROM = 2.5  # s: the split counts the ticks after this
# what a run and the bare loops are timed by: wall time (an idle machine's) or the
# process's CPU time (on a loaded machine, nearer what an idle one's wall time would be)
CLOCKS = {"wall": time.perf_counter, "cpu": time.process_time}
CLOCK = CLOCKS["wall"]
PARTS = ("physics", "bullet_io", "plant", "jacobian", "velocity", "sequencer", "hierarchy_rest",
         "loop")


def overrides(row: str, seconds: float) -> list[str]:
    return [*ROWS[row][1], f"timing.duration={seconds}"]


def config(row: str) -> Path:
    return ROOT / "configs" / f"{ROWS[row][0]}.yaml"


def timed_run(row: str, seconds: float) -> dict[str, Any]:
    """Wall seconds of one ``Experiment.run`` and its physics steps."""
    from hpct.experiment import load

    exp = load(config(row), overrides(row, seconds))
    start = CLOCK()
    result = exp.run()
    wall = CLOCK() - start
    return {"wall": wall, "steps": int(result.metrics["steps"]),
            "fell": bool(result.metrics["plant"]["fell"])}


def bare_loop(row: str, steps: int, segment: int = 24, io: bool = False) -> float:
    """Wall seconds of ``steps`` bare stepSimulation calls on the row's world.

    With ``io`` each step also makes the Bullet calls any plant of this robot needs, with
    no Python around them: one ``getJointStates`` of every joint, the base pose, and one
    torque write of every joint (zero torques).

    The robot is settled onto its feet by pybullet's position motors, which are then
    switched off (as the plant does); without torques it would sag, so the timed steps run
    in segments of ``segment`` steps (0.1 s), each restarting from the saved standing
    state (restoring is not timed). The contacts are those of the standing robot.
    """
    import pybullet

    from hpct.experiment import load

    exp = load(config(row), overrides(row, 1.0))
    plant: Any = exp.build_plant()
    plant.reset(0)
    cid, robot, joints = plant._cid, plant.robot, list(plant.jids)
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
    motor, torque = pybullet.setJointMotorControlArray, pybullet.TORQUE_CONTROL
    zeros = [0.0] * len(joints)
    wall, done = 0.0, 0
    while done < steps:
        pybullet.restoreState(saved, physicsClientId=cid)
        n = min(segment, steps - done)
        start = CLOCK()
        if io:
            for _ in range(n):
                states(robot, joints, physicsClientId=cid)
                base(robot, physicsClientId=cid)
                motor(robot, joints, torque, forces=zeros, physicsClientId=cid)
                step(physicsClientId=cid)
        else:
            for _ in range(n):
                step(physicsClientId=cid)
        wall += CLOCK() - start
        done += n
    plant.close()
    return wall


IO_CALLS = ("_states", "_base", "_vel", "_contacts", "_motor", "_force")


class Split:
    """Timers wrapped around the plant's, the hierarchy's and the sequencer's methods for
    one run (see :func:`split`); counted from the first tick after ``SPLIT_FROM`` s."""

    def __init__(self, end: float) -> None:
        self.end = end  # s: the run's last tick
        self.spent = dict.fromkeys(("physics", "bullet_io", "plant_all", "jacobian",
                                    "velocity", "sequencer", "hierarchy"), 0.0)
        self.mark: dict[str, Any] = {}
        self.patched: list[tuple[Any, str, Any]] = []

    def patch(self, owner: Any, name: str, make: Any) -> None:
        self.patched.append((owner, name, owner.__dict__.get(name)))
        setattr(owner, name, make(getattr(owner, name)))

    def restore(self) -> None:
        for owner, name, old in reversed(self.patched):
            if old is None:
                delattr(owner, name)  # it was inherited
            else:
                setattr(owner, name, old)

    def counting(self, key: str) -> Any:
        spent, clock = self.spent, time.perf_counter

        def make(fn: Any) -> Any:
            def call(*args: Any, **kw: Any) -> Any:
                start = clock()
                out = fn(*args, **kw)
                spent[key] += clock() - start
                return out
            return call
        return make

    def reset(self, fn: Any) -> Any:
        def call(plant: Any, seed: int) -> None:
            fn(plant, seed)
            plant._step = self.counting("physics")(plant._step)
            for name in IO_CALLS:
                plant.__dict__[name] = self.counting("bullet_io")(plant.__dict__[name])
        return call

    def after_tick(self, fn: Any) -> Any:
        timed, mark = self.counting("plant_all")(fn), self.mark

        def call(plant: Any) -> None:
            timed(plant)
            if plant.time >= SPLIT_FROM:
                if "first" not in mark:
                    mark["first"] = (time.perf_counter(), time.process_time(),
                                     dict(self.spent))
                    mark["ticks"] = -1
                mark["ticks"] += 1
                if plant.time >= self.end - 1e-9:
                    mark["last"] = (time.perf_counter(), time.process_time(),
                                    dict(self.spent))
        return call

    def build_hierarchy(self, fn: Any) -> Any:
        spent = self.spent

        def call(exp: Any, *args: Any) -> Any:
            h = fn(exp, *args)
            inner = [h.tick]

            def tick(*a: Any) -> Any:
                start = time.perf_counter()
                out = inner[0](*a)
                spent["hierarchy"] += time.perf_counter() - start
                if h.__dict__.get("tick") is not tick:  # the generated tick took its place
                    inner[0] = h.__dict__["tick"]
                    h.tick = tick
                return out
            h.tick = tick
            return h
        return call

    def result(self) -> dict[str, float]:
        (t0, c0, s0), (t1, c1, s1) = self.mark["first"], self.mark["last"]
        n = self.mark["ticks"]
        d = {k: (s1[k] - s0[k]) * 1e6 / n for k in s0}
        whole = (t1 - t0) * 1e6 / n
        out = {"physics": d["physics"], "bullet_io": d["bullet_io"],
               "plant": d["plant_all"] - d["physics"] - d["bullet_io"],
               "jacobian": d["jacobian"], "velocity": d["velocity"],
               "sequencer": d["sequencer"],
               "hierarchy_rest": d["hierarchy"] - d["jacobian"] - d["velocity"]
               - d["sequencer"]}
        out["loop"] = whole - sum(out.values())
        out["whole"] = whole
        # the process's CPU time over the same ticks: each part scaled by it (time taken
        # by other processes falls on each part in proportion to its length)
        out["whole_cpu"] = (c1 - c0) * 1e6 / n
        return out


def split(row: str, seconds: float) -> dict[str, float]:
    """µs per tick over the ticks after ``SPLIT_FROM`` s of one instrumented run (the
    timers add a little to each part):

    * ``physics``: Bullet's stepSimulation; ``bullet_io``: the plant's other Bullet calls
      (joint and base states, contact points, torque writes);
    * ``plant``: the plant's own Python (read, write, step and after_tick, less the two
      above);
    * ``jacobian``: the plant's jacobian callback, called by the hierarchy's jacobian
      linkage; ``velocity``: its ``body_rates`` callback, called by the velocity rows;
      ``sequencer``: the gait sequencer's update; ``hierarchy_rest``: the rest of
      ``Hierarchy.tick``;
    * ``loop``: the rest of the run loop; ``whole``: the loop's wall time per tick;
      ``whole_cpu``: the process's CPU time per tick over the same ticks.
    """
    import hpct.backends.legged.plant as legged
    from hpct.experiment import Experiment, load

    timers, cls = Split(seconds), legged.LeggedPlant
    try:
        timers.patch(cls, "reset", timers.reset)
        for name in ("read", "write", "step"):
            timers.patch(cls, name, timers.counting("plant_all"))
        timers.patch(cls, "after_tick", timers.after_tick)
        timers.patch(cls, "jacobian", timers.counting("jacobian"))
        timers.patch(cls, "body_rates", timers.counting("velocity"))
        timers.patch(Experiment, "build_hierarchy", timers.build_hierarchy)
        try:
            from hpct.control.gait.sequencer import GaitSequencer
            timers.patch(GaitSequencer, "update", timers.counting("sequencer"))
        except ImportError:  # the sequencer moved: counted in the hierarchy's rest
            pass
        load(config(row), overrides(row, seconds)).run()
    finally:
        timers.restore()
    return timers.result()


def plant_tick(row: str, seconds: float) -> dict[str, Any]:
    """The plant's own work per tick, alone: CPU µs of ``after_tick`` (the refresh and
    its checks), ``read``, the jacobian linkages' update and ``write``, repeated on the
    state the run reached at 3 s (min of 7 x 1000), and of its Bullet I/O calls alone;
    and (``linkage``) the hierarchy's linkages evaluated from the plant (jacobian and
    velocity rows) with a gait's role switch, alone on the same state."""
    import hpct

    sim = hpct.Simulation(str(config(row)), overrides=overrides(row, max(seconds, 4.0)))
    while sim.tick_index < round(3.0 / sim.dt):
        sim.step()
    plant: Any = sim.plant
    hierarchy: Any = sim.hierarchy
    names, actuators = sim._names, tuple(sim.actuators)
    command = sim.rollout.command[sim.tick_index - 1]
    links = [lv.linkage for lv in hierarchy.levels
             if hasattr(getattr(lv, "linkage", None), "jacobian")]

    def tick() -> None:
        plant._fresh = False
        plant.after_tick()
        plant.read(names)
        for link in links:
            link.update(0)
        plant.write(actuators, command)

    levels = hierarchy.levels
    dynamic = [(lv, hierarchy.outputs[levels[li - 2].span] if li >= 2 else None)
               for li, lv in enumerate(levels)
               if type(lv.linkage).__name__ not in ("StaticLinkage", "NoneType")]

    def linkage() -> None:
        plant._fresh = True
        for lv, two_up in dynamic:
            lv.linkage.update(0)
            if lv.role_switch is not None:
                lv.role_switch.apply(lv.linkage.matrix, two_up)

    def io() -> None:
        cid, robot = plant._cid, plant.robot
        plant._states(robot, plant.jids, physicsClientId=cid)
        plant._base(robot, physicsClientId=cid)
        plant._contacts(robot, physicsClientId=cid)
        plant._motor(robot, plant.jids, plant._torque_mode, forces=plant._torque_list,
                     physicsClientId=cid)

    out = {}
    for key, fn in (("tick", tick), ("io", io), ("linkage", linkage)):
        best = math.inf
        for _ in range(7):
            start = time.process_time()
            for _ in range(1000):
                fn()
            best = min(best, (time.process_time() - start) * 1e3)
        out[key] = best
    sim.close()
    return out


def plant_rows(args: argparse.Namespace) -> None:
    """``--plant``: :func:`plant_tick` of each row, this checkout and ``--against``
    alternating, best of ``--rounds``."""
    trees = {"this": ROOT, **({"prev": args.against} if args.against else {})}
    for row in args.rows:
        best: dict[str, dict[str, float]] = {}
        for _ in range(args.rounds):
            for key, tree in trees.items():
                got = in_tree(tree, "plant", row, args.seconds)
                if got["tick"] < best.get(key, {"tick": math.inf})["tick"]:
                    best[key] = got
        line = "  ".join(f"{key} {b['tick']:.1f} µs (Bullet I/O {b['io']:.1f}, linkages "
                         f"{b['linkage']:.1f})" for key, b in best.items())
        if "prev" in best:
            line += f"  this/prev {best['this']['tick'] / best['prev']['tick']:.2f}"
        print(f"{row:>7} plant per tick: {line}", flush=True)


def in_tree(tree: Path, what: str, row: str, seconds: float) -> dict[str, Any]:
    """``timed_run`` or ``split`` of ``row`` by checkout ``tree``'s hpct, in a fresh
    process (this script's functions, that checkout's package)."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    clock = next(k for k, v in CLOCKS.items() if v is CLOCK)
    out = subprocess.run([sys.executable, __file__, "--worker", what, row, str(seconds),
                          clock], env=env, capture_output=True, text=True, check=True)
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def scaled(s: dict[str, float]) -> dict[str, float]:
    """A split's parts scaled to its CPU time per tick (see :meth:`Split.result`)."""
    k = s["whole_cpu"] / s["whole"]
    return {p: s[p] * k for p in (*PARTS, "whole")}


def measure(row: str, args: argparse.Namespace) -> dict[str, Any]:
    """Alternating rounds of this checkout's run, the other's (``--against``), the bare
    loop, the I/O loop and each checkout's split; best of each (the split: the round of
    least CPU time per tick)."""
    trees = {"run": ROOT, **({"prev": args.against} if args.against else {})}
    best: dict[str, Any] = {}
    steps, fell = 0, False
    for _ in range(args.rounds):
        for key, tree in trees.items():
            run = in_tree(tree, "run", row, args.seconds)
            steps, fell = run["steps"], fell or (run["fell"] and key == "run")
            best[key] = min(best.get(key, float("inf")), run["wall"])
            s = in_tree(tree, "split", row, args.seconds)
            if s["whole_cpu"] < best.get(f"{key}_split", {"whole_cpu": math.inf})["whole_cpu"]:
                best[f"{key}_split"] = s
        best["bare"] = min(best.get("bare", float("inf")), bare_loop(row, steps))
        best["io"] = min(best.get("io", float("inf")), bare_loop(row, steps, io=True))
    return {"row": row, "steps": steps, "fell": fell, **best}


def report(m: dict[str, Any]) -> None:
    us = 1e6 / m["steps"]
    line = (f"{m['row']:>7} {ROWS[m['row']][0]:>15} run {m['run'] * us:6.1f} µs"
            f"  bare {m['bare'] * us:5.1f}  run/bare {m['bare'] / m['run']:.3f}"
            f"  I/O ceiling {m['bare'] / m['io']:.3f}")
    if "prev" in m:
        line += (f"  prev {m['prev'] * us:6.1f} µs (run/bare {m['bare'] / m['prev']:.3f},"
                 f" prev/run {m['prev'] / m['run']:.2f}x)")
    print(line + ("  FELL" if m["fell"] else ""))
    for key in ("run_split", "prev_split"):
        if key in m:
            s = scaled(m[key])
            python = s["whole"] - s["physics"] - s["bullet_io"]
            print(f"{'':>8}{key:>10}: " + "  ".join(f"{p} {s[p]:.1f}" for p in PARTS)
                  + f"  whole {s['whole']:.1f}  hpct Python {python:.1f}")


def goals(results: dict[str, dict[str, Any]]) -> None:
    print("issue 30 goals:")
    for row, goal in GOALS.items():
        if row in results:
            ratio = results[row]["bare"] / results[row]["run"]
            status = "PASS" if ratio >= goal else "XFAIL"
            print(f"  {status}  {row}: run/bare >= {goal:.2f}  (measured {ratio:.3f})")
    for row, goal in PYTHON_GOALS.items():
        if row in results:
            s = scaled(results[row]["run_split"])
            python = s["whole"] - s["physics"] - s["bullet_io"]
            status = "PASS" if python <= goal else "XFAIL"
            print(f"  {status}  {row}: hpct Python per tick <= {goal:.0f} µs  (measured "
                  f"{python:.1f}, of which the plant {s['plant']:.1f})")


def main() -> None:
    global CLOCK
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        what, row, seconds = sys.argv[2], sys.argv[3], float(sys.argv[4])
        CLOCK = CLOCKS[sys.argv[5]]
        fn = {"run": timed_run, "split": split, "plant": plant_tick}[what]
        print(json.dumps(fn(row, seconds)))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--rounds", "--repeat", type=int, default=5,
                    help="alternating rounds, best kept")
    ap.add_argument("--against", type=Path, default=None,
                    help="another checkout to time side by side (e.g. the commit before)")
    ap.add_argument("--rows", nargs="+", default=list(ROWS), choices=list(ROWS))
    ap.add_argument("--plant", action="store_true",
                    help="only the plant's own work per tick, alone (plant_tick)")
    ap.add_argument("--json", type=Path, default=None, help="also write the results here")
    ap.add_argument("--clock", choices=list(CLOCKS), default="wall",
                    help="time runs and loops by wall time or by the process's CPU time")
    args = ap.parse_args()
    CLOCK = CLOCKS[args.clock]
    if args.plant:
        plant_rows(args)
        return
    results = {}
    for row in args.rows:
        results[row] = measure(row, args)
        report(results[row])
    goals(results)
    if args.json:
        args.json.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
