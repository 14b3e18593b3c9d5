"""The gait level and the linkage rewrite it drives (issue 11): control core only, no
physics. The walking scenarios themselves are in test_walking.py."""

from __future__ import annotations

import numpy as np
import pytest

from hpct.config.models import Gait
from hpct.control.gait import (
    DESCEND,
    SEEK,
    STANCE,
    SWING,
    GaitSequencer,
    GaitSettings,
    body_shift,
    channel_names,
    channel_perceptions,
    default_min_support,
    mirrored,
    offsets,
    regroup,
    shift_weights,
    support_margin,
    support_offsets,
    travel_orders,
)
from hpct.control.hierarchy import RoleSwitch
from hpct.control.linkage import JacobianLinkage, PartialJacobianLinkage

DT = 0.01


def _settings(legs: int = 4, pattern: str = "wave", **kw: float) -> GaitSettings:
    o = offsets(pattern, legs)
    args = dict(offsets=tuple(o), period=1.0, duty=0.75, step_height=0.05,
                min_support=default_min_support(o), start=0.0)
    args.update(kw)
    return GaitSettings.of(**args)


def _perceptions(feet: np.ndarray, contact: np.ndarray) -> np.ndarray:
    legs = np.concatenate([feet, contact[:, None]], axis=1).ravel()
    return np.concatenate([np.zeros(3), legs])


