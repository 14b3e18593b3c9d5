"""Issue 26: one walking config per robot takes every commanded speed, from standing still
to its top speed, forwards, backwards and sideways, changing only ``references``.

Runs are shortened to 20 s (walking from 2 s, the command ramped over 4 s, the window
[10, 20) s); the 60 s numbers of docs/results/walking.md come from
``docs/scripts/walking_matrix.py``. A goal the shortened run does not reach is a strict
xfail at the goal, its measured value and what binds in the reason.
"""

from __future__ import annotations

from typing import Any

import pytest

import hpct
from tests.conftest import CONFIGS

TOP = {"hexapod_walk": 0.8, "quadruped_trot": 0.8, "octopod_walk": 0.8, "quadruped_walk": 0.3}


def _walk(config: str, *overrides: str, duration: float = 20.0) -> dict[str, Any]:
    result = hpct.load(CONFIGS / f"{config}.yaml",
                       overrides=[f"timing.duration={duration}", *overrides]).run()
    assert result.status == "ok"
    return dict(result.metrics["plant"])


def _ramp(value: float) -> str:
    return f"{{waypoints: [[2.0, 0.0], [6.0, {value}]]}}"


CREEP = ("the leg odometry reads the speed low: loaded support feet creep forward in "
         "Bullet's contact (crawl at 0.25 m/s: 12 mm/s load-weighted, measured from the foot "
         "centres' world velocity; foot friction 2.0 does not change it), which no joint "
         "sensor sees")
A1 = ("the A1's leg odometry reads its speed low (stance feet creeping forward in "
      "Bullet's contact, as the built-in robots' do), so the surge loop, on the odometry, "
      "carries the body over the command (4-5 % at 0.25 and 0.4 m/s); faster, the "
      "reading falls further behind (at 0.8 m/s, 0.70 told 0.80 while the body makes "
      "0.83-1.00), the surge integral winds up to its limit 1.5, the body pitches 4-7 deg "
      "nose down, the stance feet sweep 0.26-0.33 m and it falls, no joint at its torque "
      "limit before the fall (the surge limited at 1.0 falls too: docs/urdf.md); 20 s "
      "runs:")
# acceptance 2 at 0.1, 0.25, 0.4 and 80 % of top; the top speed too, the project's claim
# (acceptance 1 asks only >= top: test_the_top_speed_is_reached)
SPEEDS = [
    ("hexapod_walk", 0.25, None), ("hexapod_walk", 0.4, None), ("hexapod_walk", 0.64, None),
    ("hexapod_walk", 0.8, f"measured 0.848 m/s (20 s run; 60 s: 0.848): {CREEP}"),
    ("quadruped_trot", 0.25, None), ("quadruped_trot", 0.4, None),
    ("quadruped_trot", 0.64, None),
    ("quadruped_trot", 0.8, f"measured 0.850 m/s (20 s and 60 s runs): {CREEP}"),
    ("octopod_walk", 0.4, None),
    ("octopod_walk", 0.8, None),
    ("quadruped_walk", 0.1, f"measured 0.106 m/s (20 s and 60 s runs): {CREEP}"),
    ("quadruped_walk", 0.25, f"measured 0.265 m/s (20 s run; 60 s: 0.264): {CREEP}"),
    ("quadruped_walk", 0.3, f"measured 0.324 m/s (20 s run; 60 s: 0.323, drift 4.1 %): "
     f"{CREEP}"),
    ("hexapod_walk", -0.4, None), ("quadruped_trot", -0.4, None),
    ("a1_walk", 0.1, f"{A1} measured 0.113 m/s, tilt 7.2 deg"),
    ("a1_walk", 0.25, None), ("a1_walk", 0.4, None),
    ("a1_walk", 0.6, f"{A1} measured 0.667 m/s, tilt 5.3 deg"),
    ("a1_walk", 0.8, f"{A1} it falls at 6.8 s (the command ramped to 0.8 by 6 s)"),
    ("a1_walk", 1.0, f"{A1} it falls (tilt 31 deg when it does)"),
]
CASES = [pytest.param(c, v, id=f"{c}-{v:g}",
                      marks=[pytest.mark.xfail(strict=True, reason=why)] if why else [])
         for c, v, why in SPEEDS]


