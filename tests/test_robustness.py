"""Issue 31: physics drawn per run (``plant.params.randomise``), imperfect sensing and
actuation, robustness sweeps. Short runs check the plumbing and the determinism; the
full-length numbers are in docs/robustness.md, with the commands that made them, and
the issue's acceptance numbers not reached stay here as strict xfails."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

import hpct
from hpct.backends.imperfect import Channel, parse_delay, parse_range, stream
from hpct.backends.legged.randomise import LeggedRandomise
from hpct.cli import app
from hpct.sweep.episodes import episodes, episodes_html, worst_draw
from hpct.sweep.store import RunRow
from tests.conftest import CONFIGS, ROOT

UNION = ("plant.params.randomise={friction: [0.1, 3.0], payload: [-1.0, 3.0], "
         "link_mass_scale: [0.8, 1.2], com_offset: 0.05, motor_strength: [0.9, 1.1], "
         "joint_offset: 0.02, noise: {joint_position: 0.01, joint_velocity: 1.5, "
         "body_rate: 0.2}, actuation_delay: [0, 6]}")
SHORT_PENDULUM = ("timing.duration=0.2", "disturbances=[]")
PENDULUM_2S = ("timing.duration=2", "disturbances=[]")
LOCATED = re.compile(r"^\S+\.yaml:\d+:\d+: plant\.params\.randomise\S*: .+$")


def _run(config: str, *overrides: str, seed: int | None = None) -> Any:
    return hpct.load(CONFIGS / config, overrides=list(overrides), seed=seed).run()


def _metrics(result: Any) -> dict[str, Any]:
    m = dict(result.metrics)
    m.pop("wall_time")
    return m


# ------------------------------------------------------------------ the draws


def test_each_factor_draws_from_its_own_stream() -> None:
    """Adding a factor leaves the others' draws as they were; a seed gives one draw."""
    alone = LeggedRandomise(friction=(0.1, 3.0)).draw(7, 12, 12)
    more = LeggedRandomise(friction=(0.1, 3.0), payload=(-1.0, 3.0),
                           motor_strength=(0.9, 1.1)).draw(7, 12, 12)
    assert alone.friction == more.friction
    assert alone.payload is None and more.payload is not None
    assert LeggedRandomise(friction=(0.1, 3.0)).draw(8, 12, 12).friction != alone.friction
    assert LeggedRandomise(friction=(0.5, 0.5)).draw(8, 12, 12).friction == 0.5
    a, b = stream(3, "noise").standard_normal(4), stream(3, "noise").standard_normal(4)
    assert np.array_equal(a, b)


def test_same_seed_same_draw_same_metrics() -> None:
    """The union of the issue's ranges on the standing quadruped (0.5 s): the same seed
    twice gives the same draws and metrics to the last bit; another seed other draws."""
    a = _metrics(_run("quadruped.yaml", "timing.duration=0.5", UNION, seed=3))
    b = _metrics(_run("quadruped.yaml", "timing.duration=0.5", UNION, seed=3))
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
    drawn = a["plant"]["randomised"]
    assert set(drawn) == {"friction", "payload", "com_offset", "link_mass_scale",
                          "motor_strength", "joint_offset", "sensing_delay",
                          "actuation_delay"}
    assert 0.1 <= drawn["friction"] <= 3.0 and 0 <= drawn["actuation_delay"] <= 6
    assert len(drawn["motor_strength"]) == 12 and len(drawn["link_mass_scale"]) == 13
    c = _metrics(_run("quadruped.yaml", "timing.duration=0.5", UNION, seed=4))
    assert c["plant"]["randomised"]["friction"] != drawn["friction"]


def test_a_urdf_body_draws_too() -> None:
    """The A1 (a URDF body): its links and joints drawn, its feet's friction set."""
    m = _run("a1.yaml", "timing.duration=0.2", UNION).metrics["plant"]["randomised"]
    assert len(m["motor_strength"]) == 12 and len(m["link_mass_scale"]) > 13


