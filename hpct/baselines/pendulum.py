"""HPCT vs LQR on the pymunk cart-pole: the same plant, the same scenario, two controllers.

The HPCT side is ``configs/pendulum.yaml`` run by :func:`hpct.load`. The LQR side is a
discrete-time full-state feedback ``F = -K (x - x_ref)`` on (cart.x, cart.vx, pole.angle,
pole.rate), designed with scipy from the plant's linearisation about upright at the
nominal parameters, and run in a loop that mirrors the experiment's: same physics and
control steps, same reference table, same disturbance schedule, same force clip. With
``x_ref = (r, 0, 0, 0)`` the bob comes to rest over the cart at ``r``.

Every number of :func:`compare` is measured from one of these runs; mismatch ranges are
the outermost bob-mass and rod-length factors (gains unchanged) that a walk outward from
1 reached with every run on the way surviving.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np

from hpct import packaged
from hpct.baselines import Step, stepped

TITLE = ("Cart-pole (configs/pendulum.yaml): HPCT vs LQR; mismatch factors tried "
         "2^(k/2), |k| <= 12 (--quick: 2^k, |k| <= 4)")
CONFIG = packaged.folder("configs") / "pendulum.yaml"
STATE = ("cart.x", "cart.vx", "pole.angle", "pole.rate")
BOB = "bob_x"
# Bryson's rule: 1 m of cart error, 0.25 rad of pole angle and max_force of push cost alike
LQR_Q = np.diag([1.0, 0.0, 1.0 / 0.25**2, 0.0])
LQR_R_FORCE = 1.0  # R = LQR_R_FORCE / max_force**2
PARAMS = ("bob_mass", "rod_length")


# ----------------------------------------------------------------------------- design


def linearise(params: Any) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the cart-pole about upright; state (cart.x, cart.vx, angle, rate).

    From the Lagrangian of a cart (mass M) and a pole (mass m, centre of gravity l from
    the pivot, moment I about it, J = I + m l^2): (M + m) x'' + m l a'' = F and
    m l x'' + J a'' = m g l a, with a positive towards +x.
    """
    from hpct.backends.pymunk_cartpole import pole_properties

    m, arm, inertia = pole_properties(params)
    mass = np.array([[params.cart_mass + m, m * arm], [m * arm, inertia + m * arm * arm]])
    inv = np.linalg.inv(mass)
    A = np.zeros((4, 4))
    A[0, 1] = A[2, 3] = 1.0
    A[[1, 3], 2] = inv @ np.array([0.0, m * params.gravity * arm])
    B = np.zeros((4, 1))
    B[[1, 3], 0] = inv @ np.array([1.0, 0.0])
    return A, B


def lqr_gain(params: Any, control_dt: float) -> np.ndarray:
    """Discrete LQR gain K (1 x 4) for a zero-order hold at ``control_dt``."""
    from scipy.linalg import expm, solve_discrete_are

    A, B = linearise(params)
    n = A.shape[0]
    block = np.zeros((n + 1, n + 1))
    block[:n, :n], block[:n, n:] = A, B
    e = expm(block * control_dt)
    Ad, Bd = e[:n, :n], e[:n, n:]
    R = np.array([[LQR_R_FORCE / params.max_force**2]])
    P = solve_discrete_are(Ad, Bd, LQR_Q, R)
    return np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad)


# ----------------------------------------------------------------------------- runs


@dataclass(frozen=True)
class Outcome:
    """What one run of the scenario measured."""

    controller: str
    bob_factor: float
    rod_factor: float
    status: str
    settle_up: float | None  # s after the step to +1 m until within the band for good
    settle_push: float | None  # s after the push
    settle_down: float | None  # s after the step to -1 m
    peak_angle_deg: float
    peak_force: float
    fell: bool
    hit_track_end: bool
    final_error: float

    @property
    def survived(self) -> bool:
        """No fall, no track end, and the bob settled after the last step."""
        return (self.status == "ok" and not self.fell and not self.hit_track_end
                and self.settle_down is not None and self.final_error < _band())


def overrides(bob_factor: float = 1.0, rod_factor: float = 1.0) -> list[str]:
    """``--set`` overrides that scale the configured bob mass and rod length."""
    params = _nominal_params()
    return [f"plant.params.bob_mass={params.bob_mass * bob_factor!r}",
            f"plant.params.rod_length={params.rod_length * rod_factor!r}"]


def run_hpct(bob_factor: float = 1.0, rod_factor: float = 1.0) -> Outcome:
    """The HPCT config on the (possibly mismatched) plant, through :func:`hpct.load`."""
    import hpct

    result = hpct.load(CONFIG, overrides=overrides(bob_factor, rod_factor)).run()
    ro = result.rollout
    i = ro.index(BOB)
    exp_own = _own_reference(ro.time)
    return _outcome("HPCT", bob_factor, rod_factor, result.status, ro.time,
                    ro.perception[:, i], exp_own, result.metrics["plant"])


