"""The walking robot navigates (issue 13): food and landmarks, the senses of them, the
navigation metrics, and shortened navigation runs on the real pybullet plant. The
full-length numbers over seeds 0-9 are in docs/navigation.md."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hpct
from hpct.backends.legged.interface import describe
from hpct.backends.legged.objects import Food, Targets, scatter, senses
from hpct.backends.legged.params import LeggedParams
from hpct.config.errors import ConfigError
from tests.conftest import CONFIGS, shared_run


def test_senses_are_in_the_body_heading_frame() -> None:
    # a target straight behind a body heading +x, and to its left when it heads +y
    bearing, dist, ahead = senses(0.0, 0.0, 0.0, -3.0, 0.0)
    assert abs(abs(bearing) - math.pi) < 1e-12 and dist == 3.0 and ahead == 0.0
    bearing, dist, ahead = senses(1.0, 1.0, math.pi / 2, 0.0, 1.0 + 1e-9)
    assert bearing == pytest.approx(math.pi / 2) and dist == pytest.approx(1.0)
    bearing, _, ahead = senses(0.0, 0.0, 0.3, 2.0 * math.cos(0.5), 2.0 * math.sin(0.5))
    assert bearing == pytest.approx(0.2) and ahead == pytest.approx(2.0 * math.cos(0.2))


def test_scatter_is_seeded_inside_the_area_and_clear_of_the_start() -> None:
    food = Food(count=50, area=4.0, clear_start=0.5)
    a, b = scatter(food, 3), scatter(food, 3)
    assert np.array_equal(a, b) and not np.array_equal(a, scatter(food, 4))
    assert a.shape == (50, 2) and np.abs(a).max() <= 2.0
    assert np.hypot(a[:, 0], a[:, 1]).min() >= 0.5


def test_blobs_are_eaten_in_turn_and_the_senses_move_to_the_next() -> None:
    food = Food(count=2, eat_radius=0.15)
    t = Targets(food, np.array([[1.0, 0.0], [1.0, 1.0]]), np.zeros((0, 2)), 0.3)
    assert t.signals(0.0, 0.0, 0.0) == [0.0, 1.0, 1.0, 1.0]
    x = 0.0
    for k in range(200):  # walk along x to the first blob
        x = 0.005 * k
        eaten = t.update(0.01 * k, x, 0.0)
        if eaten:
            break
    assert eaten == [0] and x == pytest.approx(0.85, abs=0.006)
    bearing, dist, _, visible = t.signals(x, 0.0, 0.0)
    assert visible == 1.0 and bearing == pytest.approx(math.atan2(1.0, 1.0 - x))
    assert dist == pytest.approx(math.hypot(1.0 - x, 1.0))
    m = t.metrics()
    assert m["food_eaten"] == 1 and m["time_to_first_food"] == pytest.approx(0.01 * k)
    assert m["path_efficiency"] == pytest.approx(1.0, abs=0.01)  # a straight walk
    t.update(10.0, 1.0, 1.0)
    assert t.signals(1.0, 1.0, 0.0) == [0.0, 0.0, 0.0, 0.0]  # none left: nothing sensed
    assert t.metrics()["food_eaten"] == 2


def test_path_efficiency_counts_a_detour() -> None:
    """A landmark 2 m ahead (reached within 0.3 m) by way of a 1 m sidestep: 1.7 m
    straight over a track of 1 + |(1.75, -1)| m."""
    t = Targets(None, np.zeros((0, 2)), np.array([[2.0, 0.0]]), 0.3)
    for time, (x, y) in ((0.5, (0.0, 0.0)), (1.0, (0.0, 1.0)), (1.5, (1.75, 0.0))):
        t.update(time, x, y)
    m = t.metrics()
    assert m["landmark_reached"] and m["time_to_landmark"] == 1.5
    assert m["path_efficiency"] == pytest.approx(1.7 / (1.0 + math.hypot(1.75, 1.0)))


def test_the_track_is_sampled_so_sway_within_a_step_is_not_walking() -> None:
    """A body swaying +-1 cm at 5 Hz while it walks 1 m straight: efficiency stays ~1."""
    t = Targets(None, np.zeros((0, 2)), np.array([[1.3, 0.0]]), 0.3)
    for k in range(2401):
        time = 0.005 * k
        t.update(time, 0.1 * time, 0.01 * math.sin(2 * math.pi * 5 * time))
    assert t.metrics()["path_efficiency"] > 0.99


def test_the_interface_has_senses_and_metrics_only_when_asked() -> None:
    plain = describe(LeggedParams(body={"legs": 6}))
    assert not any(s.startswith(("food.", "landmark")) for s in plain.signals)
    assert "food_eaten" not in plain.metrics
    both = describe(LeggedParams(body={"legs": 6}, objects={
        "food": Food(), "landmarks": ((1.0, 2.0), (3.0, 0.0))}))
    assert {"food.bearing", "food.distance", "food.ahead", "food.visible",
            "landmark1.bearing", "landmark1.ahead"} <= set(both.signals)
    assert {"food_eaten", "time_to_first_food", "path_efficiency", "landmark_reached",
            "time_to_landmark"} <= set(both.metrics)


def test_a_sense_of_food_without_food_is_a_config_error(tmp_path) -> None:
    text = (CONFIGS / "hexapod_food.yaml").read_text()
    bad = tmp_path / "nofood.yaml"
    bad.write_text(text.replace("food: {count: 8, area: 4.0}}", "}"))
    with pytest.raises(ConfigError, match=r"food\.bearing"):
        hpct.load(bad)


@pytest.mark.slow
def test_hexapod_turns_round_and_walks_to_a_landmark_behind_it() -> None:
    """hexapod_landmark in full (45 s): the claims of issue 13 hold on seed 0 (seeds 0-9
    in docs/navigation.md)."""
    result = shared_run("hexapod_landmark.yaml")
    plant = result.metrics["plant"]
    assert plant["landmark_reached"] and plant["time_to_landmark"] < 40.0
    assert plant["path_efficiency"] >= 0.7 and not plant["fell"]


def test_hexapod_eats_its_first_blob_within_20_s() -> None:
    """A shortened forage (20 s): the robot finds and eats the nearest blob."""
    exp = hpct.load(CONFIGS / "hexapod_food.yaml",
                    overrides=["timing.duration=20", "expect=[]"])
    result = exp.run()
    plant = result.metrics["plant"]
    assert plant["food_eaten"] >= 1 and plant["time_to_first_food"] < 20.0
    assert not plant["fell"]


@pytest.mark.slow
def test_hexapod_eats_four_on_rough_ground_on_every_seed() -> None:
    """Issue 13, acceptance 3: at least 4 of 8 in 120 s on every seed (seeds 0-9 in
    docs/navigation.md; on the general walking hierarchy since issue 26, 8 of 8 on each):
    seed 7, which turned over at 37.0 s on the hierarchy before issue 26 without
    stance_inward."""
    result = hpct.load(CONFIGS / "hexapod_food_rough.yaml", seed=7,
                       overrides=["expect=[]"]).run()
    plant = result.metrics["plant"]
    assert not plant["fell"] and plant["food_eaten"] >= 4