def test_the_drawn_physics_is_in_the_world() -> None:
    """Friction, masses and strengths reach Bullet; the ground's friction is 1 so the
    feet's is the pair's."""
    from hpct.backends.legged.params import LeggedParams
    from hpct.backends.legged.plant import LeggedPlant

    p = LeggedParams.model_validate({"randomise": {"friction": [0.3, 0.3], "payload": 2.0,
                                                   "motor_strength": [0.5, 0.5]}})
    plant = LeggedPlant(p, 1 / 240)
    plant.reset(0)
    try:
        c, r = plant._client, plant.robot
        assert c.getDynamicsInfo(r, 2)[1] == pytest.approx(0.3)  # leg0's foot
        assert c.getDynamicsInfo(plant.terrain.body, -1)[1] == pytest.approx(1.0)
        assert c.getDynamicsInfo(r, -1)[0] == pytest.approx(8.0 + 2.0)
        plant.write(tuple(f"{j}.torque" for j in plant.body.joints), np.full(12, 1.0))
        assert plant._torque_list == pytest.approx([0.5] * 12)
    finally:
        plant.close()


def test_the_cart_pole_draws_its_physical_parameters() -> None:
    m = _run("pendulum.yaml", *SHORT_PENDULUM,
             "plant.params.randomise={physical: 0.3}").metrics["plant"]["randomised"]
    assert 0.7 <= m["cart_mass"] <= 1.3 and 0.7 <= m["rod_length"] <= 1.3
    assert m["rod_mass"] == 0.0 and m["friction"] == 0.0  # zero stays zero
    only = _run("pendulum.yaml", *SHORT_PENDULUM,
                "plant.params.randomise={physical: {cart_mass: 0.3}}")
    assert only.metrics["plant"]["randomised"] == {"cart_mass": m["cart_mass"]}


# ------------------------------------------------------------------ sensing and acting


def test_the_channel_delays_and_adds_noise_only_where_asked() -> None:
    ch = Channel(np.zeros(2), 2, 1, 1, stream(0, "noise"))
    seen, applied = [], []
    for k in range(5):
        seen.append(ch.sense(np.array([k, -k], dtype=float))[0])
        applied.append(ch.act(np.array([10.0 + k]))[0])
    assert seen == [0, 0, 0, 1, 2]  # the first reading until there are enough
    assert applied == [0, 10, 11, 12, 13]  # nothing until the first command arrives
    noisy = Channel(np.array([0.0, 1.0]), 0, 0, 1, stream(0, "noise"))
    out = noisy.sense(np.zeros(2))
    assert out[0] == 0.0 and out[1] != 0.0


def test_the_kinds_of_the_legged_signals() -> None:
    kind = LeggedRandomise.kind_of
    assert kind("leg0.knee.angle") == "joint_position"
    assert kind("leg3.pitch.rate") == "joint_velocity"
    assert kind("body.height") == "height" and kind("leg1.load") == "contact"
    assert kind("body.ground_yaw_rate") == "body_rate"
    assert kind("leg1.contact") is None and kind("leg0.attached") is None


def test_the_hierarchy_sees_late_signals_and_the_metrics_the_truth() -> None:
    """With sensing lag the recorded perceptions are those of the true readings (what the
    metrics are computed from), not the late ones the controllers acted on."""
    sim = hpct.Simulation(CONFIGS / "pendulum.yaml", overrides=[
        "timing.duration=1.5", "disturbances=[]", "plant.params.randomise={sensing_delay: 5}"])
    result = sim.run()
    truth = sim._readings[:, :sim._n_base] @ sim._perceptions().T
    assert np.array_equal(result.rollout.perception, truth)
    seen = sim.hierarchy.perceptions  # the last tick's: five ticks late
    assert np.array_equal(seen, truth[-6]) and not np.allclose(seen, truth[-1])
    assert result.metrics["plant"]["randomised"]["sensing_delay"] == 5