def _fits(config: str, p: dict[str, Any]) -> None:
    assert p["fell"] is False
    assert p["max_rel_tilt_deg"] <= (8.0 if config == "quadruped_walk" else 5.0)
    assert p["lateral_drift"] <= 0.03 * p["distance"]


@pytest.mark.slow
@pytest.mark.parametrize(("config", "command"), CASES)
def test_the_same_config_walks_every_speed_within_five_percent(
        config: str, command: float) -> None:
    """Acceptance 2: within 5 % of the command, tilt <= 5 deg (crawl 8), lateral drift
    <= 3 % of the distance, no fall. The octopod at 0.8 m/s runs the full 60 s: its
    heading settles within about 15 s."""
    long = config == "octopod_walk" and command == 0.8
    p = _walk(config, f"references.vx={_ramp(command)}", duration=60.0 if long else 20.0)
    assert p["mean_vx"] == pytest.approx(command, rel=0.05)
    _fits(config, p)


@pytest.mark.slow
@pytest.mark.parametrize("config", ["hexapod_walk", "quadruped_trot", "quadruped_walk"])
def test_the_top_speed_is_reached(config: str) -> None:
    """Acceptance 1 (60 s runs, as the issue asks: the drift of 20 s runs is not the
    drift of 60): told its top speed (0.8 m/s, the crawl 0.3), at least that, tilt
    <= 5 deg (crawl 8), lateral drift <= 3 % of the distance (off the mean heading of the
    window's first 2 s), no fall (the octopod's 60 s run is in the test above)."""
    p = _walk(config, f"references.vx={_ramp(TOP[config])}", duration=60.0)
    assert p["mean_vx"] >= TOP[config]
    _fits(config, p)


@pytest.mark.slow
@pytest.mark.parametrize("config", [*sorted(TOP), "a1_walk"])
def test_told_zero_it_stands_still(config: str) -> None:
    """Acceptance 2: told 0 (stepping in place), |mean_vx| < 0.01 m/s."""
    p = _walk(config, "references.vx=0.0")
    assert p["fell"] is False
    assert abs(p["mean_vx"]) < 0.01 and abs(p["mean_vy"]) < 0.01


@pytest.mark.slow
@pytest.mark.parametrize("config", [
    "hexapod_walk",
    pytest.param("quadruped_trot", marks=pytest.mark.xfail(strict=True, reason=(
        "measured 0.2200 m/s told 0.2 (10.0 % over; 60 s: 0.220): " + CREEP)))])
def test_it_walks_sideways(config: str) -> None:
    """Sideways at 0.2 m/s, the same config: within 10 % (the issue gives no number for
    sideways; the project chose 10 %)."""
    p = _walk(config, "references.vx=0.0", f"references.vy={_ramp(0.2)}")
    assert p["fell"] is False
    assert p["mean_vy"] == pytest.approx(0.2, rel=0.1)


TURNS = [("hexapod_walk", 150.0, None), ("quadruped_trot", 90.0, None),
         ("a1_walk", 90.0, "measured 89.97 deg/s and a centroid drift of 0.098 m (20 s "
          "run), but a tilt of 8.4 deg, mostly roll (std 3.1 deg): turning, the trot "
          "loses its diagonal pairing (56 % of the ticks on three feet), no joint at its "
          "torque limit; pitch and roll at kp 6 tilt 8.2 deg turning and fall at 0.6 m/s; "
          "60 s: it falls at 41.4 s (docs/urdf.md)")]


@pytest.mark.slow
@pytest.mark.parametrize(("config", "rate"), [
    pytest.param(c, r, id=c, marks=[pytest.mark.xfail(strict=True, reason=why)] if why else [])
    for c, r, why in TURNS])
def test_the_same_config_turns_in_place(config: str, rate: float) -> None:
    """Acceptance 3: the hexapod >= 150 deg/s, the quadruped >= 90, the centroid within
    0.1 m of its mean position, tilt <= 5 deg."""
    import math

    p = _walk(config, "references.vx=0.0",
              f"references.yaw_rate={_ramp(round(math.radians(rate), 4))}")
    assert p["fell"] is False
    assert p["mean_yaw_rate_deg"] >= 0.99 * rate
    assert p["centroid_drift"] <= 0.1
    assert p["max_rel_tilt_deg"] <= 5.0


