"""Every shipped config is an executable claim, and a reproducible one.

Each config's `expect:` claims are checked against the table below (the issues' acceptance
numbers, or the config's own stricter measured claim): a config may claim more, never
less, so loosening a YAML claim breaks a test. Each config in configs/ is then run in full:
its claims must all hold (what `hpct run` checks for its exit code), and a second run must
give exactly the same metrics (but wall time) and the same rollout. The first run is
shared with the scenario tests (tests.conftest.shared_run).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import hpct
from hpct.experiment import FINISHED
from tests.conftest import CONFIGS, shared_run

Claim = tuple[str, str, Any, tuple[float, float | None] | None]  # metric, op, bound, window
OK: Claim = ("status", "eq", "ok", None)
STANDS: Claim = ("plant.fell", "eq", False, None)
DEG1 = 0.01745  # 1 deg in rad
AFTER_RISE = (2.0, None)

# The claims each config must make, at least as strict as written here.
CLAIMS: dict[str, list[Claim]] = {
    # issue 2: the paper's linear cases (two-level step, two-leg push)
    "two_level": [OK, ("controllers.x.settling_time", "lt", 3.5, None),
                  ("controllers.x.final_error", "lt", 0.001, None)],
    "two_leg": [OK, ("controllers.height.settling_time", "lt", 4.0, (1.0, None)),
                ("controllers.pitch.settling_time", "lt", 6.0, (1.0, None)),
                ("controllers.height.final_error", "lt", 0.001, None),
                ("controllers.pitch.final_error", "lt", 0.001, None)],
    # issue 3: each 1 m step settles to 2 % in <= 6 s, pole within 30 deg, push recovered
    "pendulum": [OK, STANDS, ("plant.max_angle_deg", "lt", 30.0, None),
                 ("plant.hit_track_end", "eq", False, None),
                 ("controllers.bob_x.settling_time", "le", 6.0, (0.0, 9.0)),
                 ("controllers.bob_x.settling_time", "lt", 5.9, (9.0, 14.9)),
                 ("controllers.bob_x.settling_time", "le", 6.0, (14.0, None)),
                 ("controllers.bob_x.final_error", "lt", 0.02, None)],
    "pendulum_tilt": [OK, STANDS, ("controllers.bob_x.settling_time", "lt", 6.0, None),
                      ("plant.final_angle_deg", "gt", -0.5, None),
                      ("plant.final_angle_deg", "lt", 0.5, None)],
    # issue 18: no swing-up from hanging down; the cart runs away but never hits an end
    "pendulum_down": [OK, ("plant.fell", "eq", True, None),
                      ("plant.hit_track_end", "eq", False, None),
                      ("plant.min_angle_deg", "gt", 50.0, None),
                      ("plant.final_angle_deg", "gt", 90.0, None),
                      ("plant.cart_travel", "gt", 1000.0, None),
                      ("controllers.bob_x.final_error", "gt", 1000.0, None)],
    # issue 4: rise within 2 s, height <= 5 mm RMS, pitch and roll within 1 deg (any legs)
    **{name: [OK, STANDS, ("controllers.height.settling_time", "lt", 2.0, None),
              ("plant.height_rms_error", "le", 0.005, None),
              *([("controllers.height.rms_error", "le", 0.005, AFTER_RISE)]
                if name == "quadruped" else []),
              ("controllers.pitch.max_abs_error", "le", DEG1, AFTER_RISE),
              ("controllers.roll.max_abs_error", "le", DEG1, AFTER_RISE)]
       for name in ("quadruped", "hexapod", "octopod")},
    # issue 18: the IK baseline stands; a repeated linkage row leaves yaw uncorrected and
    # turns it into roll (15 roll + 8 yaw = 0)
    "quadruped_ik": [OK, STANDS, ("controllers.height.settling_time", "lt", 3.0, None),
                     ("plant.height_rms_error", "le", 0.001, None),
                     ("plant.max_world_tilt_deg", "lt", 1.0, None)],
    "quadruped_repeated_row": [OK, STANDS,
                               ("controllers.height.settling_time", "lt", 2.0, (0.0, 3.0)),
                               ("controllers.yaw.final_error", "gt", 0.002, None),
                               ("controllers.roll.final_error", "gt", 0.001, None),
                               ("controllers.roll.final_error", "lt", 0.002, None)],
    # issue 4: +-4 cm rough ground, tilt within 3 deg, no fall
    "quadruped_rough": [OK, STANDS, ("plant.max_rel_tilt_deg", "le", 3.0, None),
                        ("controllers.pitch.max_abs_error", "le", 0.05236, AFTER_RISE),
                        ("controllers.roll.max_abs_error", "le", 0.05236, AFTER_RISE),
                        ("plant.height_rms_error", "le", 0.01, None)],
    # issue 4: 1 m/s kicks every 3 s for 30 s, no fall
    "quadruped_push": [OK, STANDS,
                       ("controllers.height.settling_time", "lt", 2.0, (0.0, 3.0))],
    # issue 4: after remove_leg no fall and height within 3 cm of target for 20 s
    **{name: [OK, STANDS, ("plant.legs_removed", "eq", 1, None),
              ("plant.max_height_error", "le", 0.03, None)]
       for name in ("quadruped_leg_loss", "hexapod_leg_loss")},
    # issue 4: 3 random linkage entries, it stands
    "quadruped_noisy_linkage": [OK, STANDS, ("plant.height_rms_error", "le", 0.01, None),
                                ("plant.max_rel_tilt_deg", "le", 5.0, None)],
    # issue 5: 2 m traverse within 1 cm and 1 deg; 3 cm with +-30 % Jacobian noise;
    # through vertical d lift/d dipper changes sign; 4 and 6 joints equalised within 1 deg
    "backhoe": [OK, ("plant.path_max_deviation", "le", 0.01, None),
                ("plant.tilt_max_error_deg", "le", 1.0, None),
                ("plant.dlift_djoint2_min", "gt", 0.0, None),
                ("controllers.reach.final_error", "lt", 0.005, None)],
    "backhoe_noisy": [OK, ("plant.path_max_deviation", "le", 0.03, None),
                      ("plant.tilt_max_error_deg", "le", 1.0, None),
                      ("plant.dlift_djoint2_min", "gt", 0.0, None),
                      ("controllers.reach.final_error", "lt", 0.02, None)],
    "backhoe_strokes": [OK, ("plant.path_max_deviation", "le", 0.01, None),
                        ("plant.tilt_max_error_deg", "le", 1.0, None),
                        ("controllers.lift.final_error", "lt", 0.005, None)],
    "backhoe_vertical_dipper": [OK, ("plant.path_max_deviation", "le", 0.01, None),
                                ("plant.tilt_max_error_deg", "le", 1.0, None),
                                ("plant.dlift_djoint2_min", "lt", -1.0, None),
                                ("plant.dlift_djoint2_max", "gt", 0.4, None),
                                ("controllers.reach.final_error", "lt", 0.005, None)],
    **{name: [OK, ("plant.path_max_deviation", "le", 0.01, None),
              ("plant.tilt_max_error_deg", "le", 1.0, None),
              ("plant.equalise_max_error_deg", "le", 1.0, None),
              ("controllers.reach.final_error", "lt", 0.005, None)]
       for name in ("backhoe4", "arm6")},
    # issue 18: the equaliser a3 - k a2 at k = 0.5 and 2 (k = 2 misses 1 cm / 1 deg:
    # 14.5 mm, 1.32 deg); switched off, the arm folds while holding its start pose
    "backhoe4_k_half": [OK, ("plant.path_max_deviation", "le", 0.01, None),
                        ("plant.tilt_max_error_deg", "le", 1.0, None),
                        ("plant.equalise_max_error_deg", "le", 1.0, None),
                        ("controllers.reach.final_error", "lt", 0.005, None)],
    "backhoe4_k2": [OK, ("plant.path_max_deviation", "le", 0.02, None),
                    ("plant.tilt_max_error_deg", "le", 1.5, None),
                    ("plant.equalise_max_error_deg", "le", 0.5, None),
                    ("controllers.reach.final_error", "lt", 0.005, None)],
    "backhoe4_no_equaliser": [OK, ("plant.path_max_deviation", "le", 0.05, (0.0, 1.5)),
                              ("plant.equalise_max_error_deg", "le", 2.0, (0.0, 1.5)),
                              ("plant.equalise_max_error_deg", "gt", 90.0, None),
                              ("plant.tilt_max_error_deg", "gt", 90.0, None),
                              ("plant.path_max_deviation", "gt", 1.0, None),
                              ("plant.max_torque_fraction", "ge", 1.0, None)],
    # issue 6: stands 30 s, height, pitch and sway settle after steps, splay force <= 5 %
    # of the weight; 3 joints: consecutive joints within 2 deg
    "biped2d": [OK, STANDS,
                ("controllers.height.settling_time", "lt", 2.0, (2.9, 7.9)),
                ("controllers.pitch.settling_time", "lt", 2.0, (7.9, 12.9)),
                ("controllers.sway.settling_time", "lt", 2.0, (12.9, 17.9)),
                ("controllers.height.max_abs_error", "lt", 0.0025, (22.0, 30.0)),
                ("controllers.pitch.max_abs_error", "lt", 0.005, (22.0, 30.0)),
                ("controllers.sway.max_abs_error", "lt", 0.0015, (22.0, 30.0)),
                ("plant.splay_force_max", "le", 0.05, None)],
    "biped2d_3joint": [OK, STANDS,
                       ("controllers.height.settling_time", "lt", 2.0, (1.9, 4.9)),
                       ("controllers.pitch.settling_time", "lt", 2.0, (4.9, 7.9)),
                       ("controllers.sway.settling_time", "lt", 2.0, (7.9, 10.9)),
                       ("controllers.height.max_abs_error", "lt", 0.0025, (15.0, None)),
                       ("controllers.pitch.max_abs_error", "lt", 0.005, (15.0, None)),
                       ("controllers.sway.max_abs_error", "lt", 0.0015, (15.0, None)),
                       ("plant.splay_force_max", "le", 0.05, None),
                       ("plant.equalise_max_error_deg", "le", 2.0, None),
                       ("plant.equalise_peak_error_deg", "le", 2.0, None)],
    # issue 26: walking at 0.1 m/s, mean_vx within 5 % (the crawl 10 %), lateral drift
    # under 3 % of the ~2 m walked, tilt relative to the feet under 5 deg (the crawl 8),
    # over the plant window [10, end)
    **{name: [OK, STANDS, ("plant.mean_vx", "ge", low, None),
              ("plant.mean_vx", "le", high, None),
              ("plant.lateral_drift", "lt", 0.06, None),
              ("plant.max_rel_tilt_deg", "lt", tilt, None),
              ("plant.touchdown_error", "lt", 0.02, None)]
       for name, low, high, tilt in (("hexapod_walk", 0.095, 0.105, 5.0),
                                     ("octopod_walk", 0.095, 0.105, 5.0),
                                     ("quadruped_walk", 0.09, 0.11, 8.0),
                                     ("quadruped_trot", 0.095, 0.105, 5.0))},
    # issue 12: turning in place, quadruped >= 30 and hexapod >= 60 deg/s, each within
    # 20 % of its command, the body within 0.25 body lengths (0.125 m) of its mean position
    # over the window (about one full turn for the quadruped); an arc of vx 0.2 m/s and
    # 0.4 rad/s within 20 % of the 0.5 m radius
    "hexapod_turn": [OK, STANDS, ("plant.mean_yaw_rate_deg", "ge", 60.0, None),
                     ("plant.mean_yaw_rate_deg", "le", 1.2 * 74.48, None),
                     ("plant.centroid_drift", "le", 0.125, None),
                     ("plant.max_rel_tilt_deg", "lt", 5.0, None)],
    # (issue 26: the quadruped within 0.1 m, tilt within 5 deg; the arc within 15 %)
    "quadruped_turn": [OK, STANDS, ("plant.mean_yaw_rate_deg", "ge", 0.8 * 40.11, None),
                       ("plant.mean_yaw_rate_deg", "le", 1.2 * 40.11, None),
                       ("plant.centroid_drift", "le", 0.1, None),
                       ("plant.max_rel_tilt_deg", "lt", 5.0, None)],
    "hexapod_arc": [OK, STANDS, ("plant.turn_radius", "ge", 0.425, None),
                    ("plant.turn_radius", "le", 0.575, None),
                    ("plant.max_rel_tilt_deg", "lt", 5.0, None)],
    # issue 12: +-4 cm rough ground, no fall, at least 70 % of the flat-ground mean_vx
    # (hexapod_walk 0.107, quadruped_trot 0.100 m/s), tilt to the feet within 5 deg
    **{name: [OK, STANDS, ("plant.mean_vx", "ge", vx, None),
              ("plant.max_rel_tilt_deg", "le", 5.0, None)]
       for name, vx in (("hexapod_walk_rough", 0.079), ("quadruped_walk_rough", 0.072))},
    # issue 12: five 4 cm risers up and down: the body centre passes all five and gains
    # (loses) at least 90 % of their 0.2 m
    "hexapod_stairs_up": [OK, STANDS, ("plant.stairs_cleared", "eq", 5, None),
                          ("plant.climbed", "ge", 0.18, None)],
    "hexapod_stairs_down": [OK, STANDS, ("plant.stairs_cleared", "eq", 5, None),
                            ("plant.climbed", "le", -0.18, None)],
    "quadruped_stairs_up": [OK, STANDS, ("plant.stairs_cleared", "eq", 5, None),
                            ("plant.climbed", "ge", 0.18, None)],
    "quadruped_stairs_down": [OK, STANDS, ("plant.stairs_cleared", "eq", 5, None),
                              ("plant.climbed", "le", -0.18, None)],
    # issue 12's goal: five 8 cm risers up and down (hexapod, a wave gait)
    # issue 12: 0.5 m/s kicks every 3 s while walking: no fall, >= 70 % of the unpushed
    # 0.107 m/s; a leg lost at 10 s while walking: no fall, walks on within 15 % of its
    # 0.1 m/s command (the 50 % of the speed before the loss is checked in
    # test_walking_disturbances.py); the standing quadruped on three legs survives 1 m/s
    # kicks every 3 s for 30 s
    "hexapod_walk_push": [OK, STANDS, ("plant.mean_vx", "ge", 0.075, None),
                          ("plant.touchdown_error", "lt", 0.02, None)],
    "hexapod_walk_leg_loss": [OK, STANDS, ("plant.legs_removed", "eq", 1, None),
                              ("plant.mean_vx", "ge", 0.085, (12.0, None))],
    "quadruped_leg_loss_push": [OK, STANDS, ("plant.legs_removed", "eq", 1, None),
                                ("plant.max_height_error", "le", 0.03, None)],
    # issue 13: a landmark 3 m behind, reached within 40 s, path efficiency >= 0.7; the
    # forage of 8 blobs over 4 m x 4 m in 120 s: at least 5 eaten (hexapod), 3 (quadruped)
    "hexapod_landmark": [OK, STANDS, ("plant.landmark_reached", "eq", True, None),
                         ("plant.time_to_landmark", "lt", 40.0, None),
                         ("plant.path_efficiency", "ge", 0.7, None)],
    "hexapod_food": [OK, STANDS, ("plant.food_eaten", "ge", 5, None)],
    "quadruped_food": [OK, STANDS, ("plant.food_eaten", "ge", 3, None)],
    # issue 13: on +-4 cm rough ground the hexapod still eats at least 4 of 8 in 120 s
    "hexapod_food_rough": [OK, STANDS, ("plant.food_eaten", "ge", 4, None)],
    # issue 15: each URDF model (pybullet:urdf) rises from its rest pose to its standing
    # height and holds it within 5 mm RMS, pitch and roll within 1 deg, no fall
    **{name: [OK, STANDS, ("controllers.height.settling_time", "lt", 2.5, None),
              ("plant.height_rms_error", "le", 0.005, None),
              ("controllers.pitch.max_abs_error", "le", DEG1, AFTER_RISE),
              ("controllers.roll.max_abs_error", "le", DEG1, AFTER_RISE)]
       for name in ("a1", "laikago", "aliengo", "mini_cheetah")},
    # issue 15: the A1 kicked (0.5 m/s every 3 s), on flat and on +-2 cm rough ground: no
    # fall (10 of 10 seeds in docs/urdf.md)
    **{name: [OK, STANDS, ("plant.max_rel_tilt_deg", "le", 4.0, None),
              ("plant.height_rms_error", "le", 0.004, None)]
       for name in ("a1_push", "a1_rough")},
    # issue 15: the A1 walks at >= 0.1 m/s (10 s to the end), no fall
    "a1_walk": [OK, STANDS, ("plant.mean_vx", "ge", 0.1, None)],
    # issue 27: Gymnasium envs; an episode ends terminated or truncated (docs/gymnasium.md)
    "gym_cartpole": [("status", "eq", "truncated", None),
                     ("plant.episode_steps", "eq", 500, None),
                     ("plant.return", "ge", 475.0, None)],
    "gym_mountaincar": [("status", "eq", "terminated", None),
                        ("plant.return", "ge", 90.0, None)],
    **{name: [("status", "eq", "terminated", None), ("plant.final_reward", "gt", 50.0, None),
              ("plant.return", "ge", 200.0, None)]
       for name in ("gym_lunarlander", "gym_lunarlander_discrete")},
    # issue 27: it trots the 1000 steps without falling over, at 0.5 m/s or more
    "gym_ant": [("status", "eq", "truncated", None), ("plant.x_velocity_mean", "ge", 0.5, None)],
    # issue 27: it walks at least half the course without a fall (a fall's last reward is
    # -100; reaching the end terminates the episode too)
    "gym_bipedalwalker": [("plant.final_reward", "gt", -100.0, None),
                          ("plant.hull_x_final", "ge", 46.7, None)],
}
# The one config whose full run is quick enough for `-m "not slow"`; CI runs them all.
FAST = {"two_level"}
OPS = ("lt", "le", "gt", "ge", "eq", "ne")
PATHS = sorted(CONFIGS.glob("*.yaml"))


def _claims(path: Path) -> list[Claim]:
    """A config's `expect:` block (its own or its base's) as (metric, op, bound, window),
    one per comparison."""
    from hpct.config.loader import read_document

    expect = read_document(path).data.get("expect") or []
    out: list[Claim] = []
    for e in expect:
        window = None if e.get("window") is None else tuple(
            None if w is None else float(w) for w in e["window"])
        out += [(e["metric"], op, e[op], window) for op in OPS if op in e]
    return out


def _at_least(op: str, bound: Any, wanted: Any) -> bool:
    if op in ("lt", "le"):
        return bound <= wanted
    if op in ("gt", "ge"):
        return bound >= wanted
    return bool(bound == wanted and type(bound) is type(wanted))


def _run(path: Path, seed: int | None = None, overrides: list[str] | None = None) -> tuple:
    result = hpct.load(path, overrides=overrides, seed=seed).run()
    metrics = {k: v for k, v in result.metrics.items() if k != "wall_time"}
    return result, metrics


def _params(marked: bool, fast: set[str] = FAST) -> list[Any]:
    return [pytest.param(p, id=p.stem, marks=[] if p.stem in fast or not marked
                         else [pytest.mark.slow]) for p in PATHS]


@pytest.mark.parametrize("path", _params(marked=False))
def test_claims_are_at_least_the_tables(path: Path) -> None:
    """The config claims every number of CLAIMS (same metric, comparison and window), at
    least as strictly, and nothing the table does not list."""
    assert path.stem in CLAIMS, f"{path.name}: add its claims to CLAIMS in {__file__}"
    wanted = sorted(CLAIMS[path.stem], key=repr)
    have = sorted(_claims(path), key=repr)
    assert [c[:2] + c[3:] for c in have] == [c[:2] + c[3:] for c in wanted], \
        f"{path.name}: the expect: block's claims differ from CLAIMS"
    loosened = [(h, w[2]) for h, w in zip(have, wanted, strict=True)
                if not _at_least(h[1], h[2], w[2])]
    assert not loosened, f"{path.name}: claims looser than CLAIMS: {loosened}"


def test_the_table_catches_a_loosened_claim(tmp_path: Path) -> None:
    text = (CONFIGS / "quadruped.yaml").read_text()
    assert "{metric: plant.height_rms_error, le: 0.005}" in text
    loose = tmp_path / "quadruped.yaml"
    loose.write_text(text.replace("{metric: plant.height_rms_error, le: 0.005}",
                                  "{metric: plant.height_rms_error, le: 0.006}"))
    with pytest.raises(AssertionError, match="looser"):
        test_claims_are_at_least_the_tables(loose)
    tight = tmp_path / "quadruped.yaml"
    tight.write_text(text.replace("le: 0.005}", "le: 0.004}"))
    test_claims_are_at_least_the_tables(tight)


@pytest.mark.parametrize("path", _params(marked=True))
def test_claims_hold(path: Path) -> None:
    result = shared_run(path)
    failed = [e["claim"] for e in result.metrics["expectations"] if not e["passed"]]
    assert result.status in FINISHED and not failed, failed
    assert result.metrics["expectations"], "a shipped config states its claims"


# a config of more physics steps than this (60 s of a 240 Hz pybullet plant; the 120 s
# navigation runs, and biped2d_3joint: 120,000 steps of 0.25 ms) is repeated over its first
# SHORT_STEPS steps (30 s of pybullet, 1.8 s of the biped; events and claims that lie later
# left out), twice, instead of in full; its full run is still checked once, by
# test_claims_hold
REPEAT_STEPS, SHORT_STEPS = 14_400, 7_200


@pytest.mark.parametrize("path", _params(marked=True, fast=set()))
def test_repeats_exactly(path: Path) -> None:
    resolved = hpct.load(path).resolved
    steps = resolved.model.timing.duration / resolved.physics_dt
    if steps > REPEAT_STEPS:
        short = [f"timing.duration={SHORT_STEPS * resolved.physics_dt:g}",
                 "disturbances=[]", "expect=[]", "metrics={}"]
        first, _ = _run(path, overrides=short)
        second, metrics_b = _run(path, overrides=short)
    else:
        first = shared_run(path)
        second, metrics_b = _run(path)
    metrics_a = {k: v for k, v in first.metrics.items() if k != "wall_time"}
    assert metrics_a == metrics_b
    for name in ("perception", "reference", "output", "command"):
        assert np.array_equal(getattr(first.rollout, name), getattr(second.rollout, name),
                              equal_nan=True)


def test_seed_reaches_the_noise_stream(tmp_path: Path) -> None:
    """Different seeds draw different linkage noise (the seed is really used)."""
    text = (CONFIGS / "two_leg.yaml").read_text().replace(
        "        pitch: {x_rate: -1.0, y_rate: 1.0}\n",
        "        pitch: {x_rate: -1.0, y_rate: 1.0}\n      noise: {scale: 0.3}\n")
    path = tmp_path / "noisy.yaml"
    path.write_text(text)
    short = ["timing.duration=3"]
    _, a = _run(path, seed=1, overrides=short)
    _, b = _run(path, seed=2, overrides=short)
    _, c = _run(path, seed=1, overrides=short)
    assert a["controllers"] != b["controllers"]
    assert a == c
