"""Inverted pendulum on pymunk (issue 3): the plant's physics, the four-controller config's
acceptance claims, the nonlinear regime, and the HPCT-vs-LQR table.

Every scenario here is a real pymunk run through :func:`hpct.load`; measured numbers are
printed (``pytest -s``) and recorded as test properties.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

import hpct
from hpct.backends.base import Disturbance
from hpct.backends.registry import get_spec, plant_class
from hpct.baselines import markdown_table
from hpct.baselines import pendulum as baseline
from hpct.cli import app
from tests.conftest import CONFIGS, ROOT, shared_run

PENDULUM = CONFIGS / "pendulum.yaml"
TILT = CONFIGS / "pendulum_tilt.yaml"
BAND = 0.02  # 2 % of a 1 m step
SIGNALS = ("cart.x", "cart.vx", "bob.x", "bob.vx", "bob.y", "bob.vy", "pole.angle",
           "pole.rate")


def _plant(**params: float) -> object:
    spec = get_spec("pymunk", "cartpole")
    plant = plant_class(spec)(spec.params(**params), 0.001)
    plant.reset(0)
    return plant


def _momentum_x(plant: object) -> float:
    cart, pole = plant.cart, plant.pole  # type: ignore[attr-defined]
    return cart.mass * cart.velocity.x + pole.mass * pole.velocity.x


def _expectation(result: hpct.experiment.Result, metric: str, window: object = None) -> object:
    for e in result.metrics["expectations"]:
        if e["metric"] == metric and (window is None or f"over [{window}" in e["claim"]):
            return e["value"]
    raise KeyError(metric)


# ----------------------------------------------------------------------------- plant


def test_spec_does_not_import_pymunk() -> None:
    code = ("import sys, hpct.backends.pymunk_cartpole as m; "
            "m.CARTPOLE.describe(m.CartPoleParams()); assert 'pymunk' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_free_swing_keeps_rod_rigid_and_momentum() -> None:
    """No force: a pole released at 30 deg falls through the bottom; horizontal momentum
    stays zero and the pivot-to-bob distance stays the rod length."""
    plant = _plant(initial_angle_deg=30.0, rod_mass=0.05)
    worst_length, worst_momentum = 0.0, 0.0
    for _ in range(3000):
        plant.step()
        plant.after_tick()
        s = plant.read(SIGNALS)
        length = math.hypot(s[2] - s[0], s[4])
        worst_length = max(worst_length, abs(length - 1.0))
        worst_momentum = max(worst_momentum, abs(_momentum_x(plant)))
    m = plant.metrics()
    assert m["fell"] and m["max_angle_deg"] > 170
    assert worst_momentum < 1e-9
    assert worst_length < 3e-3  # rod stretch under 0.3 % while the bob swings at ~6 m/s
    assert m["max_joint_error"] < 3e-3


def test_small_angle_motion_matches_the_linearisation() -> None:
    """Released at 0.5 deg, pymunk follows the linear model the LQR is designed from."""
    from scipy.linalg import expm

    spec = get_spec("pymunk", "cartpole")
    params = spec.params(initial_angle_deg=0.5, rod_mass=0.05)
    plant = _plant(initial_angle_deg=0.5, rod_mass=0.05)
    A, _ = baseline.linearise(params)
    x0 = np.array([0.0, 0.0, math.radians(0.5), 0.0])
    for _ in range(400):
        plant.step()
    predicted = expm(A * 0.4) @ x0
    measured = plant.read(("cart.x", "cart.vx", "pole.angle", "pole.rate"))
    assert measured[2] == pytest.approx(predicted[2], rel=0.01)
    assert measured[3] == pytest.approx(predicted[3], rel=0.01)
    assert measured[0] == pytest.approx(predicted[0], rel=0.02)


def test_force_is_clipped_and_disturbances_move_momentum() -> None:
    plant = _plant(max_force=5.0)
    plant.write(("cart.force",), np.array([100.0]))
    assert plant.read(("cart.applied_force",))[0] == 5.0
    plant.write(("cart.force",), np.array([0.0]))
    plant.disturb(Disturbance("impulse", "cart", np.array([0.3, 0.0])))
    assert _momentum_x(plant) == pytest.approx(0.3)
    plant.disturb(Disturbance("impulse", "bob", np.array([0.2, 0.0])))
    assert _momentum_x(plant) == pytest.approx(0.5)
    plant.disturb(Disturbance("force", "cart", np.array([2.0, 0.0])))
    for _ in range(500):
        plant.step()
    assert _momentum_x(plant) == pytest.approx(0.5 + 2.0 * 0.5, rel=1e-6)
    plant.disturb(Disturbance("force", "cart", np.array([0.0, 0.0])))  # release
    for _ in range(100):
        plant.step()
    assert _momentum_x(plant) == pytest.approx(1.5, rel=1e-6)
    upright = _plant(initial_angle_deg=20.0, rod_mass=0.05)
    upright.disturb(Disturbance("velocity", "bob", np.array([0.25, 0.0])))
    cart_vx, bob_vx, bob_vy = upright.read(("cart.vx", "bob.vx", "bob.vy"))
    along = 0.25 * math.cos(math.radians(20.0))  # the tangential part of the kick
    assert cart_vx == 0.0
    assert math.hypot(bob_vx, bob_vy) == pytest.approx(along, rel=1e-9)
    frame = plant.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.std() > 0


# ----------------------------------------------------------------------------- acceptance 1


@pytest.mark.slow
def test_nominal_steps_settle_push_is_recovered(record_property) -> None:
    result = shared_run(PENDULUM)
    up = _expectation(result, "controllers.bob_x.settling_time", "0.0, 9.0")
    push = _expectation(result, "controllers.bob_x.settling_time", "9.0, 14.9")
    down = _expectation(result, "controllers.bob_x.settling_time", "14.0")
    plant = result.metrics["plant"]
    print(f"\nnominal: settle +1 m {up} s, push {push} s, -1 m {down} s, "
          f"max angle {plant['max_angle_deg']:.2f} deg, max force {plant['max_force']} N")
    record_property("settling", [up, push, down])
    assert result.passed, result.metrics["expectations"]
    assert up is not None and up <= 6.0
    assert down is not None and down <= 6.0
    assert push is not None  # back within 2 cm before the next step
    assert plant["max_angle_deg"] < 30.0 and not plant["fell"]
    assert result.metrics["controllers"]["bob_x"]["final_error"] < BAND
    # the measured numbers are the baseline module's own measure of the same run
    outcome = baseline.run_hpct()
    assert (outcome.settle_up, outcome.settle_push, outcome.settle_down) == (up, push, down)


@pytest.mark.slow
def test_cli_run_exits_zero_on_the_claims() -> None:
    result = CliRunner().invoke(app, ["run", str(PENDULUM), "--json"])
    assert result.exit_code == 0, result.stdout
    # and a claim that does not hold makes it exit 1
    bad = CliRunner().invoke(app, ["run", str(PENDULUM), "--json", "--set",
                                   "plant.params.max_force=2.0"])
    assert bad.exit_code == 1


# ----------------------------------------------------------------------------- acceptance 2


@pytest.mark.slow
@pytest.mark.parametrize("param,factor", [("bob_mass", 0.5), ("bob_mass", 2.0),
                                          ("rod_length", 0.5), ("rod_length", 2.0)])
def test_same_gains_survive_mismatch(param: str, factor: float, record_property) -> None:
    nominal = {"bob_mass": 0.1, "rod_length": 1.0}[param]
    result = hpct.load(PENDULUM, overrides=[f"plant.params.{param}={nominal * factor}"]).run()
    times = [_expectation(result, "controllers.bob_x.settling_time", w)
             for w in ("0.0, 9.0", "9.0, 14.9", "14.0")]
    plant = result.metrics["plant"]
    print(f"\n{param} x{factor}: settling (+1 m, push, -1 m) {times} s, "
          f"max angle {plant['max_angle_deg']:.1f} deg")
    record_property("settling", times)
    assert result.status == "ok" and not plant["fell"]
    assert all(t is not None for t in times)  # the bob settles after each step and the push
    assert result.metrics["controllers"]["bob_x"]["final_error"] < BAND


# ----------------------------------------------------------------------------- acceptance 3


@pytest.mark.slow
def test_recovers_from_ten_degrees(record_property) -> None:
    result = shared_run(TILT)
    plant = result.metrics["plant"]
    settle = result.metrics["controllers"]["bob_x"]["settling_time"]
    print(f"\n10 deg start: bob within 2 cm of 0 after {settle} s, final angle "
          f"{plant['final_angle_deg']:.2e} deg")
    record_property("settling", settle)
    assert hpct.load(TILT).model.plant.params["initial_angle_deg"] == 10.0
    assert result.passed, result.metrics["expectations"]
    assert not plant["fell"] and abs(plant["final_angle_deg"]) < 0.5


# ----------------------------------------------------------------------------- acceptance 4


@pytest.mark.slow
def test_forty_five_degrees_outcome_is_recorded(record_property) -> None:
    result = hpct.load(TILT, overrides=["plant.params.initial_angle_deg=45"]).run()
    plant = result.metrics["plant"]
    fell = plant["fell"]
    settled = result.metrics["controllers"]["bob_x"]["settling_time"] is not None
    outcome = "falls" if fell else "recovers"
    print(f"\n45 deg start: the pole {outcome} (max angle {plant['max_angle_deg']:.1f} deg)")
    record_property("outcome_45deg", outcome)
    assert fell != settled  # exactly one of the two happened
    assert outcome == "falls"  # measured: the same gains that recover 10 deg lose 45 deg


@pytest.mark.slow
def test_response_does_not_scale_with_the_tilt() -> None:
    """With the force and velocity caps lifted the loop is linear in everything but the
    physics; a linear plant's response would scale with the initial tilt. Small tilts do
    scale (1 vs 5 deg agree within 1 %), large ones do not, and 45 deg falls although
    1 deg recovers: the nonlinearity is the pymunk dynamics'."""
    lifted = ["plant.params.max_force=1.0e6", "levels.bob_position.controllers.bob_x.limit=1.0e6"]
    shape = {}
    fell = {}
    for degrees in (1.0, 5.0, 30.0, 45.0):
        overrides = [*lifted, f"plant.params.initial_angle_deg={degrees}",
                     "timing.duration=6.0"]
        result = hpct.load(TILT, overrides=overrides).run()
        ro = result.rollout
        shape[degrees] = ro.perception[:, ro.index("bob_x")] / math.sin(math.radians(degrees))
        fell[degrees] = result.metrics["plant"]["fell"]

    def deviation(a: float) -> float:
        return float(np.max(np.abs(shape[a] - shape[1.0])) / np.max(np.abs(shape[1.0])))

    print(f"\nnormalised deviation from the 1 deg response: 5 deg {deviation(5.0):.3f}, "
          f"30 deg {deviation(30.0):.3f}; 45 deg fell: {fell[45.0]}")
    assert not fell[1.0] and not fell[5.0]
    assert deviation(5.0) < 0.01
    assert deviation(30.0) > 0.1
    assert fell[45.0]