def run_lqr(bob_factor: float = 1.0, rod_factor: float = 1.0,
            gain: np.ndarray | None = None) -> Outcome:
    """LQR designed at the nominal parameters (or ``gain``) on the mismatched plant."""
    import hpct
    from hpct.backends.base import PlantDiverged
    from hpct.experiment import Streams

    exp = hpct.load(CONFIG, overrides=overrides(bob_factor, rod_factor))
    r = exp.resolved
    K = (lqr_gain(_nominal_params(), r.control_dt) if gain is None else gain).reshape(-1)
    ticks = round(r.model.timing.duration / r.control_dt)
    times = np.arange(ticks) * r.control_dt
    own = exp.reference_table(times)[:, _controller_index(exp, BOB)]
    streams = Streams.from_seed(exp.seed)
    schedule = exp.disturbance_schedule(streams.disturbance)
    plant = exp.build_plant()
    bob = np.full(ticks, np.nan)
    status, done, nxt = "ok", ticks, 0
    force = ("cart.force",)
    try:
        plant.reset(streams.plant)
        target = np.zeros(4)
        for k in range(ticks):
            while nxt < len(schedule) and schedule[nxt][0] <= k:
                plant.disturb(schedule[nxt][1])
                nxt += 1
            x = plant.read(STATE)
            bob[k] = plant.read(("bob.x",))[0]
            target[0] = own[k]
            plant.write(force, np.array([-float(K @ (x - target))]))
            for _ in range(r.substeps):
                plant.step()
            plant.after_tick()
    except PlantDiverged:
        status, done = "diverged", k
    metrics = plant.metrics()
    plant.close()
    return _outcome("LQR", bob_factor, rod_factor, status, times[:done], bob[:done],
                    own[:done], metrics)


def _outcome(name: str, bob_factor: float, rod_factor: float, status: str, t: np.ndarray,
             y: np.ndarray, own: np.ndarray, plant: dict[str, Any]) -> Outcome:
    up, push, down = (_settling(t, y, own, w) for w in windows())
    return Outcome(
        controller=name, bob_factor=bob_factor, rod_factor=rod_factor, status=status,
        settle_up=up, settle_push=push, settle_down=down,
        peak_angle_deg=float(plant["max_angle_deg"]), peak_force=float(plant["max_force"]),
        fell=bool(plant["fell"]), hit_track_end=bool(plant["hit_track_end"]),
        final_error=float(abs(own[-1] - y[-1])) if t.size else math.inf,
    )


def _settling(t: np.ndarray, y: np.ndarray, own: np.ndarray,
              window: tuple[float, float | None]) -> float | None:
    """The settling time the config's windowed expectation computes, on any trajectory."""
    from hpct.metrics import controller_metrics

    mask = t >= window[0] - 1e-12
    if window[1] is not None:
        mask &= t <= window[1] + 1e-12
    if not mask.any():
        return None
    return controller_metrics(t[mask], y[mask], own[mask], own[mask], _band())["settling_time"]


# ----------------------------------------------------------------------------- config facts


@cache
def _experiment() -> Any:
    import hpct

    return hpct.load(CONFIG)


def _nominal_params() -> Any:
    return _experiment().resolved.params


def _band() -> float:
    spec = next(c for lv in _experiment().resolved.levels for c in lv.controllers
                if c.name == BOB)
    assert spec.settle_band is not None
    return float(spec.settle_band)


def windows() -> list[tuple[float, float | None]]:
    """The windows of the config's settling claims on bob_x: (up step, push, down step)."""
    found = [e.window for e in _experiment().model.expect
             if e.metric == f"controllers.{BOB}.settling_time" and e.window is not None]
    if len(found) != 3:
        raise ValueError(f"{CONFIG} should state three windowed bob_x settling claims")
    return found


def _controller_index(exp: Any, name: str) -> int:
    names = [c.name for lv in exp.resolved.levels for c in lv.controllers]
    return names.index(name)


def _own_reference(times: np.ndarray) -> np.ndarray:
    exp = _experiment()
    return exp.reference_table(times)[:, _controller_index(exp, BOB)]


# ----------------------------------------------------------------------------- mismatch


Runner = Callable[[float, float], Outcome]


def factor_grid(quick: bool) -> tuple[float, int]:
    """(e, n): the mismatch factors tried are 2**(e*i) for i in -n..n."""
    return (1.0, 4) if quick else (0.5, 12)


def survived_range(run: Runner, param: str, quick: bool) -> tuple[float, float]:
    """Outermost factors of ``param`` reached walking out from 1 with every run surviving
    (the grid end if nothing failed)."""
    e, n = factor_grid(quick)
    bounds = []
    for direction in (-1, 1):
        reached = 1.0
        for i in range(1, n + 1):
            f = 2.0 ** (direction * e * i)
            outcome = run(f, 1.0) if param == "bob_mass" else run(1.0, f)
            if not outcome.survived:
                break
            reached = f
        bounds.append(reached)
    return bounds[0], bounds[1]


def _cached(fn: Callable[..., Outcome], step: Step | None = None) -> Runner:
    memo: dict[tuple[float, float], Outcome] = {}

    def run(bob: float, rod: float) -> Outcome:
        key = (bob, rod)
        if key not in memo:
            memo[key] = stepped(fn(bob, rod), step)
        return memo[key]

    return run


RUNS_AT_MOST = True  # runs() is a bound: each walk outward stops at its first failure


def runs(quick: bool = False) -> int:
    """The most runs :func:`compare` makes (a walk outward stops at its first failure)."""
    return 2 * (1 + 2 * len(PARAMS) * factor_grid(quick)[1])


def compare(quick: bool = False, step: Step | None = None) -> list[dict[str, object]]:
    """One row per controller; each number measured from a run (see module docstring);
    ``step`` is called after each run."""
    rows: list[dict[str, object]] = []
    for name, fn in (("HPCT", run_hpct), ("LQR", run_lqr)):
        run = _cached(fn, step)
        nominal = run(1.0, 1.0)
        bob_lo, bob_hi = survived_range(run, "bob_mass", quick)
        rod_lo, rod_hi = survived_range(run, "rod_length", quick)
        rows.append({
            "controller": name,
            "settle +1 m s": nominal.settle_up,
            "push s": nominal.settle_push,
            "settle -1 m s": nominal.settle_down,
            "peak deg": nominal.peak_angle_deg,
            "peak N": nominal.peak_force,
            "bob x min": bob_lo,
            "bob x max": bob_hi,
            "rod x min": rod_lo,
            "rod x max": rod_hi,
        })
    return rows