def test_lag_changes_the_run_and_no_lag_does_not() -> None:
    base = _metrics(_run("pendulum.yaml", *PENDULUM_2S))
    zero = _metrics(_run("pendulum.yaml", *PENDULUM_2S,
                         "plant.params.randomise={actuation_delay: 0}"))
    zero["plant"].pop("randomised")
    assert json.dumps(zero, sort_keys=True) == json.dumps(base, sort_keys=True)
    late = _metrics(_run("pendulum.yaml", *PENDULUM_2S,
                         "plant.params.randomise={actuation_delay: 3}"))
    assert late["plant"]["max_angle_deg"] != base["plant"]["max_angle_deg"]


class _Split:
    """What Channel.tick hands a hierarchy split by ``delay_above``."""

    def __init__(self) -> None:
        self.levels = [type("L", (), {"name": n})() for n in ("body", "joints")]
        self.down: list[float] = []

    def tick_split(self, late: np.ndarray, fresh: np.ndarray, own: np.ndarray, split: int,
                   delay: Any) -> np.ndarray:
        assert split == 1
        self.down.append(float(delay(np.array([late[0]]))[0]))
        return fresh[:1] * 10.0


def test_delays_above_a_level_reach_it_late_and_leave_the_plant_fresh() -> None:
    """``delay_above``: the upper levels see the late readings, the outputs they send down
    arrive ``actuation_delay`` ticks late (zero until then), and the named level's command
    reaches the plant at once, computed from this tick's reading."""
    ch = Channel(np.zeros(1), 1, 2, 1, stream(0, "noise"), above="joints")
    h, applied = _Split(), []
    for k in range(5):
        applied.append(ch.act(ch.tick(h, np.array([float(k + 1)]), np.zeros(1)))[0])
    assert h.down == [0, 0, 1, 1, 2]  # read one tick late, sent down two ticks late
    assert applied == [10, 20, 30, 40, 50]  # this tick's reading, no actuation delay


def test_lag_above_the_joints_is_survived_where_lag_at_the_joints_falls() -> None:
    """quadruped.yaml, 4 s, 3 control ticks (12.5 ms) of sensing and of actuation lag: with
    the lag above the joint-rate servo (as the published lag acts above a PD servo) every
    claim holds; the same lag at the joints makes the stand fall."""
    lag = "plant.params.randomise={sensing_delay: 3, actuation_delay: 3}"
    above = _run("quadruped.yaml", "timing.duration=4", lag,
                 "plant.params.randomise.delay_above=joints", seed=0)
    assert above.metrics["passed"], above.metrics["expectations"]
    assert above.metrics["plant"]["randomised"]["actuation_delay"] == 3
    everywhere = _run("quadruped.yaml", "timing.duration=4", lag, seed=0)
    assert everywhere.metrics["plant"]["fell"]


@pytest.mark.parametrize(("value", "message"), [
    ("jionts", "no level named 'jionts' (did you mean 'joints'?)"),
    ("body", "'body' is the top level"),
])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_bad_delay_above_is_one_located_line(value: str, message: str, command: str,
                                               tmp_path: Path) -> None:
    path, line = _located_error(tmp_path, command,
                                f"actuation_delay: 3\n      delay_above: {value}")
    assert line.startswith(f"{path}:6:7: plant.params.randomise.delay_above: {message}")


def _located_error(tmp_path: Path, command: str, randomise: str) -> tuple[Path, str]:
    """``hpct COMMAND`` on quadruped.yaml with ``randomise`` (YAML lines under it): it
    exits 2 with one located line, returned with the file's path."""
    path = tmp_path / "bad.yaml"
    path.write_text(f"extends: {CONFIGS / 'quadruped.yaml'}\nplant:\n  params:\n"
                    f"    randomise:\n      {randomise}\n")
    result = CliRunner().invoke(app, [command, str(path)])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and LOCATED.match(lines[0]), result.output
    return path, lines[0]


# ------------------------------------------------------------------ bad input