# ----------------------------------------------------------------------------- disturbances


@pytest.mark.slow
def test_seeded_random_pushes_and_held_force() -> None:
    pushes = [{"kind": "impulse", "target": "bob",
               "random": {"every": 1.5, "magnitude": 0.02, "start": 2.0}},
              {"kind": "force", "target": "cart", "at": 1.0, "value": [3.0, 0.0],
               "duration": 0.5}]
    overrides = ["timing.duration=12.0", f"disturbances={json.dumps(pushes)}"]
    a = hpct.load(PENDULUM, overrides=overrides, seed=1).run()
    b = hpct.load(PENDULUM, overrides=overrides, seed=1).run()
    c = hpct.load(PENDULUM, overrides=overrides, seed=2).run()
    bob = lambda r: r.rollout.perception[:, r.rollout.index("bob_x")]  # noqa: E731
    assert np.array_equal(bob(a), bob(b))
    assert not np.array_equal(bob(a), bob(c))
    assert not a.metrics["plant"]["fell"] and not c.metrics["plant"]["fell"]
    quiet = hpct.load(PENDULUM, overrides=["timing.duration=12.0", "disturbances=[]"]).run()
    assert not np.array_equal(bob(a), bob(quiet))


# ----------------------------------------------------------------------------- acceptance 5


