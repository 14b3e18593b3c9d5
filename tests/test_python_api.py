"""The code-first API (issue 28): configs built in Python, a run stepped by hand."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hpct
from hpct.config.errors import ConfigError
from hpct.config.loader import load_config
from hpct.experiment import load
from hpct.packaged import find, names

ROOT = Path(__file__).resolve().parent.parent
WALL = ("wall_time",)

PENDULUM_DESCRIPTION = (
    "The paper's inverted pendulum on pymunk: four proportional controllers move the bob of "
    "a cart-pole to +1 m, then to -1 m, with a push on the bob in between. Bob position sets "
    "a bob velocity reference, bob velocity sets a lean (bob.x - cart.x) reference, lean sets "
    "a cart velocity reference (through -1: moving the cart right leans the pole left), cart "
    "velocity sets the force. See docs/pendulum.md.\n")


def pendulum() -> hpct.Config:
    """configs/pendulum.yaml, built in Python."""
    return hpct.Config(
        name="pendulum", description=PENDULUM_DESCRIPTION, seed=0,
        plant=hpct.Plant(backend="pymunk", model="cartpole", params={
            "cart_mass": 1.0, "bob_mass": 0.1, "rod_length": 1.0, "rod_mass": 0.0,
            "track_length": 20.0, "max_force": 60.0, "friction": 0.0,
            "initial_angle_deg": 0.0}),
        timing=hpct.Timing(physics_dt=0.001, control_dt=0.004, duration=24.0),
        levels=[
            hpct.Level(name="bob_position", controllers=[
                hpct.Controller(name="bob_x", perceive="bob.x", kp=0.6, limit=0.6,
                                settle_band=0.02)]),
            hpct.Level(name="bob_velocity", linkage="identity", controllers=[
                hpct.Controller(name="bob_vx", perceive="bob.vx", kp=0.45, rate_of="bob.x",
                                rate_blend=0.2)]),
            hpct.Level(name="lean", linkage="identity", controllers=[
                hpct.Controller(name="lean", perceive={"bob.x": 1, "cart.x": -1}, kp=6.0)]),
            hpct.Level(name="cart_velocity", linkage=[[-1.0]], controllers=[
                hpct.Controller(name="cart_vx", perceive="cart.vx", kp=60.0,
                                actuator="cart.force")]),
        ],
        references={"bob_x": hpct.Steps(steps=[(1.0, 1.0), (15.0, -1.0)])},
        disturbances=[hpct.Disturbance(kind="impulse", target="bob", at=9.0,
                                       value=[0.05, 0.0])],
        expect=[
            hpct.Claim(metric="status", eq="ok"),
            hpct.Claim(metric="plant.fell", eq=False),
            hpct.Claim(metric="plant.max_angle_deg", lt=30.0),
            hpct.Claim(metric="plant.hit_track_end", eq=False),
            hpct.Claim(metric="controllers.bob_x.settling_time", le=6.0, window=(0.0, 9.0)),
            hpct.Claim(metric="controllers.bob_x.settling_time", lt=5.9, window=(9.0, 14.9)),
            hpct.Claim(metric="controllers.bob_x.settling_time", le=6.0, window=(14.0, None)),
            hpct.Claim(metric="controllers.bob_x.final_error", lt=0.02),
        ])


def quadruped() -> hpct.Config:
    """configs/quadruped.yaml, built in Python."""
    loaded = load("quadruped").model
    joints = [hpct.Controller(each=f"leg*.{j}.rate", perceive="{signal}",
                              rate_of="{stem}.angle", actuator="{stem}.torque")
              for j in ("yaw", "pitch", "knee")]
    body = [hpct.Controller(name="height", perceive="body.height", kp=20.0, limit=0.6,
                            settle_band=0.005)]
    body += [hpct.Controller(name=n, perceive=f"body.{n}", kp=kp)
             for n, kp in (("pitch", 15.0), ("roll", 15.0), ("yaw", 8.0), ("surge", 20.0),
                           ("sway", 20.0))]
    window = (2.0, None)
    return hpct.Config(
        name="quadruped", description=loaded.description, seed=0,
        plant=hpct.Plant(backend="pybullet", model="legged",
                         params={"body": {"legs": 4, "start_height": 0.18}}),
        timing=hpct.Timing(duration=8.0),
        levels=[hpct.Level(name="body", defaults=hpct.Gains(limit=2.0), controllers=body),
                hpct.Level(name="joints",
                           linkage=hpct.Linkage(kind="pattern", pattern="legged",
                                                options={"knees": True}),
                           defaults=hpct.Gains(kp=3.0, ki=60.0, i_limit=40.0,
                                               rate_blend=0.01),
                           controllers=joints)],
        references={"height": 0.30},
        metrics=hpct.Metrics(plant_window=window),
        expect=[hpct.Claim(metric="status", eq="ok"),
                hpct.Claim(metric="plant.fell", eq=False),
                hpct.Claim(metric="controllers.height.settling_time", lt=2.0),
                hpct.Claim(metric="plant.height_rms_error", le=0.005),
                hpct.Claim(metric="controllers.height.rms_error", le=0.005, window=window),
                hpct.Claim(metric="controllers.pitch.max_abs_error", le=0.01745,
                           window=window),
                hpct.Claim(metric="controllers.roll.max_abs_error", le=0.01745,
                           window=window)])


def _same_metrics(a: dict, b: dict) -> None:
    a, b = dict(a), dict(b)
    for key in WALL:
        a.pop(key), b.pop(key)
    assert a == b


@pytest.mark.parametrize("build, name, until", [(pendulum, "pendulum", 24.0),
                                                 (quadruped, "quadruped", 1.0)])
def test_a_config_built_in_python_equals_the_file_and_runs_the_same(build, name, until):
    config = build()
    assert config == load(name).model
    coded = hpct.Simulation(config).run(until=until)
    loaded = hpct.Simulation(name).run(until=until)
    _same_metrics(coded.metrics, loaded.metrics)
    assert coded.metrics["sim_time"] == pytest.approx(until)


def _yaml_problem(text: str) -> str:
    with pytest.raises(ConfigError) as err:
        load_config("bad.yaml", text=text)
    (problem,) = err.value.problems
    return f"{problem.path}: {problem.message}"


def test_a_mistake_in_code_gives_the_files_message_at_the_calling_line():
    good = pendulum().to_yaml()
    # a field's value (schema)
    with pytest.raises(ConfigError) as err:
        hpct.Controller(name="bob_x", perceive="bob.x", kp="fast")
    (problem,) = err.value.problems
    assert (problem.file, problem.line) == (__file__, sys._getframe().f_lineno - 2)
    assert problem.col == 9
    in_yaml = _yaml_problem(good.replace("kp: 0.6", "kp: fast"))
    assert in_yaml.endswith(f"{problem.path}: {problem.message}")
    assert str(problem).startswith(f"{__file__}:{problem.line}:9: kp: ")
    # an unknown key, with the same 'did you mean'
    with pytest.raises(ConfigError) as err:
        hpct.Controller(name="bob_x", perceive="bob.x", kpp=0.6)
    assert err.value.problems[0].message == "unknown key 'kpp' (did you mean 'kp'?)"
    # one that needs the plant's interface (semantics)
    config = pendulum()
    levels = [lv.model_dump(exclude_unset=True, by_alias=True) for lv in config.levels]
    levels[0]["controllers"][0]["perceive"] = "bob.xx"
    with pytest.raises(ConfigError) as err:
        hpct.Config(**{**config.model_dump(exclude_unset=True, by_alias=True),
                       "levels": levels})
    (problem,) = err.value.problems
    assert problem.file == __file__
    in_yaml = _yaml_problem(good.replace("perceive: bob.x}", "perceive: bob.xx}"))
    assert in_yaml == f"{problem.path}: {problem.message}"
    assert "(did you mean 'bob.x'?)" in problem.message


@pytest.mark.parametrize("name", names())
def test_to_yaml_loads_back_equal(name: str, tmp_path: Path):
    model, _ = load_config(find(name))
    path = tmp_path / f"{name}.yaml"
    text = model.to_yaml(path)
    assert path.read_text() == text
    assert load_config(path)[0] == model


STEPPED = [("pendulum", 10.0), ("backhoe", 1.0), ("quadruped", 1.5), ("hexapod_walk", 2.5)]


@pytest.mark.parametrize("name, seconds", STEPPED)
def test_stepping_by_hand_equals_hpct_run_bit_for_bit(name: str, seconds: float):
    overrides = [f"timing.duration={seconds}"]
    whole = load(name, overrides).run()
    sim = hpct.Simulation(name, overrides=overrides)
    ticks = 0
    while not sim.done:
        tick = sim.step()
        ticks += 1
    assert ticks == sim.ticks and sim.status == whole.status == "ok"
    assert tick.time == pytest.approx(seconds - sim.dt)
    stepped = sim.result()
    _same_metrics(stepped.metrics, whole.metrics)
    for series in ("perception", "reference", "output", "command", "recorded"):
        assert np.array_equal(getattr(stepped.rollout, series),
                              getattr(whole.rollout, series)), series
    # what the tick returned is what was recorded
    assert tick.perceptions.array.tolist() == whole.rollout.perception[-1].tolist()


def test_stepping_equals_the_hpct_command():
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-m", "hpct", "run", "pendulum", "--set",
                           "timing.duration=10", "--json"], capture_output=True, text=True,
                          env=env, check=False)
    assert done.returncode in (0, 1), done.stderr
    sim = hpct.Simulation("pendulum", overrides=["timing.duration=10"])
    while not sim.done:
        sim.step()
    _same_metrics(json.loads(done.stdout), json.loads(json.dumps(sim.result().metrics)))


def test_a_reference_set_between_steps_acts_on_the_next_tick():
    sim = hpct.Simulation("pendulum", overrides=["timing.duration=10"])
    sim.run(until=2.0)
    before = sim.step()
    assert before.references["bob_x"] == 1.0 == sim.references["bob_x"]
    sim.references["bob_x"] = -0.5
    assert sim.references["bob_x"] == -0.5
    after = sim.step()
    assert after.references["bob_x"] == -0.5 and before.references["bob_x"] == 1.0
    # the next tick's outputs follow the new reference; the recorded one is kept
    assert after.outputs["bob_x"] > 0 > before.outputs["bob_x"] or \
        after.outputs["bob_x"] < before.outputs["bob_x"]
    result = sim.run()
    assert result.rollout.reference[-1, 0] == -0.5
    with pytest.raises(KeyError, match="did you mean 'bob_x'"):
        sim.references["bobx"] = 1.0


def test_run_until_then_step_then_run_equals_one_run():
    overrides = ["timing.duration=10"]
    whole = load("pendulum", overrides).run()
    sim = hpct.Simulation("pendulum", overrides=overrides)
    sim.run(until=3.3)
    for _ in range(7):
        sim.step()
    _same_metrics(sim.run().metrics, whole.metrics)
    with pytest.raises(hpct.simulation.SimulationEnded):
        sim.step()
    sim.reset(seed=0)
    _same_metrics(sim.run().metrics, whole.metrics)
