"""The legged plant's ``leg_workspace`` (issue 26, item 2): how far a foot can move from
its home before a joint comes within the margin of its limit. Engine-free."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hpct.backends.legged.params import LeggedParams, UrdfParams
from hpct.backends.legged.plant import LeggedPlant, UrdfPlant
from hpct.backends.legged.workspace import DIRECTIONS, solve

DT = 1 / 240


def test_fore_and_aft_are_the_yaw_stop_at_the_home_radius() -> None:
    """The built-in leg moved fore at its home's height and offset turns only its yaw
    joint: the foot reaches r tan(0.8 - margin) ahead, r its distance out from the hip."""
    plant = LeggedPlant(LeggedParams(body={"legs": 4}), DT)
    hip_y = plant.kin.hy[0]
    for margin in (0.0, 0.1, 0.3):
        w = plant.leg_workspace(0, margin=margin)
        r = w.home[1] - hip_y
        for way in ("fore", "aft"):
            assert w.distance[way] == pytest.approx(r * math.tan(0.8 - margin), abs=2e-4)
        assert w.binding == {"fore": "yaw lower", "aft": "yaw upper", "out": "knee upper",
                             "in": "pitch lower", "up": "pitch upper", "down": "knee upper"}
    right = plant.leg_workspace(1)
    assert right.distance == pytest.approx(plant.leg_workspace(0).distance)
    assert right.binding["fore"] == "yaw upper"  # the right leg's yaw turns the other way


@pytest.mark.parametrize("urdf", [False, True])
def test_each_distance_is_the_edge_of_the_limits(urdf: bool) -> None:
    """At the distance found the leg's angles are inside the limits less the margin; a
    millimetre farther they are not (or the foot is out of reach)."""
    plant = UrdfPlant(UrdfParams(), DT) if urdf else LeggedPlant(LeggedParams(), DT)
    margin = 0.1
    limits = plant.params.body.joint_limits()[:plant._jpl]
    w = plant.leg_workspace(0, margin=margin)
    q0 = np.array(plant.params.body.stance()[1])
    for way, d in DIRECTIONS.items():
        assert 0.02 < w.distance[way] < 1.0, (way, w.distance[way])
        for extra, inside in ((0.0, True), (0.001, False)):
            target = np.array(w.home) + (w.distance[way] + extra) * np.array(d)
            q = solve(plant.kin, q0, 0, target, plant._jpl)
            if q is None:
                assert not inside and w.binding[way] == "reach"
                continue
            leg = q[:plant._jpl]
            ok = bool(np.all(leg >= limits[:, 0] + margin - 1e-3)
                      and np.all(leg <= limits[:, 1] - margin + 1e-3))
            assert ok == inside or (extra > 0 and w.binding[way] == "reach"), (way, leg)


def test_a_home_further_out_moves_less_out_and_more_fore() -> None:
    plant = LeggedPlant(LeggedParams(), DT)
    w = plant.leg_workspace(2)
    wider = plant.leg_workspace(2, home=(w.home[0], w.home[1] + 0.03, w.home[2]))
    assert wider.distance["out"] == pytest.approx(w.distance["out"] - 0.03, abs=2e-4)
    assert wider.distance["fore"] > w.distance["fore"]


def test_bad_arguments_are_refused() -> None:
    plant = LeggedPlant(LeggedParams(), DT)
    with pytest.raises(ValueError, match="no leg 4"):
        plant.leg_workspace(4)
    with pytest.raises(ValueError, match="outside the leg's workspace"):
        plant.leg_workspace(0, home=(0.25, 2.0, -0.28))
    with pytest.raises(ValueError, match="margin"):
        plant.leg_workspace(0, margin=-0.1)