@pytest.mark.slow
def test_compare_table_numbers_come_from_runs(record_property) -> None:
    cli = CliRunner().invoke(app, ["compare", "pendulum", "--quick", "--json"])
    assert cli.exit_code == 0, cli.stdout
    rows = {r["controller"]: r for r in json.loads(cli.stdout)}
    assert set(rows) == {"HPCT", "LQR"}
    print("\n" + markdown_table(list(rows.values())))
    record_property("table", rows)
    e, n = baseline.factor_grid(quick=True)
    for name, run in (("HPCT", baseline.run_hpct), ("LQR", baseline.run_lqr)):
        row = rows[name]
        nominal = run(1.0, 1.0)
        assert row["settle +1 m s"] == nominal.settle_up
        assert row["push s"] == nominal.settle_push
        assert row["settle -1 m s"] == nominal.settle_down
        assert row["peak deg"] == nominal.peak_angle_deg
        assert row["peak N"] == nominal.peak_force
        for param, key in (("bob_mass", "bob x"), ("rod_length", "rod x")):
            for end, direction in (("min", -1), ("max", 1)):
                reached = row[f"{key} {end}"]
                k = round(math.log2(reached) / e)
                assert reached == 2.0 ** (e * k)  # a factor of the grid
                if reached != 1.0:  # the reported factor itself survived a run
                    args = (reached, 1.0) if param == "bob_mass" else (1.0, reached)
                    assert run(*args).survived, (name, param, reached)
                if abs(k) < n:  # and the next one out failed
                    beyond = 2.0 ** (e * (k + direction))
                    args = (beyond, 1.0) if param == "bob_mass" else (1.0, beyond)
                    assert not run(*args).survived, (name, param, beyond)