def test_fewer_gait_options() -> None:
    """Acceptance 6: at most half of the 19 gait options set before issue 26 (6 since
    hexapod_food_rough walks on the general hierarchy)."""
    import importlib.util

    from tests.conftest import ROOT

    spec = importlib.util.spec_from_file_location(
        "gait_options", ROOT / "docs/scripts/gait_options.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    used = module.options()
    assert "period" in used and "duty" in used  # it reads the configs
    assert len(used) <= 19 // 2


KICKS = ("disturbances=[{kind: velocity, target: body, random: {every: 3.0, magnitude: 0.5, "
         "axes: [0, 1], start: 3.0}}]")


@pytest.mark.slow
@pytest.mark.parametrize("config", ["hexapod_walk", "quadruped_trot"])
def test_kicked_every_3_s_while_walking_at_04(config: str) -> None:
    """Acceptance 4: 0.5 m/s kicks every 3 s (a seeded horizontal direction each) while
    walking at 0.4 m/s: no fall, and the speed kept within 5 % (seed 0, 20 s; seeds 0-9
    over 60 s in docs/results/walking.md)."""
    p = _walk(config, f"references.vx={_ramp(0.4)}", KICKS)
    assert p["fell"] is False
    assert p["mean_vx"] == pytest.approx(0.4, rel=0.05)


def _ground(kind: str) -> list[str]:
    if kind.startswith("rough"):
        return [f"plant.params.terrain={{kind: rough, amplitude: {kind[5:]}, cell: 0.15, "
                "size: 60.0}"]
    riser, way = kind[6:].split("-")
    landing = ", landing: 30.0" if way == "up" else ""
    return [f"plant.params.terrain={{kind: stairs, riser: {riser}, tread: 0.3, count: 5, "
            f"direction: {way}{landing}}}", "metrics.plant_window=[2.0, null]"]


UP = ("it falls (20 s, seed 0; 60 s: the hexapod clears 3 of 5 risers, 0.027 m/s, the trot "
      "0 of 5, 0.028 m/s): the front feet meet each riser unwarned on 5 cm steps; once a step "
      "has landed a riser higher the swings rise 10 cm, but the middle and rear feet still "
      "come down late on the lower tread, the tripod waits for support and the front feet "
      "lose the ground (the stairs configs' 11 cm steps climb at 0.1 m/s)")
TROT_ROUGH = ("it falls (20 s, seed 0; 30 s: at 10.6 s; 60 s: 0.008 m/s): the arrive swing "
              "rises higher on "
              "ground its feet have felt uneven, but a step is measured only over a plane of "
              "three other support feet, and the trot's touchdowns have two (measured "
              "against their mean it walked +-4 cm at 0.40 m/s on seeds 0-4, 30 s, but the "
              "A1's trot (a1_walk as of 82613a5), reading up to 5.1 cm that way on flat "
              "ground, then fell at 0.6 m/s)")
TERRAIN: list[tuple[str, str, str | None]] = [
    ("hexapod_walk", "rough0.04", None),
    ("hexapod_walk", "rough0.05", None),
    ("hexapod_walk", "stairs0.04-up", UP),
    ("hexapod_walk", "stairs0.04-down", None),
    ("hexapod_walk", "stairs0.06-down", None),
    ("hexapod_walk", "stairs0.08-down", None),
    ("quadruped_trot", "rough0.04", TROT_ROUGH),
    ("quadruped_trot", "stairs0.04-up", UP),
]


@pytest.mark.slow
@pytest.mark.parametrize(("config", "ground"), [
    pytest.param(c, g, id=f"{c}-{g}",
                 marks=[pytest.mark.xfail(strict=True, reason=why)] if why else [])
    for c, g, why in TERRAIN])
def test_the_same_config_on_terrain_at_04(config: str, ground: str) -> None:
    """Acceptance 4 on seed 0 (20 s; 60 s in docs/results/walking.md): the general
    config, only the terrain changed, told 0.4 m/s: no fall; rough ground at >= 70 % of
    the flat 0.407; all five risers crossed."""
    p = _walk(config, f"references.vx={_ramp(0.4)}", *_ground(ground))
    assert p["fell"] is False
    if ground.startswith("rough"):
        assert p["mean_vx"] >= 0.7 * 0.407
    else:
        assert p["stairs_cleared"] == 5