@pytest.mark.parametrize(("entry", "message"), [
    ("friction: []", "empty range"),
    ("friction: [1.0, 0.5]", "reversed"),
    ("friction: [.nan, 1.0]", "finite"),
    ("payload: [-1.0, .inf]", "finite"),
    ("friction: [-0.1, 1.0]", "never negative"),
    ("motor_strength: [0.0, 1.0]", "above 0"),
    ("link_mass_scale: [-1.0, 1.0]", "above 0"),
    ("payload: [-9.0, 1.0]", "no mass"),
    ("actuation_delay: -1", "never negative"),
    ("sensing_delay: [3, 1]", "reversed"),
    ("actuation_delay: 2.5", "whole number"),
    ("noise: {gyro: 0.1}", "no signal kind"),
    ("noise: {height: -1.0}", ">= 0"),
])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_bad_range_is_one_located_line(entry: str, message: str, command: str,
                                         tmp_path: Path) -> None:
    path, line = _located_error(tmp_path, command, entry)
    assert message in line
    assert f"{path}:" in line


@pytest.mark.parametrize("value", ["1.0", "-0.1", "{rod: 0.1}"])
def test_a_bad_cart_pole_fraction_is_one_located_line(value: str, tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(f"extends: {CONFIGS / 'pendulum.yaml'}\nplant:\n  params:\n"
                    f"    randomise:\n      physical: {value}\n")
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert LOCATED.match(result.output.strip()), result.output


def test_a_payload_a_urdf_base_cannot_carry_is_one_located_line(tmp_path: Path) -> None:
    """A URDF robot's base mass is known once loaded: the run says so, located."""
    path = tmp_path / "bad.yaml"
    path.write_text(f"extends: {CONFIGS / 'a1.yaml'}\ntiming: {{duration: 0.1}}\nplant:\n"
                    "  params:\n    randomise:\n      payload: -6\n")
    result = CliRunner().invoke(app, ["run", str(path)])
    assert result.exit_code == 2
    assert LOCATED.match(result.output.strip()) and "no mass" in result.output


def test_ranges_and_delays_parse() -> None:
    assert parse_range(2) == (2.0, 2.0) and parse_range([0.1, 3]) == (0.1, 3.0)
    assert parse_delay(3) == (3, 3) and parse_delay([0, 6]) == (0, 6)


# ------------------------------------------------------------------ sweeps


def _row(seed: int, passed: list[bool], drawn: dict[str, Any] | None = None) -> RunRow:
    metrics = {"passed": all(passed), "plant": {"randomised": drawn or {}},
               "expectations": [{"metric": f"m{i}", "passed": p}
                                for i, p in enumerate(passed)]}
    return RunRow(f"r{seed}", "s", 0, seed, {}, seed, "ok", "ok", metrics, 0.1, None, None,
                  None, None, None, 1)


def test_the_worst_draw_is_the_one_that_held_fewest_claims() -> None:
    rows = [_row(0, [True, True]), _row(1, [True, False], {"friction": 0.2}),
            _row(2, [False, False], {"friction": 0.1}), _row(3, [False, False])]
    plan = {"axes": {}, "runs": [[r.run_id, 0, i, r.seed] for i, r in enumerate(rows)]}
    found = episodes(plan, rows)
    assert found is not None and found["all_claims"] == 1
    worst = found["worst"]
    assert (worst["seed"], worst["held"], worst["failed"]) == (2, 0, ["m0", "m1"])
    assert worst["randomised"] == {"friction": 0.1}
    assert "worst draw: seed 2" in episodes_html(found) and "friction 0.1" in episodes_html(found)
    assert worst_draw({"runs": plan["runs"][:1]}, rows[:1], 2) is None


def test_a_robustness_sweep_prints_the_fraction_and_the_worst_draw(tmp_path: Path) -> None:
    """Three draws of the standing quadruped's union, shortened (plumbing only)."""
    result = CliRunner().invoke(app, [
        "sweep", str(ROOT / "sweeps" / "robust_quadruped.yaml"), "--seeds", "3",
        "--workers", "1", "-q", "--store", str(tmp_path / "s.sqlite"),
        "--set", "timing.duration=2.5", "--set", "disturbances=[]",
        "--set", "plant.params.randomise.delay_above=null"])  # the lag at the joints: falls
    assert result.exit_code in (0, 1), result.output
    assert "every claim" in result.output and "worst draw: seed" in result.output


def test_every_robustness_sweep_file_plans(tmp_path: Path) -> None:
    for name in ("quadruped", "hexapod_walk", "quadruped_trot", "quadruped_walk",
                 "a1_walk", "pendulum"):
        path = ROOT / "sweeps" / f"robust_{name}.yaml"
        result = CliRunner().invoke(app, ["sweep", str(path), "--dry-run", "--store",
                                          str(tmp_path / f"{name}.sqlite")])
        assert result.exit_code == 0, result.output
        assert "200 seeds" in result.output


# ------------------------------------------------------------------ acceptance (issue 31)
# The measured numbers (200 draws, seeds 0-199, and held-out 1000-1199) are in
# docs/robustness.md with their commands; these short checks stand for them.


def test_the_docs_give_each_factors_breaking_point_and_its_command() -> None:
    text = (ROOT / "docs" / "robustness.md").read_text()
    for config in ("quadruped", "hexapod_walk"):
        section = text.split(f"### Breaking points: {config}", 1)[1].split("\n## ", 1)[0]
        for factor in ("friction", "payload", "lag", "noise", "motor strength"):
            assert re.search(rf"^\| {factor} ", section, re.M), (config, factor)
        assert f"sweeps/factors_{config}.yaml" in section
    for name in ("quadruped", "hexapod_walk", "quadruped_trot", "quadruped_walk",
                 "a1_walk", "pendulum"):
        assert f"hpct sweep sweeps/robust_{name}.yaml" in text


LEGGED_GYM_NOISE = ("plant.params.randomise={noise: {joint_position: 0.01, "
                    "joint_velocity: 1.5, body_rate: 0.2}}")


def test_the_encoder_blend_keeps_the_stand_within_its_claims_under_sensor_noise() -> None:
    """quadruped.yaml under legged_gym's sensor noise (5 s): its claims hold with the joint
    rates blended with the encoders' (rate_of), and fail without the blend: the rate
    sensors' noise, integrated by the rate loops, makes the joints wander (the height
    leaves its 5 mm band; measured settling 4.7 s on this draw)."""
    blended = _run("quadruped.yaml", LEGGED_GYM_NOISE, "timing.duration=5", seed=0)
    assert blended.metrics["passed"], blended.metrics["expectations"]
    plain = _run("quadruped.yaml", LEGGED_GYM_NOISE, "timing.duration=5",
                 *(f"levels.joints.controllers.{i}.rate_of=null" for i in range(3)), seed=0)
    assert not plain.metrics["passed"]
    assert plain.metrics["controllers"]["height"]["settling_time"] > 2.0


@pytest.mark.xfail(strict=True, reason=(
    "issue 31: the standing quadruped under 0-6 ticks (25 ms) of actuation lag at the "
    "joints (without delay_above; above the joints it holds 48 ticks, 200 ms). Measured "
    "(docs/robustness.md): one tick breaks its claims (roll error 0.073 rad over 8 s, the "
    "joint-rate loops oscillating at 40 Hz), three ticks make it fall; no joint or body "
    "gains tried (57 candidates) held three ticks on a physical draw"))
def test_the_standing_quadruped_holds_its_claims_with_three_ticks_of_lag() -> None:
    """4 s with 3 control ticks (12.5 ms) of actuation lag: measured a fall."""
    result = _run("quadruped.yaml", "timing.duration=4",
                  "plant.params.randomise.actuation_delay=3", seed=0)
    assert result.metrics["passed"]


def _union(config: str) -> list[str]:
    """The sweep file's fixed overrides (the union of the published ranges), as --set."""
    import yaml

    data = yaml.safe_load((ROOT / "sweeps" / f"robust_{config}.yaml").read_text())
    return [f"{k}={json.dumps(v)}" for k, v in data["set"].items()]


def test_the_standing_quadruped_holds_its_claims_under_the_union_but_the_push() -> None:
    """Three draws of the union (its lag above the joints), at the config's own 8 s: every
    claim holds (measured 200/200 draws, docs/robustness.md)."""
    for seed in (0, 1, 2):
        overrides = [*_union("quadruped"), "timing.duration=8", "disturbances=[]"]
        assert _run("quadruped.yaml", *overrides, seed=seed).metrics["passed"], seed


@pytest.mark.xfail(strict=True, reason=(
    "issue 31 acceptance 1 (>= 99 % of draws): with the lag above the joints, measured "
    "25/200 draws (12.5 %, seeds 0-199) and 22/200 (11.0 %) held out (1000-1199) held "
    "every claim of quadruped.yaml "
    "under the union, none fell; the 1 m/s push at 15 s fails the rest (pitch over "
    "1 deg on 141 draws, the height out of its 5 mm band after it on 113), on feet that "
    "grip (friction under 0.5: 19 of 28 held; over 1: 1 of 139); with the lag at the "
    "joints 3/200 and 4/200 (docs/robustness.md)"))
def test_the_standing_quadruped_holds_its_claims_under_the_union() -> None:
    """Draw 0 of the union to 17 s, past the push at 15 s (measured: pitch error 0.031 rad
    against 0.01745, the height out of its band after the push)."""
    overrides = [*_union("quadruped"), "timing.duration=17"]
    assert _run("quadruped.yaml", *overrides, seed=0).metrics["passed"]


@pytest.mark.xfail(strict=True, reason=(
    "issue 31 acceptance 2 (>= 95 % of draws walking at 0.4 m/s, crawl 0.2, A1 0.6): with "
    "the lag above the joints, 30 draws (seeds 0-29), hexapod 6/30 and trot 5/30 held no "
    "fall and the speed within 15 %, every draw with 2 or more ticks falling (draw 0 has "
    "3; crawl 3/30, A1 1/30 with the encoder blend); with the lag at the joints, the "
    "issue-26 configs at 0.4 m/s under the union, 30 draws (seeds 0-29): hexapod 1/30 "
    "(3/30 with the joint rates blended with the encoders), trot 2/30 held no fall and the "
    "speed within 15 %; with the physical factors alone 30/30 and 28/30, with them and "
    "legged_gym's noise and the blend 30/30 and 25/30, with 0-6 ticks of lag 3/30 each; "
    "draw 0 fails both (docs/robustness.md)"))
@pytest.mark.parametrize(("config", "speed"), [
    ("hexapod_walk", 0.4), ("quadruped_trot", 0.4), ("quadruped_walk", 0.2),
    ("a1_walk", 0.6)])
def test_walking_at_the_issues_speed_holds_under_the_union(config: str,
                                                           speed: float) -> None:
    """Draw 0 of the union at the issue's speed (ramped over 4 s), the issue's claims."""
    claims = ("expect=[{metric: status, eq: ok}, {metric: plant.fell, eq: false}, "
              f"{{metric: plant.mean_vx, ge: {0.85 * speed}, le: {1.15 * speed}}}]")
    result = _run(f"{config}.yaml", *_union(config), claims,
                  f"references.vx={{waypoints: [[2.0, 0.0], [6.0, {speed}]]}}", seed=0)
    assert result.metrics["passed"]


def test_the_cart_pole_keeps_its_claims_under_the_union() -> None:
    """Issue 31 acceptance 3 (>= 95 % of draws): draws 0-2 of the cart-pole's union, the
    whole 24 s (a pymunk run is short), keep every claim of pendulum.yaml (measured
    200/200 draws, held out 197/200: docs/robustness.md)."""
    for seed in (0, 1, 2):
        result = _run("pendulum.yaml", *_union("pendulum"), seed=seed)
        assert result.metrics["passed"], (seed, result.metrics["expectations"])


def test_the_cart_pole_needs_its_blend_under_the_union() -> None:
    """Draw 2 of the cart-pole's union fails without ``bob_vx``'s blend with the bob
    position's rate (150/200 draws held without it): the blend is what holds it."""
    shipped = _run("pendulum.yaml", *_union("pendulum"), seed=2)
    assert shipped.metrics["passed"]
    plain = _run("pendulum.yaml", *_union("pendulum"), "levels.1.controllers.0.rate_of=null",
                 seed=2)
    assert not plain.metrics["passed"]
