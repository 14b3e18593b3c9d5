"""Kicks and a lost leg (issue 12, item 4; acceptance 5-7) on the real pybullet plant.

The runs are shortened; the 60 s (walking) and 36 s (standing) numbers over seeds 0-9 are
in docs/results/walking.md. The shipped configs' own claims are checked by test_configs.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from hpct.backends.legged.metrics import walking_metrics
from tests.conftest import shared_run

PUSH = "hexapod_walk_push.yaml"
LOSS = "hexapod_walk_leg_loss.yaml"
SHORT_PUSH = ["timing.duration=15", "metrics.plant_window=[5.0, null]"]
LOSS_AT = 10.0
END = 30.0  # the shipped leg-loss run (shared with test_configs.py)


def _mean_vx(result: object, start: float, end: float) -> float:
    cols = result.rollout.columns()  # type: ignore[attr-defined]
    t = cols["t"]
    keep = (t >= start) & (t < end)
    m = walking_metrics(t[keep], cols["body.x"][keep], cols["body.y"][keep],
                        cols["body.heading"][keep], float(t[1] - t[0]))
    value = m["mean_vx"]
    assert value is not None
    return value


@pytest.mark.slow
@pytest.mark.parametrize("seed", [4])  # without `recover` this seed's kicks stall the tripod
def test_kicked_walking_hexapod_keeps_70_percent_of_its_speed(seed: int) -> None:
    pushed = shared_run(PUSH, SHORT_PUSH, seed=seed).metrics["plant"]
    calm = shared_run(PUSH, [*SHORT_PUSH, "disturbances=[]"]).metrics["plant"]
    assert pushed["fell"] is False
    assert pushed["mean_vx"] >= 0.7 * calm["mean_vx"]


@pytest.mark.slow
def test_a_lost_leg_leaves_the_gait_and_the_others_walk_on() -> None:
    result = shared_run(LOSS)
    cols = result.rollout.columns()
    t = cols["t"]
    after = t >= LOSS_AT + 0.1
    assert result.metrics["plant"]["fell"] is False
    assert result.metrics["plant"]["legs_removed"] == 1
    assert (cols["leg0_attached.output"][after] == 0.0).all()
    assert (cols["leg0_stance.output"][after] == 1.0).all()  # never stepped again
    late = t >= LOSS_AT + 2.0
    for leg in range(1, 6):  # every remaining leg steps: its stance falls to 0 repeatedly
        stance = cols[f"leg{leg}_stance.output"][late]
        lifts = int(np.count_nonzero((stance[1:] < 0.5) & (stance[:-1] > 0.5)))
        assert lifts >= 10, f"leg {leg} lifted {lifts} times in 18 s"
    assert _mean_vx(result, LOSS_AT + 2.0, END) > 0.0


@pytest.mark.slow
def test_hexapod_walks_on_at_half_its_speed_after_losing_a_leg() -> None:
    result = shared_run(LOSS)
    before = _mean_vx(result, 5.0, LOSS_AT)
    assert _mean_vx(result, LOSS_AT + 2.0, END) >= 0.5 * before


@pytest.mark.slow
def test_the_leg_may_go_at_another_phase_of_the_stride() -> None:
    """The leg goes 0.3 s later (half a tripod cycle): other legs are in the air then.
    Shortened to 22 s (10 s of the regrouped walk)."""
    at = LOSS_AT + 0.3
    result = shared_run(LOSS, ["timing.duration=22", f"disturbances.0.at={at}"])
    assert result.metrics["plant"]["fell"] is False
    assert _mean_vx(result, at + 2.0, 22.0) >= 0.5 * _mean_vx(result, 5.0, at)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [4, 9])  # seed 0's full run is in test_configs.py
def test_three_legged_quadruped_survives_1_m_per_s_kicks(seed: int) -> None:
    """Shortened to 18 s: the leg goes at 3 s, then five kicks (at 0.30 m seed 0 falls
    after the fourth, at 15.7 s)."""
    p = shared_run("quadruped_leg_loss_push.yaml", ["timing.duration=18"],
                   seed=seed).metrics["plant"]
    assert p["fell"] is False and p["legs_removed"] == 1