def _home(legs: int) -> np.ndarray:
    feet = np.zeros((legs, 3))
    feet[:, 0] = np.repeat(np.linspace(0.25, -0.25, legs // 2), 2)
    feet[:, 1] = np.tile([0.3, -0.3], legs // 2)
    feet[:, 2] = -0.28
    return feet


def test_named_gaits_for_any_even_number_of_legs() -> None:
    assert offsets("wave", 4) == [0.25, 0.75, 0.0, 0.5]  # rear left first, then front left
    assert offsets("tripod", 6) == [0.0, 0.5, 0.5, 0.0, 0.0, 0.5]
    assert offsets("trot", 4) == [0.0, 0.5, 0.5, 0.0]  # diagonal pairs
    for legs in range(4, 13, 2):
        for name in ("wave", "ripple", "tripod"):
            o = offsets(name, legs)
            assert len(o) == legs and all(0.0 <= x < 1.0 for x in o)
        assert len(set(offsets("wave", legs))) == legs  # one leg at a time
    # crawl: the wave's order, a side's steps back to back, the other side half a cycle on
    assert offsets("crawl", 4, duty=0.85) == [0.15, 0.65, 0.0, 0.5]
    assert offsets("crawl", 6, duty=0.9) == [0.2, 0.7, 0.1, 0.6, 0.0, 0.5]
    assert default_min_support(offsets("wave", 6)) == 3  # a support triangle
    assert default_min_support(offsets("tripod", 6)) == 3
    assert default_min_support(offsets("trot", 4)) == 2
    with pytest.raises(ValueError, match="unknown gait"):
        offsets("gallop", 4)


def test_the_order_runs_from_the_trailing_legs_whichever_way_it_walks() -> None:
    """Backwards the pairs are taken front to back; sideways each pair steps across the
    body, trailing leg first. The sequencer takes the order of the direction nearest the
    stride once no leg is stepping, with a band against switching back and forth."""
    crawl = offsets("crawl", 4, duty=0.85)
    assert mirrored(crawl) == [0.0, 0.5, 0.15, 0.65]  # front left first, then rear left
    assert mirrored(offsets("ripple", 6)) == pytest.approx([0.0, 0.5, 1 / 3, 5 / 6, 2 / 3,
                                                            1 / 6])
    assert mirrored(mirrored(crawl)) == crawl
    orders = travel_orders("crawl", 4, 0.85)
    assert orders["left"] == (0.15, 0.0, 0.65, 0.5)  # front right, front left, rear right..
    assert orders["right"] == (0.0, 0.15, 0.5, 0.65)
    assert set(travel_orders("ripple", 6, 0.75)) == {"forward", "backward"}
    gait = GaitSequencer(_settings(travel_offsets=tuple(travel_orders("wave", 4, 0.75)
                                                        .items()), start=2.0), DT)
    home, contact = _home(4), np.ones(4)
    for _ in range(201):  # the direction is that of the stride over about a cycle (1 s)
        gait.update(np.array([-0.1, 0.0, 0.0]), _perceptions(home, contact))
    # backwards, the front left leg (0) lifts first, not the rear left (2)
    assert gait.travel == "backward" and gait.state[0] == SWING and gait.state[2] == STANCE
    assert gait.land[0][0] == pytest.approx(home[0, 0] - 0.05)
    for _ in range(20):  # the stride turns to the left: its mean swings round, but the
        # order waits while leg 0 is stepping
        gait.update(np.array([0.0, 0.3, 0.0]), _perceptions(home, np.array([0, 1, 1, 1.])))
    assert gait.travel == "backward" and gait.mean_stride[1] > 0.05
    for _ in range(10):  # a stride that swings to and fro within a cycle does not count
        gait.update(np.array([-0.5, 0.0, 0.0]), _perceptions(home, contact))
        gait.update(np.array([0.5, 0.0, 0.0]), _perceptions(home, contact))
    assert gait.state[0] == STANCE and gait.travel == "backward"
    for _ in range(20):
        gait.update(np.array([0.0, 0.3, 0.0]), _perceptions(home, contact))
    assert gait.travel == "left"


def test_channels_name_every_output() -> None:
    names = channel_names(4)
    assert names[:3] == ["stride_vx", "stride_vy", "stride_yaw_rate"]
    assert names[3:7] == ["leg0_step_x", "leg0_step_y", "leg0_step_z", "leg0_stance"]
    assert len(names) == GaitSequencer(_settings(), DT).size


def test_a_due_leg_lifts_swings_forward_and_lands_on_contact() -> None:
    gait = GaitSequencer(_settings(), DT)
    home = _home(4)
    contact = np.ones(4)
    stride = np.array([0.1, 0.0, 0.0])
    out = gait.update(stride, _perceptions(home, contact))
    # leg 2 (rear left, offset 0) is due first and the other three bear load: it lifts
    assert gait.state[2] == SWING and (gait.state[[0, 1, 3]] == STANCE).all()
    assert out[3 + 4 * 2 + 3] == 0.0 and out[3 + 4 * 0 + 3] == 1.0
    # it is sent half a stride ahead of home: 0.1 m/s * 1 s / 2
    np.testing.assert_allclose(gait.land[2], home[2] + [0.05, 0.0, 0.0])
    feet = home.copy()
    heights = []
    contact[2] = 0.0
    for _ in range(12):  # mid-swing: the target rises on the arc
        out = gait.update(stride, _perceptions(feet, contact))
        heights.append(out[3 + 4 * 2 + 2])
    assert max(heights) > home[2, 2] + 0.04
    contact[2] = 1.0  # sensed touchdown after most of the swing ends it early
    for _ in range(10):
        gait.update(stride, _perceptions(feet, contact))
    assert gait.state[2] == STANCE and gait.touchdowns == 1


def test_no_leg_lifts_without_enough_support_and_the_cycle_waits() -> None:
    gait = GaitSequencer(_settings(), DT)
    contact = np.array([1.0, 0.0, 1.0, 1.0])  # leg 1 bears no load
    for _ in range(50):
        gait.update(np.zeros(3), _perceptions(_home(4), contact))
    assert (gait.state == STANCE).all()  # leg 2 is due but only two others bear load
    assert gait.phase == pytest.approx(DT)  # and the cycle holds for it
    contact[1] = 1.0
    gait.update(np.zeros(3), _perceptions(_home(4), contact))
    assert gait.state[2] == SWING


def test_a_late_foot_keeps_descending_and_the_phase_waits() -> None:
    gait = GaitSequencer(_settings(), DT)
    home, contact = _home(4), np.ones(4)
    gait.update(np.zeros(3), _perceptions(home, contact))
    contact[2] = 0.0
    for _ in range(30):  # past the swing time (0.25 s), no touchdown
        out = gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[2] == DESCEND
    phase = gait.phase
    z1 = out[3 + 4 * 2 + 2]
    out = gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.phase == phase  # waiting for the late foot
    assert out[3 + 4 * 2 + 2] < z1 < home[2, 2]  # still going down, below home
    contact[2] = 1.0
    gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[2] == STANCE
    for _ in range(2):  # the next leg (0) lifts, then the cycle goes on
        gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[0] == SWING and gait.phase > phase


def test_feet_are_sent_no_further_than_reach_and_turn_about_the_centre() -> None:
    gait = GaitSequencer(_settings(reach=0.08), DT)
    home = _home(4)
    gait.update(np.array([1.0, 0.0, 0.0]), _perceptions(home, np.ones(4)))
    np.testing.assert_allclose(gait.land[2, :2] - home[2, :2], [0.08, 0.0])
    gait = GaitSequencer(_settings(), DT)
    gait.update(np.array([0.0, 0.0, 0.2]), _perceptions(home, np.ones(4)))
    # yaw rate w about the centre: the rear-left foot (x -0.25, y 0.3) is sent along
    # (-w y, w x) * period / 2
    np.testing.assert_allclose(gait.land[2, :2] - home[2, :2], [-0.03, -0.025])


def _turning(home: np.ndarray, stride: list[float], **kw: float) -> GaitSequencer:
    settings = _settings(**kw)
    gait = GaitSequencer(settings.replace(turn="rotate"), DT)
    lead = np.array([0.0])  # the heading_lead channel perceives body.yaw (unused)
    gait.update(np.array(stride), np.concatenate([_perceptions(home, np.ones(4)), lead]))
    return gait


def _rot(a: float) -> np.ndarray:
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


def test_rotate_turns_the_homes_about_the_footprint_centre_and_leads_the_heading() -> None:
    """turn: rotate with yaw rate w: the lifted foot is sent to its home turned by
    w * period / 4 about the footprint centre, and the heading lead is the same angle; a
    translation is added as for linear; every foot is scaled down together to reach."""
    home = _home(4)
    home[:, 0] += 0.1  # footprint centre at (0.1, 0), not the body origin
    gait = _turning(home, [0.0, 0.0, 0.8])
    assert channel_names(4, lead=True)[-1] == "heading_lead" and gait.size == 3 + 16 + 1
    phi = 0.8 * 1.0 / 4
    centre = np.array([0.1, 0.0])
    np.testing.assert_allclose(gait.land[2, :2], centre + _rot(phi) @ (home[2, :2] - centre))
    assert gait.land[2, 2] == home[2, 2]
    assert gait.lead(np.array([0.0, 0.0, 0.8])) == pytest.approx(phi)
    out = gait.update(np.array([0.0, 0.0, 0.8]),
                      np.concatenate([_perceptions(home, np.ones(4)), [0.0]]))
    assert out[-1] == pytest.approx(phi)
    gait = _turning(home, [0.1, 0.0, -0.8], reach=0.3)  # an arc: turned, then moved
    expect = centre + _rot(-phi) @ (home[2, :2] - centre) + [0.05, 0.0]
    np.testing.assert_allclose(gait.land[2, :2], expect)
    # 2 rad/s wants 0.5 rad (0.19 m for a foot 0.39 m out): all scaled to a 0.1 m reach
    gait = _turning(home, [0.0, 0.0, 2.0], reach=0.1)
    land = gait._landings(np.array([0.0, 0.0, 2.0]))
    moved = np.hypot(*(land - home)[:, :2].T)
    assert moved.max() == pytest.approx(0.1)
    scaled = np.arctan2(*(land[2, :2] - centre)[::-1]) - np.arctan2(*(home[2, :2] - centre)[::-1])
    assert gait.lead(np.array([0.0, 0.0, 2.0])) == pytest.approx(scaled)


def test_a_rotated_foot_swings_round_the_footprint_centre() -> None:
    """Mid-swing the foot is on the circle about the centre (the feet of a turn in place
    keep their distance from it), not on the chord, which cuts inside."""
    home = _home(4)
    gait = _turning(home, [0.0, 0.0, 2.0], reach=0.3)
    radius = np.hypot(*home[2, :2])
    gait.progress[2] = 0.5
    mid = gait._arc(2)
    assert np.hypot(mid[0], mid[1]) == pytest.approx(radius)
    chord = 0.5 * (gait.lift[2, :2] + gait.land[2, :2])
    assert np.hypot(*chord) < radius - 0.005


def test_nothing_steps_before_start() -> None:
    gait = GaitSequencer(_settings(start=0.5), DT)
    for _ in range(40):
        out = gait.update(np.array([0.1, 0, 0]), _perceptions(_home(4), np.ones(4)))
    assert (gait.state == STANCE).all() and (out[6::4] == 1.0).all()


# the quadruped's crawl: the two steps on a side back to back
SIDES = (0.15, 0.65, 0.0, 0.5)  # front left, front right, rear left, rear right


def _shifting(**kw: float) -> GaitSettings:
    args = dict(offsets=SIDES, period=1.0, duty=0.85, step_height=0.05, min_support=3,
                shift=0.5, shift_lead=0.2)
    args.update(kw)
    return GaitSettings.of(**args)


def test_shift_channels_follow_the_leg_channels_and_perceive_the_body() -> None:
    names, signals = channel_names(4, shift=True), channel_perceptions(4, shift=True)
    assert names[-2:] == ["surge_shift", "sway_shift"]
    assert signals[-2:] == ["body.surge", "body.sway"]  # `matching` links them below
    assert names[:-2] == channel_names(4)
    assert len(names) == GaitSequencer(_shifting(), DT).size
    assert GaitSequencer(_shifting(shift=0.0), DT).size == len(channel_names(4))


def test_shift_window_rises_before_the_lift_holds_through_the_swing_and_falls() -> None:
    local = np.array([0.5, 0.79, 0.9, 0.999, 0.0, 0.1, 0.2, 0.35, 0.5])
    w = shift_weights(local, 0.15, 0.2)
    assert w[0] == 0.0 and w[1] == 0.0  # far from the swing
    assert 0.0 < w[2] < 1.0 and w[3] == pytest.approx(1.0, abs=1e-4)  # rising
    assert w[4] == 1.0 and w[5] == 1.0  # through the swing [0, 0.15)
    assert 0.0 < w[6] < 1.0 and w[7] == 0.0 and w[8] == 0.0  # falling, then gone


def test_support_offset_points_to_the_centroid_of_the_other_feet() -> None:
    d = support_offsets(_home(4))
    # rear left (x -0.25, y 0.3) lifting: the other three's centroid is forward and right
    np.testing.assert_allclose(d[2], [0.25 / 3, -0.1])
    np.testing.assert_allclose(d.sum(axis=0), [0.0, 0.0], atol=1e-12)


def test_the_body_shifts_away_from_the_stepping_side_and_crosses_between_sides() -> None:
    s = _shifting()
    d = support_offsets(_home(4))

    def shift(phase: float) -> np.ndarray:
        return body_shift((phase - np.array(SIDES)) % 1.0, d, s)

    # the rear left leg lifts at phase 0: the body is already to the right, and forward
    # (less than half of d: the front left's window is rising)
    at_lift = shift(0.0)
    assert at_lift[1] == pytest.approx(0.5 * d[2, 1]) and 0.02 < at_lift[0] < 0.5 * d[2, 0]
    # between the two left steps (phase 0.15) it is halfway, straight to the right
    between = shift(0.15)
    assert between[1] == pytest.approx(-0.05) and abs(between[0]) < 1e-9
    # through both left swings it stays on the right; through both right swings, left
    assert all(shift(p)[1] < -0.02 for p in np.arange(0.0, 0.3, 0.01))
    assert all(shift(p)[1] > 0.02 for p in np.arange(0.5, 0.8, 0.01))
    # it crosses over in the four-foot phase between the sides, smoothly
    path = np.array([shift(p) for p in np.arange(0.0, 1.0, 0.005)])
    assert np.abs(np.diff(path, axis=0)).max() < 0.01


def test_the_sequencer_outputs_the_shift_once_walking() -> None:
    gait = GaitSequencer(_shifting(start=0.05), DT)
    perceptions = np.concatenate([_perceptions(_home(4), np.ones(4)), [0.0, 0.0]])
    out = gait.update(np.zeros(3), perceptions)
    assert (out[-2:] == 0.0).all()  # standing: no shift
    for _ in range(6):
        out = gait.update(np.zeros(3), perceptions)
    assert out[-1] < -0.04 and out[-2] > 0.0  # rear left due: forward and to the right


def test_a_support_foot_off_the_ground_is_lowered_again_without_holding_the_cycle() -> None:
    gait = GaitSequencer(_shifting(reseat_after=0.05), DT)
    home = _home(4)
    perceptions = np.concatenate([_perceptions(home, np.ones(4)), [0.0, 0.0]])
    gait.update(np.zeros(3), perceptions)
    assert gait.state[2] == SWING
    perceptions[3 + 4 * 1 + 3] = 0.0  # the front right foot is rocked off the ground
    for _ in range(4):
        out = gait.update(np.zeros(3), perceptions)
    assert gait.state[1] == STANCE  # not yet: 40 ms
    phase = gait.phase
    for _ in range(3):
        out = gait.update(np.zeros(3), perceptions)
    assert gait.state[1] == DESCEND and gait.reseating[1] and gait.reseats == 1
    assert out[3 + 4 * 1 + 3] == 0.0  # handed to its foot controllers
    assert out[3 + 4 * 1 + 2] < home[1, 2]  # and sent down from where it is
    assert gait.phase > phase  # the cycle goes on
    perceptions[3 + 4 * 1 + 3] = 1.0
    gait.update(np.zeros(3), perceptions)
    assert gait.state[1] == STANCE and not gait.reseating[1]


def test_role_switch_scales_body_rows_by_stance_and_foot_rows_by_swing() -> None:
    matrix = np.ones((3, 4))  # rows: a body controller, then two foot controllers
    switch = RoleSwitch(np.array([0, 0, 1, -1]), np.array([[True], [False], [False]]))
    out = switch.apply(matrix, np.array([1.0, 0.0]))  # leg 0 supports, leg 1 steps
    np.testing.assert_array_equal(out, [[1, 1, 0, 1], [0, 0, 1, 0], [0, 0, 1, 0]])


def test_partial_jacobian_linkage_refreshes_only_its_rows() -> None:
    calls = []

    def jac(_: object, wrt: object) -> np.ndarray:
        calls.append(1)
        return np.full((1, 2), float(len(calls)))

    inner = JacobianLinkage(jac, ["leg0.foot.z"], np.ones((1, 1)), ["a", "b"], every=2)
    link = PartialJacobianLinkage(np.array([[5.0, 6.0], [0.0, 0.0]]), [1], inner)
    link.update(0)
    np.testing.assert_array_equal(link.matrix, [[5, 6], [1, 1]])
    link.update(1)  # not due
    np.testing.assert_array_equal(link.matrix, [[5, 6], [1, 1]])
    link.update(2)
    np.testing.assert_array_equal(link.matrix, [[5, 6], [2, 2]])


def test_a_support_foot_off_the_ground_reaches_down_for_it_only_with_seek() -> None:
    """seek: a supporting foot sensed off the ground leaves the body rows and is sent
    down from where it is until it senses the ground; it is no support for another leg's
    lift. Without seek it stays a support leg (the default, as before)."""
    home = _home(4)
    contact = np.array([1.0, 0.0, 1.0, 1.0])  # leg 1 hangs over a hollow
    plain = GaitSequencer(_settings(), DT)
    plain.update(np.zeros(3), _perceptions(home, contact))
    assert plain.state[1] == STANCE
    gait = GaitSequencer(_settings(seek=True), DT)
    depth = []
    for _ in range(10):
        out = gait.update(np.zeros(3), _perceptions(home, contact))
        depth.append(home[1, 2] - out[3 + 4 * 1 + 2])
    assert gait.state[1] == SEEK and out[3 + 4 * 1 + 3] == 0.0  # a foot row, not a body row
    np.testing.assert_allclose(out[3 + 4 * 1:3 + 4 * 1 + 2], home[1, :2])  # straight down
    assert depth[-1] == pytest.approx(10 * 0.3 * DT) and np.all(np.diff(depth) > 0)
    assert gait.state[2] == STANCE and gait.waiting  # leg 2 is due, two others bear load
    contact[1] = 1.0
    gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[1] == STANCE


def test_before_walking_a_hanging_foot_reaches_down_only_with_seek_standing() -> None:
    """seek_standing: before the first lift a foot sensed off the ground (for
    reseat_after) is sent straight down until it senses the ground, so the robot stands
    on every foot; without it all feet stay on the body rows until walking begins."""
    home = _home(4)
    contact = np.array([1.0, 1.0, 1.0, 0.0])  # leg 3 hangs as the robot stands up
    plain = GaitSequencer(_settings(start=1.0), DT)
    for _ in range(20):
        out = plain.update(np.zeros(3), _perceptions(home, contact))
    assert (plain.state == STANCE).all() and out[3 + 4 * 3 + 3] == 1.0
    gait = GaitSequencer(_settings(start=1.0, seek_standing=True, reseat_after=0.05), DT)
    for _ in range(4):  # not yet off the ground for 0.05 s
        out = gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[3] == STANCE
    for _ in range(16):
        out = gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[3] == SEEK and out[3 + 4 * 3 + 3] == 0.0  # a foot row now
    assert out[3 + 4 * 3 + 2] < home[3, 2] and gait.phase == 0.0  # going down; no walking
    contact[3] = 1.0
    out = gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[3] == STANCE and out[3 + 4 * 3 + 3] == 1.0


@pytest.mark.parametrize("search", [None, 0.05])
def test_a_foot_that_can_reach_no_further_down_is_stepped_again(search: float | None) -> None:
    """search_depth: a late foot that stays that far above where it is sent (it can go
    no further and has found no ground) is stepped again, to its home; without it the
    foot is sent ever deeper while the cycle waits."""
    gait = GaitSequencer(_settings(search_depth=search), DT)
    home, contact = _home(4), np.ones(4)
    gait.update(np.zeros(3), _perceptions(home, contact))  # leg 2 lifts
    contact[2] = 0.0
    feet = home.copy()
    for _ in range(60):  # the swing ends (0.25 s) and the foot finds nothing below home
        gait.update(np.zeros(3), _perceptions(feet, contact))
    if search is None:
        assert gait.state[2] == DESCEND and gait.depth[2] > 0.05 and gait.searches == 0
    else:
        assert gait.searches >= 1 and gait.state[2] in (SWING, DESCEND)
        assert gait.depth[2] <= search + 0.3 * DT + 1e-9 or gait.state[2] == SWING
        np.testing.assert_allclose(gait.land[2], home[2])  # stepped again, to its home


def test_a_clear_swing_rises_before_it_moves_and_lands_from_above() -> None:
    """swing: clear: up to step_height above the higher of lift-off and landing before
    the foot moves forward, down only once it is over the landing point."""
    gait = GaitSequencer(_settings(swing="clear", step_height=0.06), DT)
    gait.lift[0] = (0.0, 0.3, -0.30)
    gait.land[0] = (0.08, 0.3, -0.26)  # a higher tread ahead
    path = []
    for s in np.linspace(0.0, 1.0, 101):
        gait.progress[0] = s
        path.append(gait._arc(0))
    x, z = np.array(path)[:, 0], np.array(path)[:, 2]
    np.testing.assert_allclose(path[0], gait.lift[0], atol=1e-12)
    np.testing.assert_allclose(path[-1], gait.land[0], atol=1e-12)
    assert z.max() == pytest.approx(-0.26 + 0.06)
    # wherever a 4 cm riser lies in the step, the foot is 1 cm above it: it has risen
    # before it has moved 1 mm forward, and it descends only within 1 mm of the landing
    between = (x > 0.001) & (x < 0.079)
    assert between.sum() > 30 and np.all(z[between] > -0.25)
    arc = GaitSequencer(_settings(step_height=0.06), DT)  # the default sine arc does not
    arc.lift[0], arc.land[0] = gait.lift[0], gait.land[0]
    low = []
    for s in np.linspace(0.0, 1.0, 101):
        arc.progress[0] = s
        foot = arc._arc(0)
        low.append(0.001 < foot[0] < 0.079 and foot[2] <= -0.25)
    assert any(low)
# ------------------------------------------------------------ disturbances (issue 12)


def test_support_margin_is_the_distance_to_the_hull_edge() -> None:
    square = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    assert support_margin(square, np.zeros(2)) == pytest.approx(1.0)
    assert support_margin(square, np.array([0.5, 0.0])) == pytest.approx(0.5)
    assert support_margin(square, np.array([2.0, 0.0])) == pytest.approx(-1.0)
    assert support_margin(square[:2], np.zeros(2)) == -np.inf  # two feet hold nothing


def test_regroup_finds_the_fewest_stable_groups_for_the_legs_that_remain() -> None:
    home = _home(6)
    legs = [1, 2, 3, 4, 5]  # the front left leg is lost
    groups = regroup(home, legs)
    assert groups is not None and len(groups) == 3  # two groups would leave two feet down
    assert sorted(i for g in groups for i in g) == legs
    centre = home[legs, :2].mean(axis=0)
    for g in groups:
        down = [i for i in legs if i not in g]
        assert len(down) >= 3 and support_margin(home[down, :2], centre) > 0.0
    assert regroup(home, list(range(6))) == [[0, 3, 4], [1, 2, 5]]  # six: the tripod
    assert regroup(_home(4), [1, 2, 3]) is None  # three legs cannot step at all


def _cycle(o: list[float], **kw: object) -> GaitSettings:
    """Settings of a 0.8 s cycle at duty 0.5 over offsets ``o`` (three legs down)."""
    return GaitSettings.of(offsets=tuple(o), period=0.8, duty=0.5, step_height=0.05,
                           min_support=3, **kw)


def _regrouping(legs: int = 6) -> GaitSequencer:
    o = offsets("tripod", legs)
    return GaitSequencer(_cycle(o, regroup=True), DT)


def _with_attached(feet: np.ndarray, contact: np.ndarray, attached: np.ndarray) -> np.ndarray:
    return np.concatenate([_perceptions(feet, contact), attached])


def test_a_lost_leg_is_never_stepped_and_the_rest_are_regrouped() -> None:
    gait = _regrouping()
    assert gait.size == 3 + 5 * 6 and len(channel_names(6, attached=True)) == gait.size
    home, contact, attached = _home(6), np.ones(6), np.ones(6)
    gait.update(np.zeros(3), _with_attached(home, contact, attached))
    assert gait.state[0] == SWING  # the tripod's first group lifts
    attached[0] = contact[0] = 0.0  # leg 0 is lost mid-swing
    out = gait.update(np.zeros(3), _with_attached(home, contact, attached))
    assert gait.state[0] == STANCE and not gait.present[0] and gait.regroup_pending
    np.testing.assert_array_equal(out[-6:], attached)  # the attached channels pass on
    lifted: set[int] = set()
    for _ in range(400):  # 4 s: the other swinging legs land, then the five regroup
        for i in range(6):
            contact[i] = 0.0 if gait.state[i] == SWING and gait.progress[i] < 0.7 else 1.0
        contact[0] = 0.0
        gait.update(np.zeros(3), _with_attached(home, contact, attached))
        lifted |= set(np.flatnonzero(gait.state == SWING).tolist())
        assert gait.state[0] == STANCE
    assert gait.groups is not None and len(gait.groups) == 3
    assert gait.duty == pytest.approx(2.0 / 3.0)
    assert gait.period == pytest.approx(3 * 0.4)  # each group keeps the tripod's swing
    assert lifted == {1, 2, 3, 4, 5}


def _lose_leg0(gait: GaitSequencer, ticks: int = 400, extra: int = 0) -> np.ndarray:
    """Walk in place, lose leg 0 after a tick, run on; the last output. ``extra``: the
    channels between the legs' and the attached ones (their perceptions are 0)."""
    home, contact, attached = _home(6), np.ones(6), np.ones(6)

    def y() -> np.ndarray:
        return np.concatenate([_perceptions(home, contact), np.zeros(extra), attached])

    out = gait.update(np.zeros(3), y())
    attached[0] = 0.0
    for _ in range(ticks):
        for i in range(6):
            contact[i] = 0.0 if gait.state[i] == SWING and gait.progress[i] < 0.7 else 1.0
        contact[0] = 0.0
        out = gait.update(np.zeros(3), y())
    return out


def test_rehome_moves_the_homes_part_way_under_the_body_and_holds_it_over_them() -> None:
    o = offsets("tripod", 6)
    gait = GaitSequencer(_cycle(o, regroup=True, rehome=0.4), DT)
    names = channel_names(6, shift=True, attached=True)
    assert gait.size == len(names) and names[3 + 4 * 6:3 + 4 * 6 + 2] == [
        "surge_shift", "sway_shift"]
    assert channel_perceptions(6, shift=True, attached=True)[3 + 4 * 6:3 + 4 * 6 + 2] == [
        "body.surge", "body.sway"]
    home = _home(6)
    out = gait.update(np.zeros(3), np.concatenate([_perceptions(home, np.ones(6)),
                                                   np.zeros(2), np.ones(6)]))
    np.testing.assert_array_equal(out[27:29], 0.0)  # six legs: the body over their centroid
    gait.reset()
    out = _lose_leg0(gait, extra=2)
    assert gait.groups is not None
    legs = [1, 2, 3, 4, 5]
    c = home[legs, :2].mean(axis=0)  # (-0.05, -0.06): back and right of the body's centre
    assert gait.home is not None
    np.testing.assert_allclose(gait.home[legs, :2], home[legs, :2] - 0.4 * c)
    np.testing.assert_allclose(gait.home[:, 2], home[:, 2])
    # the body is held 0.6 of the way from the centroid of the remaining feet (which the
    # body's surge and sway are measured from) to where it stood on all six
    np.testing.assert_allclose(out[27:29], -0.6 * c)
    np.testing.assert_allclose(gait.home[legs, :2].mean(axis=0) + out[27:29], 0.0,
                               atol=1e-12)  # the homes' centre is the body's
    # a step is aimed at the new home (in place: no stride)
    gait.state[1] = STANCE
    gait._lift(1, home[1], np.zeros(3))
    np.testing.assert_allclose(gait.land[1, :2], home[1, :2] - 0.4 * c)


def test_rehome_needs_regroup() -> None:
    base = {"pattern": "tripod", "period": 0.6, "duty": 0.5}
    assert Gait(**base, leg_loss="regroup", rehome=0.5).rehome == 0.5
    with pytest.raises(ValueError, match="leg_loss: regroup"):
        Gait(**base, rehome=0.5)


def test_without_rehome_the_homes_stay_and_no_shift_channels_appear() -> None:
    gait = _regrouping()
    assert gait.size == 3 + 5 * 6
    _lose_leg0(gait)
    assert gait.groups is not None and gait.home is not None
    np.testing.assert_array_equal(gait.home, _home(6))


def test_a_recovering_gait_lifts_a_group_whole_or_not_at_all() -> None:
    o = offsets("tripod", 6)
    gait = GaitSequencer(_cycle(o, recover=True), DT)
    home, contact = _home(6), np.ones(6)
    contact[5] = 0.0  # a foot of the other group hangs (a kick lifted it)
    gait.update(np.zeros(3), _perceptions(home, contact))
    # group {0, 3, 4} would leave two feet down: none of it lifts, the cycle waits and
    # the hanging foot is lowered until it is sensed down again
    assert (gait.state[[0, 3, 4]] == STANCE).all() and gait.waiting
    assert gait.state[5] == DESCEND
    contact[5] = 1.0
    gait.update(np.zeros(3), _perceptions(home, contact))
    gait.update(np.zeros(3), _perceptions(home, contact))
    assert (gait.state[[0, 3, 4]] == SWING).all()
    plain = GaitSequencer(_cycle(o), DT)
    contact[5] = 0.0
    plain.update(np.zeros(3), _perceptions(home, contact))
    assert plain.state[0] == SWING and plain.state[4] == STANCE  # half lifted, waiting


@pytest.mark.parametrize("timed", [False, True])
def test_a_timed_swing_goes_on_while_the_cycle_waits(timed: bool) -> None:
    """Leg 1 is due 0.1 cycle after leg 0 but cannot lift while leg 0 is off the ground
    (two others bear load, three are needed), so the central phase holds. A phase-driven
    swing holds with it, mid-air; a timed swing goes on and comes down after its swing
    time (0.4 s), so leg 1 can lift once leg 0 is down."""
    settings = _settings(offsets=(0.0, 0.1, 0.5, 0.6), duty=0.6, timed_swing=timed)
    gait = GaitSequencer(settings, DT)
    home, contact = _home(4), np.ones(4)
    gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[0] == SWING
    contact[0] = 0.0
    for _ in range(60):
        gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.waiting and gait.state[1] == STANCE
    if not timed:
        assert gait.state[0] == SWING  # held at phase 0.11, not far into its swing
        assert gait.progress[0] == pytest.approx(0.11 / 0.4)
        return
    assert gait.state[0] == DESCEND
    contact[0] = 1.0
    for _ in range(2):
        gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[0] == STANCE and gait.state[1] == SWING


@pytest.mark.parametrize("inward", [None, 0.05])
def test_a_support_foot_drawn_in_under_its_hip_is_stepped_out(inward: float | None) -> None:
    """stance_inward: a support foot drawn in toward the centre line (8 cm here) is stepped
    again, out to where a lift now lands, while enough other feet hold the body; one
    drawn in less than the band stays, and without the option every support foot stays."""
    gait = GaitSequencer(_settings(legs=6, stance_inward=inward), DT)
    home, contact = _home(6), np.ones(6)
    gait.update(np.zeros(3), _perceptions(home, contact))  # the first leg of the wave lifts
    lifted = set(np.flatnonzero(gait.state == SWING))
    a, b = (int(i) for i in np.flatnonzero(gait.state == STANCE)[:2])
    feet = home.copy()
    feet[a, 1] -= np.sign(feet[a, 1]) * 0.08  # drawn in toward the centre line
    feet[b, 1] -= np.sign(feet[b, 1]) * 0.03  # less than the band
    gait.update(np.zeros(3), _perceptions(feet, contact))
    assert gait.state[b] == STANCE
    if inward is None:
        assert gait.state[a] == STANCE and gait.outward == 0
    else:
        assert gait.state[a] == SWING and gait.outward == 1
        np.testing.assert_allclose(gait.land[a], home[a])  # zero stride: lands at home
    assert set(np.flatnonzero(gait.state == SWING)) - {a} == lifted


# ----------------------------------------------------------------------------- issue 26


def test_a_neutral_landing_is_half_the_stances_travel_ahead_of_home() -> None:
    """landing: neutral sends a foot stride x duty x period / 2 ahead (stride: x period / 2)."""
    home, contact = _home(4), np.ones(4)
    stride = np.array([0.1, 0.0, 0.0])
    for landing, ahead in (("stride", 0.05), ("neutral", 0.1 * 0.75 * 1.0 / 2)):
        gait = GaitSequencer(_settings(landing=landing), DT)
        gait.update(stride, _perceptions(home, contact))
        assert gait.state[2] == SWING
        np.testing.assert_allclose(gait.land[2], home[2] + [ahead, 0.0, 0.0])


def test_the_placement_loop_lands_the_feet_ahead_of_a_body_that_runs_ahead() -> None:
    """Support feet behind their homes (the body ahead of its footprint): the placement
    loop integrates that offset into every landing, within reach; off, landings stay."""
    home, contact = _home(4), np.ones(4)
    behind = home - [0.02, 0.0, 0.0]
    for gain, expect in ((0.0, 0.0), (2.0, 2.0 * 0.02 * 10 * DT)):
        gait = GaitSequencer(_settings(placement=gain, start=0.0), DT)
        gait.update(np.zeros(3), _perceptions(home, contact))  # homes taken
        contact_now = contact.copy()
        contact_now[2] = 0.0  # leg 2 is stepping: not support
        for _ in range(10):
            gait.update(np.zeros(3), _perceptions(behind, contact_now))
        np.testing.assert_allclose(gait.place, [expect, 0.0], atol=1e-12)
    gait = GaitSequencer(_settings(placement=1e6, reach=0.03), DT)
    gait.update(np.zeros(3), _perceptions(home, contact))
    gait.update(np.zeros(3), _perceptions(behind, contact_now))
    assert np.hypot(*gait.place) == pytest.approx(0.03)


def test_an_arriving_swing_travels_first_then_goes_down_past_the_landing() -> None:
    from hpct.control.gait.settings import StepSettings
    from hpct.control.gait.swing import ARRIVE_DEPTH, ARRIVE_MOVE, swing_point

    step = StepSettings(swing="arrive", step_height=0.05)
    a, b = np.array([-0.05, 0.2, -0.28]), np.array([0.05, 0.2, -0.28])
    np.testing.assert_allclose(swing_point(a, b, 0.0, step, None), a)
    at_move = swing_point(a, b, ARRIVE_MOVE, step, None)
    assert at_move[0] == pytest.approx(b[0]) and at_move[2] > b[2]  # over it, still up
    end = swing_point(a, b, 1.0, step, None)
    np.testing.assert_allclose(end, b - [0.0, 0.0, ARRIVE_DEPTH])


def test_a_late_foot_of_an_arriving_swing_does_not_hold_the_cycle() -> None:
    """(With two others enough support, so that the next leg may lift meanwhile.)"""
    gait = GaitSequencer(_settings(swing="arrive", min_support=2), DT)
    home, contact = _home(4), np.ones(4)
    gait.update(np.zeros(3), _perceptions(home, contact))
    contact[2] = 0.0
    for _ in range(30):  # past the swing time (0.25 s), no touchdown
        gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.state[2] == DESCEND
    phase = gait.phase
    gait.update(np.zeros(3), _perceptions(home, contact))
    assert gait.phase > phase  # the cycle goes on while the foot descends


def test_an_arriving_swing_clears_the_ground_it_is_given() -> None:
    from hpct.control.gait.settings import StepSettings
    from hpct.control.gait.swing import swing_point

    step = StepSettings(swing="arrive", step_height=0.05)
    a, b = np.array([-0.05, 0.2, -0.28]), np.array([0.05, 0.2, -0.28])
    top = max(swing_point(a, b, s, step, None, -0.20)[2] for s in np.linspace(0, 1, 101))
    assert top == pytest.approx(-0.15)  # step_height over the riser, not over lift-off
    flat = max(swing_point(a, b, s, step, None)[2] for s in np.linspace(0, 1, 101))
    assert flat == pytest.approx(-0.23)


def test_a_rear_foot_clears_the_tread_the_feet_ahead_stand_on() -> None:
    """The wave lifts the rear left leg first; the front feet stand 8 cm higher (a riser
    between the pairs): the arrive swing goes step_height over them."""
    gait = GaitSequencer(_settings(swing="arrive"), DT)
    feet, contact = _home(4), np.ones(4)
    feet[:2, 2] = -0.20
    stride = np.array([0.1, 0.0, 0.0])
    top = -np.inf
    for _ in range(20):
        out = gait.update(stride, _perceptions(feet, contact))
        contact[2] = 0.0  # leg 2 has lifted
        top = max(top, out[3 + 4 * 2 + 2])
    assert gait.state[2] == SWING
    assert top == pytest.approx(-0.15, abs=2e-3)  # (sampled each tick), not -0.23


def test_with_the_arrive_swing_a_support_foot_off_the_ground_reaches_down() -> None:
    """After SEEK_AFTER (20 ms) off the ground, not at once; the arc swing leaves it."""
    for swing, after in (("arrive", SEEK), ("arc", STANCE)):
        gait = GaitSequencer(_settings(swing=swing), DT)
        home, contact = _home(4), np.ones(4)
        gait.update(np.zeros(3), _perceptions(home, contact))
        contact[1] = 0.0  # leg 1 (front right) is not due at the start
        gait.update(np.zeros(3), _perceptions(home, contact))
        assert gait.state[1] == STANCE  # 10 ms off: still support
        gait.update(np.zeros(3), _perceptions(home, contact))
        assert gait.state[1] == after


def test_a_step_that_lands_off_the_plane_of_the_other_feet_raises_the_swings() -> None:
    """Flat ground, however the body sways: no extra height; a step that lands 4 cm off
    its lift-off's height over the plane of the other support feet: step_height more."""
    from hpct.control.gait.settings import StepSettings
    from hpct.control.gait.terrain import UNEVEN_BAND, Unevenness

    step, a, b = StepSettings(step_height=0.05, reach=0.15), np.zeros(3), np.zeros(3)
    b[0] = 0.15  # a step of reach: the whole amount
    feet, down = _home(4), np.ones(4, dtype=bool)
    uneven = Unevenness(4)
    uneven.start(feet)
    down[0] = False
    tilted = feet.copy()
    tilted[:, 2] += 0.01 + 0.05 * tilted[:, 0]  # the body rose 1 cm and pitched 3 deg
    uneven.lift(0, feet, down)
    uneven.touch(0, tilted, down)
    assert uneven.value == pytest.approx(0.0, abs=1e-9)
    assert uneven.extra(step, a, b) == 0.0
    uneven.lift(0, feet, down)
    feet[0, 2] += 0.04  # landed on a 4 cm bump
    uneven.touch(0, feet, down)
    assert uneven.value == pytest.approx(0.04)
    assert uneven.extra(step, a, b) == pytest.approx(0.05)
    assert uneven.extra(step, a, b / 4) == pytest.approx(0.0125)  # a quarter as long
    for _ in range(1000):  # 10 s: forgotten slowly
        uneven.tick(DT)
    assert UNEVEN_BAND < uneven.value < 0.04


def test_feet_standing_off_one_plane_when_walking_begins_raise_the_swings() -> None:
    from hpct.control.gait.settings import StepSettings
    from hpct.control.gait.terrain import Unevenness, plane_height

    step, a, b = StepSettings(step_height=0.05, reach=0.15), np.zeros(3), np.full(3, 0.2)
    feet = _home(6)
    flat = Unevenness(6)
    flat.start(feet)
    assert flat.extra(step, a, b) == 0.0
    feet[3, 2] -= 0.04  # one foot in a hollow
    rough = Unevenness(6)
    rough.start(feet)
    assert rough.extra(step, a, b) == pytest.approx(0.05)
    line = np.zeros((3, 3))
    line[:, 0] = [0.2, 0.0, -0.2]
    line[:, 1] = [0.001, -0.001, 0.001]  # nearly in a line: no plane across it
    line[1, 2] = 0.01
    assert abs(plane_height(line, np.ones(3, dtype=bool), 0.0, 0.3)) < 0.5


def test_the_sequencer_swings_higher_once_a_step_has_landed_off_the_plane() -> None:
    gait = GaitSequencer(_settings(swing="arrive"), DT)
    feet, contact = _home(4), np.ones(4)
    stride = np.array([0.1, 0.0, 0.0])
    gait.update(stride, _perceptions(feet, contact))
    assert gait.state[2] == SWING  # the wave lifts the rear left leg first
    feet[2, 2] += 0.04  # and it lands on a bump
    for _ in range(30):
        gait.update(stride, _perceptions(feet, contact))
        if gait.state[2] == STANCE:
            break
    assert gait.state[2] == STANCE
    assert gait.uneven.extra(gait.settings.step, np.zeros(3), np.ones(3)) == pytest.approx(0.05)
