"""Cart-pole: ``hpct run`` physics steps per second against a hand-written loop.

Both sides drive the same pymunk plant (``configs/pendulum.yaml``: 1 ms physics, 4 ms
control, 24 s with both reference steps and the push) with the same four proportional
controllers, in this one process. The hand loop is what one would write without hpct:
read four signals, four lines of P control (with the bob_x output cap) and three of
bob_vx's rate blend (its velocity corrected by the bob position's differenced rate,
``rate_of``), write the force, step, ``after_tick``. It reproduces the hpct run's bob
trajectory to the last bit, which this script checks, so both sides do the same work.
Runs are interleaved and the best of ``--repeat`` is kept for each side (the machine may
be shared). Goal: ratio >= 0.8 (issue 16; issue 3 asked 0.5). Numbers: docs/performance.md.

    python benchmarks/bench_pendulum.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import hpct
from hpct.experiment import Streams

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "pendulum.yaml"
NAMES = ("bob.x", "bob.vx", "cart.x", "cart.vx")


def hpct_loop() -> tuple[float, int, np.ndarray]:
    """(wall s, physics steps, bob.x per tick) of ``Experiment.run``."""
    experiment = hpct.load(CONFIG)
    start = time.perf_counter()
    result = experiment.run()
    wall = time.perf_counter() - start
    ro = result.rollout
    return wall, int(result.metrics["steps"]), ro.perception[:, ro.index("bob_x")]


def _gain_of(experiment: hpct.experiment.Experiment, name: str, attr: str) -> object:
    for level in experiment.resolved.levels:
        for c in level.controllers:
            if c.name == name:
                return getattr(c, attr)
    raise KeyError(name)


def _gain(experiment: hpct.experiment.Experiment, name: str, attr: str) -> float:
    return float(_gain_of(experiment, name, attr))  # type: ignore[arg-type]


def hand_loop() -> tuple[float, int, np.ndarray]:
    """The same scenario with the controllers written out by hand."""
    experiment = hpct.load(CONFIG)
    r = experiment.resolved
    k0, k1, k2, k3 = (_gain(experiment, n, "kp") for n in ("bob_x", "bob_vx", "lean",
                                                           "cart_vx"))
    cap = _gain(experiment, "bob_x", "high")
    assert _gain_of(experiment, "bob_vx", "rate_of") == "bob.x"  # the blend written below
    dt = r.control_dt
    beta = dt / (_gain(experiment, "bob_vx", "rate_blend") + dt)
    previous = correction = 0.0
    ticks = round(r.model.timing.duration / r.control_dt)
    names = [c.name for lv in r.levels for c in lv.controllers]
    reference = experiment.reference_table(np.arange(ticks) * r.control_dt)[:, names.index("bob_x")]
    streams = Streams.from_seed(experiment.seed)
    schedule = experiment.disturbance_schedule(streams.disturbance)
    plant = experiment.build_plant()
    substeps = r.substeps
    bob = np.empty(ticks)
    force = ("cart.force",)
    command = np.zeros(1)
    start = time.perf_counter()
    plant.reset(streams.plant)
    nxt = 0
    for k in range(ticks):
        while nxt < len(schedule) and schedule[nxt][0] <= k:
            plant.disturb(schedule[nxt][1])
            nxt += 1
        b, bv, c, cv = plant.read(NAMES)
        bob[k] = b
        velocity = min(max(k0 * (reference[k] - b), -cap), cap)   # bob_x
        rate = (b - previous) / dt if k else bv                      # bob_vx's blend
        previous = b
        correction += beta * ((rate - bv) - correction)
        lean = k1 * (velocity - (bv + correction))                   # bob_vx
        cart_velocity = -k2 * (lean - (b - c))                       # lean, linkage -1
        command[0] = k3 * (cart_velocity - cv)                       # cart_vx -> force
        plant.write(force, command)
        for _ in range(substeps):
            plant.step()
        plant.after_tick()
    wall = time.perf_counter() - start
    plant.close()
    return wall, ticks * substeps, bob


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    best_hpct = best_hand = float("inf")
    steps = 0
    for _ in range(args.repeat):
        wall, steps, bob_hpct = hpct_loop()
        best_hpct = min(best_hpct, wall)
        wall, hand_steps, bob_hand = hand_loop()
        best_hand = min(best_hand, wall)
        if hand_steps != steps or not np.array_equal(bob_hpct, bob_hand):
            raise SystemExit("the hand loop did not reproduce the hpct run")
    hpct_rate, hand_rate = steps / best_hpct, steps / best_hand
    print(f"cart-pole, {steps} physics steps per run, best of {args.repeat}")
    print(f"hpct run:   {hpct_rate:10.0f} steps/s  ({best_hpct:.3f} s)")
    print(f"hand loop:  {hand_rate:10.0f} steps/s  ({best_hand:.3f} s)")
    print(f"ratio: {hpct_rate / hand_rate:.2f}  (goal >= 0.8)")


if __name__ == "__main__":
    main()