# ----------------------------------------------------------------------------- issue 18

PLANTS = ROOT / "sweeps" / "pendulum_plants.yaml"
DOWN = CONFIGS / "pendulum_down.yaml"


def _levels(path: object) -> list[dict]:
    return [lv.model_dump() for lv in hpct.load(path).model.levels]  # type: ignore[arg-type]


def test_pendulum_variants_share_the_gains() -> None:
    """pendulum_tilt and pendulum_down say they use pendulum.yaml's controllers."""
    nominal = hpct.load(PENDULUM).resolved.params
    for other in (TILT, DOWN):
        assert _levels(other) == _levels(PENDULUM), other.name
        assert hpct.load(other).resolved.params.max_force == nominal.max_force


@pytest.mark.slow
def test_one_gain_set_holds_on_27_plants(tmp_path, record_property) -> None:
    """sweeps/pendulum_plants.yaml as shipped: cart mass, bob mass and rod length each at
    x0.5, x1 and x2; every claim of configs/pendulum.yaml holds on all 27 (issue 18)."""
    from hpct.sweep.executors import LocalExecutor
    from hpct.sweep.plan import build
    from hpct.sweep.runner import run_sweep
    from hpct.sweep.store import Store

    store = tmp_path / "plants.sqlite"
    sweep = build(sweep_file=PLANTS)
    report = run_sweep(sweep, store, LocalExecutor(2))
    with Store(store, create=False) as st:
        rows = st.runs()
    assert report.total == len(rows) == 27 and report.ok == 27
    points = {tuple(r.point.values()) for r in rows}
    assert points == {(c, b, r) for c in (0.5, 1.0, 2.0) for b in (0.05, 0.1, 0.2)
                      for r in (0.5, 1.0, 2.0)}
    failed = {tuple(r.point.values()): [e["claim"] for e in r.metrics["expectations"]
                                        if not e["passed"]] for r in rows
              if not r.metrics["passed"]}
    worst_angle = max(r.metrics["plant"]["max_angle_deg"] for r in rows)
    worst_settle = max(e["value"] for r in rows for e in r.metrics["expectations"]
                       if e["metric"] == "controllers.bob_x.settling_time")
    print(f"\n27 plants: {27 - len(failed)} pass; worst angle {worst_angle:.1f} deg, worst "
          f"settling {worst_settle:.2f} s")
    record_property("worst", [worst_angle, worst_settle])
    assert not failed, failed
    assert worst_angle < 35.0 and worst_settle <= 6.0  # the bounds, for good measure
    shown = CliRunner().invoke(app, ["results", str(store)])
    assert shown.exit_code == 0 and "claims held on 27 of 27 finished runs" in shown.stdout
    # the sweep's settling columns are the windowed claims of the config
    claims = hpct.load(PENDULUM).model.expect
    assert [claims[i].window for i in (4, 5, 6)] == [(0.0, 9.0), (9.0, 14.9), (14.0, None)]


def test_hanging_pole_is_not_swung_up() -> None:
    """pendulum_down's claims, and why: the cart runs away at the force limit."""
    result = shared_run(DOWN)
    plant = result.metrics["plant"]
    print(f"\nhanging start: closest to upright {plant['min_angle_deg']:.1f} deg, cart travel "
          f"{plant['cart_travel']:.0f} m")
    assert result.passed, result.metrics["expectations"]
    assert plant["max_force"] == hpct.load(DOWN).resolved.params.max_force
    assert plant["cart_travel"] < hpct.load(DOWN).resolved.params.track_length / 2
