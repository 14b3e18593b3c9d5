"""hpct/metrics.py and the plants' task metrics, on synthetic series with known answers;
then one short real run per plant family whose windowed plant metrics are recomputed by
hand from the recorded trace.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import hpct
from hpct.backends import pymunk_arm as arm
from hpct.backends import pymunk_biped as biped
from hpct.backends.base import (
    ControllerTrace,
    PlantParams,
    TaskTrace,
    max_abs,
    mean,
    rms,
    window_mask,
)
from hpct.backends.legged import metrics as legged
from hpct.backends.legged.params import LeggedParams
from hpct.backends.registry import all_specs, get_spec
from hpct.config.models import Expectation
from hpct.metrics import (
    _change_segments,
    all_controller_metrics,
    check,
    controller_metrics,
    describe,
    lookup,
    task_metrics,
    task_trace,
)
from hpct.rollout import Rollout
from tests.conftest import CONFIGS

DT = 0.01
T = np.arange(400) * DT  # 4 s


def _trace(params: PlantParams, signals: dict[str, np.ndarray],
           references: dict[str, np.ndarray] | None = None,
           controllers: dict[str, ControllerTrace] | None = None,
           time: np.ndarray = T) -> TaskTrace:
    return TaskTrace(time, signals, references or {}, controllers or {}, {}, params, DT)


# ----------------------------------------------------------------- settling segments


def test_change_segments_of_steps_and_ramps() -> None:
    ref = np.zeros(10)
    ref[3:] = 2.0  # a step between ticks 2 and 3
    assert _change_segments(ref) == [(3, 3, 2.0)]
    ramp = np.concatenate([np.zeros(3), np.linspace(0.0, 1.0, 5), np.ones(4), np.full(3, 0.5)])
    (a, b, size), (c, d, size2) = _change_segments(ramp)
    assert (a, b, c, d) == (4, 7, 12, 12)  # first and last tick at a new value
    assert size == pytest.approx(1.0) and size2 == pytest.approx(0.5)
    assert _change_segments(np.full(5, 3.0)) == [] and _change_segments(np.ones(1)) == []


def test_settling_time_of_a_first_order_step() -> None:
    """r steps 0 -> 1 at t = 1; y = 1 - exp(-(t - 1)/tau): enters the 2 % band at
    tau ln 50 after the step (to one tick)."""
    tau = 0.3
    r = np.where(T >= 1.0 - 1e-9, 1.0, 0.0)
    y = np.where(T >= 1.0, 1.0 - np.exp(-(T - 1.0) / tau), 0.0)
    m = controller_metrics(T, y, r, r, band=None)
    assert m["settling_time"] == pytest.approx(tau * math.log(50.0), abs=DT)
    assert m["settling_times"] == [m["settling_time"]] == [m["settling_time_max"]]
    assert m["final_error"] == pytest.approx(math.exp(-(T[-1] - 1.0) / tau))
    assert m["max_abs_error"] == pytest.approx(1.0)
    # a fixed band of 0.1: tau ln 10
    assert controller_metrics(T, y, r, r, band=0.1)["settling_time"] == pytest.approx(
        tau * math.log(10.0), abs=DT)


def test_settling_per_change_and_never_settled() -> None:
    r = np.where(T >= 1.0, 1.0, 0.0) + np.where(T >= 3.0, 1.0, 0.0)
    y = r.copy()
    y[(T >= 3.0) & (T < 3.5)] = 1.5  # the second step settles 0.5 s late
    m = controller_metrics(T, y, r, r, band=0.05)
    assert m["settling_times"][0] == pytest.approx(0.0)
    assert m["settling_times"][1] == pytest.approx(0.5, abs=1e-9)
    assert m["settling_time"] == m["settling_time_max"] == pytest.approx(0.5, abs=1e-9)
    y[-1] = 3.0  # leaves the band on the last tick: never settled
    m = controller_metrics(T, y, r, r, band=0.05)
    assert m["settling_time"] is None and m["settling_time_max"] is None
    # no change of the reference: settling of the error into a given band from the start
    flat = np.zeros_like(T)
    assert controller_metrics(T, flat + 0.01 * (T < 0.2), flat, flat, 0.005)[
        "settling_time"] == pytest.approx(0.2, abs=1e-9)
    assert controller_metrics(T, flat, flat, flat, None)["settling_times"] == []


def test_empty_series_give_none() -> None:
    empty = np.zeros(0)
    m = controller_metrics(empty, empty, empty, empty, None)
    assert m["rms_error"] is None and m["settling_time"] is None and m["settling_times"] == []
    assert rms(empty) is None and max_abs(None) is None and mean(empty) is None
    assert rms(np.array([3.0, -3.0])) == 3.0 and mean(np.array([1.0, 2.0])) == 1.5


# ----------------------------------------------------------------- windows


def test_windows_are_half_open() -> None:
    t = np.arange(10) * 0.5
    assert window_mask(t, None).all()
    assert t[window_mask(t, (1.0, 2.0))].tolist() == [1.0, 1.5]
    assert t[window_mask(t, (2.0, None))].tolist() == [2.0, 2.5, 3.0, 3.5, 4.0, 4.5]
    # within 1e-12 s of an edge counts as on it
    assert t[window_mask(t + 1e-13, (1.0, 2.0))].tolist() == [1.0, 1.5]
    assert not window_mask(t, (5.0, None)).any()


def _rollout(y: np.ndarray, r: np.ndarray, recorded: np.ndarray | None = None) -> Rollout:
    ro = Rollout.allocate(T.size, DT, [("top", ["a"])], ["u"], ["s"])
    ro.perception[:, 0], ro.reference[:, 0] = y, r
    ro.command[:, 0] = 0.0
    ro.recorded[:, 0] = y if recorded is None else recorded
    return ro


def test_controller_metrics_windows_split_at_the_change() -> None:
    """A step at t = 2, followed 0.2 s late: the window ending at 2 sees no error; the one
    from 2 starts with the step's error, which settles after 0.2 s (half-open: the tick at
    t = 2 belongs to the second window only)."""
    r = np.where(T >= 2.0 - 1e-9, 1.0, 0.0)
    y = np.where(T >= 2.2 - 1e-9, 1.0, 0.0)  # follows 0.2 s late
    ro = _rollout(y, r)
    before = all_controller_metrics(ro, r[:, None], [0.01], (0.0, 2.0))["a"]
    after = all_controller_metrics(ro, r[:, None], [0.01], (2.0, None))["a"]
    assert before["max_abs_error"] == 0.0 and before["settling_times"] == [0.0]
    assert after["max_abs_error"] == 1.0
    assert after["settling_time"] == pytest.approx(0.2, abs=1e-9)
    assert after["rms_error"] == pytest.approx(math.sqrt(20 / 200))


# ----------------------------------------------------------------- claims


def _e(**kw: object) -> Expectation:
    return Expectation.model_validate({"metric": "plant.x", **kw})


def test_check_comparisons() -> None:
    assert check(_e(lt=1.0), 0.5) and not check(_e(lt=1.0), 1.0) and check(_e(le=1.0), 1.0)
    assert check(_e(gt=0.0, lt=1.0), 0.5) and not check(_e(gt=0.0, lt=1.0), 1.5)
    assert check(_e(ge=2), 2) and not check(_e(ge=2), 1.9)
    assert check(_e(eq=False), False) and not check(_e(eq=False), True)
    assert check(_e(eq="ok"), "ok") and check(_e(ne="ok"), "diverged")


def test_check_none_nan_and_types() -> None:
    """A missing or NaN value satisfies only ``eq: null``; ordering never holds for a
    bool or a string."""
    for missing in (None, float("nan")):
        assert not check(_e(lt=1.0), missing)
        assert not check(_e(ne=1.0), missing)
        assert check(_e(eq=None), missing)
    assert not check(_e(eq=None), 0.0)
    assert not check(_e(lt=2.0), True) and not check(_e(gt=0.0), "ok")


def test_describe_and_lookup() -> None:
    assert describe(_e(le=0.01)) == "plant.x le 0.01"
    text = describe(Expectation(metric="controllers.h.rms_error", gt=0.0, lt=1.0,
                                window=(2.0, None)))
    assert text == "controllers.h.rms_error lt 1.0 and gt 0.0 over [2.0, end)"
    assert describe(_e(lt=1.0, window=(1.0, 3.0))).endswith("over [1.0, 3.0)")
    metrics = {"status": "ok", "controllers": {"h": {"rms_error": 0.1}},
               "plant": {"a.b": 2.0, "fell": False}}
    assert lookup(metrics, "status") == "ok"
    assert lookup(metrics, "controllers.h.rms_error") == 0.1
    assert lookup(metrics, "plant.a.b") == 2.0  # a plant key may contain dots
    assert lookup(metrics, "plant.fell") is False
    for missing in ("plant.nope", "controllers.h.nope", "controllers.g.rms_error", "nope"):
        with pytest.raises(KeyError):
            lookup(metrics, missing)


# ----------------------------------------------------------------- traces


def test_task_trace_references_and_window() -> None:
    """A signal's reference is that of the topmost controller perceiving exactly it with
    weight 1; weighted or combined perceptions give none."""
    ro = Rollout.allocate(T.size, DT, [("top", ["h", "w", "c"]), ("low", ["h2"])], ["u"],
                          ["s"])
    ro.reference[:] = np.arange(4.0)
    ro.perception[:] = 0.0
    ro.recorded[:, 0] = T
    ro.command[:, 0] = -T
    perceive = {"h": {"s": 1.0}, "w": {"q": 2.0}, "c": {"s": 1.0, "q": 1.0}, "h2": {"s": 1.0}}
    trace = task_trace(ro, perceive, PlantParams(), DT)
    assert set(trace.references) == {"s"} and trace.references["s"][0] == 0.0  # "h", not h2
    assert set(trace.controllers) == {"h", "w", "c", "h2"}
    assert trace.controllers["c"].perceive == {"s": 1.0, "q": 1.0}
    part = trace.window((1.0, 2.0))
    assert len(part) == 100 and part.time[0] == pytest.approx(1.0)
    assert part.signals["s"][0] == pytest.approx(1.0) and part.commands["u"][-1] == pytest.approx(
        -1.99)
    assert part.controllers["w"].reference.size == 100 and trace.window(None) is trace
    assert task_metrics(get_spec("linear", "point_mass"), trace, None) == {}


# ----------------------------------------------------------------- legged task metrics


def test_legged_height_error_of_a_known_sine_and_offset() -> None:
    """body.height = 0.30 + A sin(2 pi t) over whole periods: RMS A/sqrt(2), max A; a
    constant 1 cm offset: RMS 1 cm."""
    a = 0.004
    ref = np.full(T.size, 0.30)
    flat = np.zeros(T.size)
    sig = {"body.height": 0.30 + a * np.sin(2 * np.pi * T), "body.pitch": flat,
           "body.roll": flat}
    m = legged.task_metrics(_trace(LeggedParams(), sig, {"body.height": ref}))
    assert set(m) == set(legged.TASK_METRICS)
    assert m["height_rms_error"] == pytest.approx(a / math.sqrt(2), rel=1e-9)
    assert m["max_height_error"] == pytest.approx(a, rel=1e-3)
    assert m["max_rel_tilt_deg"] == 0.0
    sig["body.height"] = ref + 0.01
    m = legged.task_metrics(_trace(LeggedParams(), sig, {"body.height": ref}))
    assert m["height_rms_error"] == pytest.approx(0.01) == m["max_height_error"]


def test_legged_tilt_relative_to_the_feet_and_no_reference() -> None:
    """Pitch p and roll q: the body's z axis makes acos(cos p cos q) with the plane's
    normal. Without a height controller the height errors are None."""
    pitch = np.full(T.size, math.radians(3.0))
    roll = np.zeros(T.size)
    roll[100] = math.radians(4.0)
    sig = {"body.height": np.full(T.size, 0.3), "body.pitch": pitch, "body.roll": roll}
    m = legged.task_metrics(_trace(LeggedParams(), sig))
    expect = math.degrees(math.acos(math.cos(math.radians(3)) * math.cos(math.radians(4))))
    assert m["max_rel_tilt_deg"] == pytest.approx(expect)  # about 5 deg
    assert m["height_rms_error"] is None and m["max_height_error"] is None
    empty = _trace(LeggedParams(), sig).window((10.0, None))
    assert all(v is None for v in legged.task_metrics(empty).values())


def _ground_track(x: np.ndarray, y: np.ndarray, heading: np.ndarray) -> dict[str, float]:
    flat = np.zeros(x.size)
    sig = {"body.height": np.full(x.size, 0.3), "body.pitch": flat, "body.roll": flat,
           "body.x": x, "body.y": y, "body.heading": heading}
    return legged.task_metrics(_trace(LeggedParams(), sig, time=np.arange(x.size) * DT))


def test_turn_radius_of_an_arc_and_none_for_a_straight_walk() -> None:
    """An arc of radius 0.5 m about (3, -2) over 120 deg, with 5 mm of wobble: the circle
    fit gives 0.5; a 2 m straight walk with a 1 % drift sweeps under a degree about its
    fitted centre, so it is straight (None), and so is an arc of 20 deg."""
    rng = np.random.default_rng(0)
    a = np.linspace(0.0, math.radians(120.0), 400)
    wobble = 0.005 * rng.standard_normal((2, a.size))
    m = _ground_track(3.0 + 0.5 * np.cos(a) + wobble[0], -2.0 + 0.5 * np.sin(a) + wobble[1],
                      a + math.pi / 2)
    assert m["turn_radius"] == pytest.approx(0.5, rel=0.02)
    assert m["mean_yaw_rate_deg"] == pytest.approx(120.0 / (T[-1]), rel=1e-9)
    line = np.linspace(0.0, 2.0, 400)
    m = _ground_track(line, 0.01 * line + 0.002 * np.sin(20 * line), np.zeros(400))
    assert m["turn_radius"] is None
    short = np.linspace(0.0, math.radians(20.0), 400)
    assert _ground_track(np.cos(short), np.sin(short), short)["turn_radius"] is None
    assert legged.turn_radius(np.ones(5), np.ones(5)) is None  # all in one place


def test_lateral_drift_is_off_the_mean_start_heading_not_the_first_tick_s() -> None:
    """A 3.2 m straight walk that drifts 1 % to the left while its heading swings +-3 deg
    at 2.5 Hz (a tripod's stride wobble), starting at the swing's peak: the drift is
    measured off the mean heading of the first 2 s, 0.032 m; off the first tick's heading
    it would be 0.14 m."""
    t = np.arange(400) * DT
    x = 0.8 * t
    wobble = np.radians(3.0) * np.cos(2 * math.pi * 2.5 * t)
    m = _ground_track(x, 0.01 * x, wobble)
    assert m["lateral_drift"] == pytest.approx(0.01 * x[-1], rel=1e-6)
    assert abs(-math.sin(wobble[0]) * x[-1] + 0.01 * x[-1]) > 0.13  # the first tick's line
    m = _ground_track(x, math.tan(0.01) * x, np.full(x.size, 0.01))  # on a heading 0.01
    assert m["lateral_drift"] == pytest.approx(0.0, abs=1e-12)


def test_centroid_drift_is_the_largest_distance_from_the_mean_position() -> None:
    """Turning in place (heading 2 turns) while the body circles a point 3 cm away and
    slides 4 cm: the drift is the largest distance of the track from its mean."""
    a = np.linspace(0.0, 4 * math.pi, 400, endpoint=False)  # whole turns: mean at 1, 0
    x, y = 1.0 + 0.03 * np.cos(a), 0.03 * np.sin(a)
    m = _ground_track(x, y, a)
    assert m["centroid_drift"] == pytest.approx(0.03, rel=1e-3)
    assert m["turn_radius"] == pytest.approx(0.03, rel=1e-6)  # it circles, 720 deg
    slide = np.linspace(0.0, 0.04, 400)
    m = _ground_track(slide, np.zeros(400), a)
    assert m["centroid_drift"] == pytest.approx(0.02)  # each end 2 cm from the mean
    assert m["distance"] == pytest.approx(0.04)
def test_legged_climbed_and_stairs_cleared_of_a_known_track() -> None:
    """A body that walks x 0.5 -> 2.5 m over 4 s and rises 0.16 m: climbed 0.16; of five
    risers at 0.8, 1.1, ..., 2.0 m it crossed all five; stopping at 1.2 m, two. On other
    terrain stairs_cleared is None."""
    x = np.linspace(0.5, 2.5, T.size)
    z = np.linspace(0.30, 0.46, T.size)
    sig = {"body.height": np.full(T.size, 0.3), "body.pitch": np.zeros(T.size),
           "body.roll": np.zeros(T.size), "body.x": x, "body.y": np.zeros(T.size),
           "body.z": z, "body.heading": np.zeros(T.size)}
    stairs = LeggedParams(terrain={"kind": "stairs", "start": 0.8, "tread": 0.3,
                                   "count": 5})
    m = legged.task_metrics(_trace(stairs, sig))
    assert set(m) == set(legged.TASK_METRICS)
    assert m["climbed"] == pytest.approx(0.16) and m["stairs_cleared"] == 5
    sig["body.x"] = np.linspace(0.5, 1.2, T.size)
    sig["body.z"] = z[::-1]  # going down
    m = legged.task_metrics(_trace(stairs, sig))
    assert m["stairs_cleared"] == 2 and m["climbed"] == pytest.approx(-0.16)
    flat = legged.task_metrics(_trace(LeggedParams(), sig))
    assert flat["stairs_cleared"] is None and flat["climbed"] == pytest.approx(-0.16)
    assert flat["slope_cleared"] is None and m["slope_cleared"] is None


def test_legged_slope_cleared_of_a_known_track() -> None:
    """A slope from x 0.8 to 2.8 m: a body walking 0.5 -> 1.8 m crossed half of it, one
    walking on to 3.5 m all of it, one sliding back from 1.3 to 0.5 m lost a quarter."""
    slope = LeggedParams(terrain={"kind": "slope", "run_in": 0.8, "length": 2.0})
    sig = {"body.height": np.full(T.size, 0.3), "body.pitch": np.zeros(T.size),
           "body.roll": np.zeros(T.size), "body.y": np.zeros(T.size),
           "body.z": np.zeros(T.size), "body.heading": np.zeros(T.size)}
    for x0, x1, cleared in ((0.5, 1.8, 0.5), (0.5, 3.5, 1.0), (1.3, 0.5, -0.25)):
        sig["body.x"] = np.linspace(x0, x1, T.size)
        m = legged.task_metrics(_trace(slope, sig))
        assert m["slope_cleared"] == pytest.approx(cleared) and m["stairs_cleared"] is None


# ----------------------------------------------------------------- arm task metrics


def _arm_trace(tip: np.ndarray, reach: np.ndarray, lift: np.ndarray, tilt: np.ndarray,
               tilt_ref: np.ndarray | None, q: np.ndarray,
               controllers: dict[str, ControllerTrace] | None = None) -> TaskTrace:
    p = arm.ArmParams(n=q.shape[1])
    sig = {"tip.x": tip[:, 0], "tip.y": tip[:, 1], "bucket.tilt": tilt}
    sig |= {f"a{i + 1}": q[:, i] for i in range(p.n)}
    refs = {"bucket.reach": reach, "bucket.lift": lift}
    if tilt_ref is not None:
        refs["bucket.tilt"] = tilt_ref
    return _trace(p, sig, refs, controllers)


def test_arm_path_deviation_is_distance_from_the_reference_line() -> None:
    """The reference runs along the diagonal (1, 1) -> (3, 3); the tip lags 0.14 m along
    the line (tracking, not deviation) and sits d off it: deviation d. A sine offset
    d sin(2 pi t) gives RMS d / sqrt(2)."""
    s = np.clip((T - 1.0) / 2.0, 0.0, 1.0)
    reach, lift = 1.0 + 2.0 * s, 1.0 + 2.0 * s
    normal = np.array([-1.0, 1.0]) / math.sqrt(2.0)
    d = 0.003
    lagging = np.stack([reach - 0.1, lift - 0.1], axis=1)  # 0.14 m behind, on the line
    q = np.zeros((T.size, 3))
    tilt = np.full(T.size, -1.0)
    m = arm.task_metrics(_arm_trace(lagging + d * normal, reach, lift, tilt, tilt, q))
    assert m["path_max_deviation"] == pytest.approx(d) == m["path_rms_deviation"]
    wavy = lagging + d * np.sin(2 * np.pi * T)[:, None] * normal
    m = arm.task_metrics(_arm_trace(wavy, reach, lift, tilt, tilt, q))
    assert m["path_rms_deviation"] == pytest.approx(d / math.sqrt(2), rel=1e-9)
    assert m["path_max_deviation"] == pytest.approx(d, rel=1e-3)
    # a reference standing still: the distance from its point
    still = np.full(T.size, 1.0)
    m = arm.task_metrics(_arm_trace(np.full((T.size, 2), [1.003, 1.004]), still, still,
                                    tilt, tilt, q))
    assert m["path_max_deviation"] == pytest.approx(0.005)


def test_arm_tilt_equalisers_and_dipper_gradient() -> None:
    n = 4
    q = np.tile(np.radians([30.0, -80.0, -70.0, 60.0]), (T.size, 1))
    tilt = np.sum(q, axis=1)
    offset = math.radians(0.5)
    still = np.full(T.size, 2.0)
    eq = ControllerTrace({"a3": 1.0, "a2": -1.0}, q[:, 2] - q[:, 1], np.zeros(T.size))
    other = ControllerTrace({"bucket.reach": 1.0, "a2": 1.0}, still, still + 5.0)
    trace = _arm_trace(np.full((T.size, 2), 2.0), still, still, tilt, tilt - offset, q,
                       {"equalise23": eq, "mixed": other})
    m = arm.task_metrics(trace)
    assert set(m) == set(arm.TASK_METRICS)
    assert m["tilt_max_error_deg"] == pytest.approx(0.5)
    assert m["equalise_max_error_deg"] == pytest.approx(10.0)  # a3 - a2 = 10 deg; "mixed" not
    lengths = arm.ArmParams(n=n).link_lengths()
    expect = arm.task_jacobian(q[0], lengths)[1, 1]
    assert m["dlift_djoint2_min"] == pytest.approx(expect) == m["dlift_djoint2_max"]
    # no tilt controller, no equaliser: None
    m = arm.task_metrics(_arm_trace(np.full((T.size, 2), 2.0), still, still, tilt, None, q))
    assert m["tilt_max_error_deg"] is None and m["equalise_max_error_deg"] is None


# ----------------------------------------------------------------- biped task metrics


def test_biped_splay_and_equalisation() -> None:
    p = biped.BipedParams(joints_per_leg=3)
    weight = p.total_mass() * 9.81
    f = 0.04 * weight
    knee = np.full(T.size, 0.6)
    sig = {"feet.splay_force": f * np.sin(2 * np.pi * T),
           "leg_l.knee.angle": knee, "leg_l.ankle.angle": knee + math.radians(1.5),
           "leg_r.knee.angle": knee, "leg_r.ankle.angle": knee - math.radians(0.5)}
    m = biped.task_metrics(_trace(p, sig))
    assert set(m) == set(biped.TASK_METRICS)
    assert m["splay_force_rms"] == pytest.approx(0.04 / math.sqrt(2), rel=1e-9)
    assert m["splay_force_max"] == pytest.approx(0.04, rel=1e-3)
    assert m["equalise_max_error_deg"] == pytest.approx(1.5)
    two = biped.task_metrics(_trace(biped.BipedParams(), {"feet.splay_force": sig[
        "feet.splay_force"]}))
    assert two["equalise_max_error_deg"] is None  # no extra joints to equalise


# ----------------------------------------------------------------- the plant contract


def test_no_plant_carries_task_parameters() -> None:
    """Acceptance 5: references, windows and targets live in the config, not the plant."""
    task_words = ("target", "settle", "path_", "window", "equalise", "metric")
    for spec in all_specs():
        names = [n for n in spec.params.model_fields if any(w in n for w in task_words)]
        assert not names, (spec.key, names)
        iface = spec.describe(spec.params())
        assert not set(iface.metrics) & set(iface.task_metrics)
        assert set(iface.records) <= set(iface.readable), spec.key
        assert (spec.task_metrics is None) == (not iface.task_metrics), spec.key


@pytest.mark.parametrize("ticks", [0, 5])
def test_task_metrics_return_exactly_their_keys(ticks: int) -> None:
    """Zeros for every record and no controllers (every reference missing), or an empty
    window: the declared keys, each a float or None."""
    for spec in all_specs():
        if spec.task_metrics is None:
            continue
        params = spec.params()
        iface = spec.describe(params)
        time = np.arange(ticks) * DT
        trace = _trace(params, {r: np.zeros(ticks) for r in iface.records}, time=time)
        m = spec.task_metrics(trace)
        assert tuple(m) == iface.task_metrics, spec.key
        assert all(v is None or type(v) is float for v in m.values()), (spec.key, m)


# ----------------------------------------------------------------- real runs, by hand


def _with_claims(tmp_path: Path, name: str, claims: list[str]) -> Path:
    """The shipped config with extra claims appended (expect: is its last section)."""
    text = (CONFIGS / name).read_text()
    assert text.rstrip().splitlines()[-1].startswith("  - {metric:")
    path = tmp_path / name
    path.write_text(text + "".join(f"  - {c}\n" for c in claims))
    return path


def _claim(result: hpct.experiment.Result, metric: str, window: str) -> object:
    for e in result.metrics["expectations"]:
        if e["metric"] == metric and e["claim"].endswith(window):
            return e["value"]
    raise AssertionError(f"no claim {metric} {window}")


def _column(ro: Rollout, signal: str) -> np.ndarray:
    return ro.recorded[:, ro.records.index(signal)]


def test_legged_run_metrics_by_hand(tmp_path: Path) -> None:
    """quadruped.yaml for 3 s: height RMS from 2 s (the config's plant window) and max
    height error over [2.5, 3.0) (an expect: window) from the recorded body.height."""
    path = _with_claims(tmp_path, "quadruped.yaml",
                        ["{metric: plant.max_height_error, lt: 1.0, window: [2.5, null]}"])
    result = hpct.load(path, overrides=["timing.duration=3.0"]).run()
    ro = result.rollout
    err = _column(ro, "body.height") - ro.reference[:, ro.index("height")]
    assert np.all(ro.reference[:, ro.index("height")] == 0.30)
    after = ro.time >= 2.0 - 1e-12
    assert result.metrics["plant"]["height_rms_error"] == pytest.approx(
        math.sqrt(np.mean(err[after] ** 2)), rel=1e-12)
    late = ro.time >= 2.5 - 1e-12
    assert _claim(result, "plant.max_height_error", "over [2.5, end)") == pytest.approx(
        np.max(np.abs(err[late])), rel=1e-12)
    assert late.sum() == 120  # 0.5 s at 240 Hz


@pytest.mark.slow  # a real process or a full run: CI runs it, the quick set does not
def test_arm_run_metrics_by_hand(tmp_path: Path) -> None:
    """backhoe.yaml for 4.5 s: the reference runs along lift = 0.5, so the path deviation
    is |tip.y - 0.5|; the tilt error |tilt + 60 deg|; windows [3, end) and [4, end)."""
    path = _with_claims(tmp_path, "backhoe.yaml",
                        ["{metric: plant.path_max_deviation, lt: 1.0, window: [4.0, null]}"])
    result = hpct.load(path, overrides=["timing.duration=4.5"]).run()
    ro, plant = result.rollout, result.metrics["plant"]
    dev = np.abs(_column(ro, "tip.y") - 0.5)
    tilt = np.abs(np.degrees(_column(ro, "bucket.tilt") + 1.0471976))
    w = ro.time >= 3.0 - 1e-12
    assert plant["path_max_deviation"] == pytest.approx(np.max(dev[w]), rel=1e-9)
    assert plant["path_rms_deviation"] == pytest.approx(math.sqrt(np.mean(dev[w] ** 2)),
                                                        rel=1e-9)
    assert plant["tilt_max_error_deg"] == pytest.approx(np.max(tilt[w]), rel=1e-9)
    late = ro.time >= 4.0 - 1e-12
    assert _claim(result, "plant.path_max_deviation", "over [4.0, end)") == pytest.approx(
        np.max(dev[late]), rel=1e-9)
    assert plant["path_max_deviation"] > 0.0


def test_biped_run_metrics_by_hand(tmp_path: Path) -> None:
    """biped2d.yaml for 2 s with the plant window moved to [1, end): the splay force as a
    fraction of the weight, and over an expect: window [1.5, 2.0) (no push: it is at 18 s)."""
    path = _with_claims(tmp_path, "biped2d.yaml",
                        ["{metric: plant.splay_force_rms, lt: 1.0, window: [1.5, 2.0]}"])
    result = hpct.load(path, overrides=["timing.duration=2.0", "disturbances=[]",
                                        "metrics.plant_window=[1.0, null]"]).run()
    ro, plant = result.rollout, result.metrics["plant"]
    splay = np.abs(_column(ro, "feet.splay_force")) / plant["weight"]
    w = ro.time >= 1.0 - 1e-12
    assert plant["splay_force_max"] == pytest.approx(np.max(splay[w]), rel=1e-12)
    assert plant["splay_force_rms"] == pytest.approx(math.sqrt(np.mean(splay[w] ** 2)),
                                                     rel=1e-12)
    late = (ro.time >= 1.5 - 1e-12) & (ro.time < 2.0 - 1e-12)
    assert _claim(result, "plant.splay_force_rms", "over [1.5, 2.0)") == pytest.approx(
        math.sqrt(np.mean(splay[late] ** 2)), rel=1e-12)
    assert plant["splay_force_peak"] >= plant["splay_force_max"]  # whole run vs window


def test_all_controller_metrics_are_each_controller_s_own() -> None:
    """The batched error statistics give exactly the floats of controller_metrics on each
    controller's own series (steps and ramps of the own reference, bands or none,
    windows), and an empty window gives None for every controller."""
    rng = np.random.default_rng(7)
    for ticks, n in [(1, 3), (2, 1), (400, 5), (1201, 18)]:
        ro = Rollout.allocate(ticks, DT, [("a", [f"c{i}" for i in range(n)])], ["u"])
        ro.perception[:] = rng.normal(size=(ticks, n))
        ro.reference[:] = rng.normal(size=(ticks, n))
        own = np.repeat(rng.normal(size=(1, n)), ticks, axis=0)
        if ticks > 10:
            own[ticks // 3:, 0] += 1.0  # a step
            own[:, n - 1] += np.linspace(0.0, 1.0, ticks)  # a ramp
        bands = [None if i % 2 else 0.5 for i in range(n)]
        for window in [None, (0.5, None), (0.5, 2.0), (100.0, None)]:
            got = all_controller_metrics(ro, own, bands, window)
            m = window_mask(ro.time, window)
            for i, name in enumerate(ro.controllers):
                assert got[name] == controller_metrics(
                    ro.time[m], ro.perception[m, i], ro.reference[m, i], own[m, i],
                    bands[i]), (ticks, window, name)


def test_rise_time_and_overshoot_of_known_step_responses() -> None:
    from hpct.metrics import controller_metrics

    dt, tau, zeta, wn = 1e-4, 0.5, 0.3, 4.0
    t = np.arange(0, 10, dt)
    ref = np.where(t >= 1.0, 2.0, 0.0)
    s = np.clip(t - 1.0 + dt, 0, None)  # the response starts on the first tick at 2.0
    first = 2.0 * (1 - np.exp(-s / tau))
    m = controller_metrics(t, first, ref, ref, None)
    assert m["rise_time"] == pytest.approx(tau * np.log(9), abs=2 * dt)
    assert m["overshoot"] == 0.0 and m["rise_times"] == [m["rise_time"]]
    wd = wn * np.sqrt(1 - zeta**2)
    second = 2.0 * (1 - np.exp(-zeta * wn * s) * (np.cos(wd * s) + zeta * wn / wd
                                                 * np.sin(wd * s)))
    m = controller_metrics(t, second, ref, ref, None)
    assert m["overshoot"] == pytest.approx(np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2)),
                                           rel=1e-4)
    assert m["overshoots"] == [m["overshoot"]]
    still = controller_metrics(t, np.zeros_like(t), np.zeros_like(t), np.zeros_like(t), None)
    assert still["rise_time"] is None and still["overshoot"] is None
