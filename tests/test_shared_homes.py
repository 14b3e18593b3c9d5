"""The small shared modules, each the one home of something several layers use."""

from __future__ import annotations

import numpy as np
import pytest

from hpct.config.errors import ConfigError
from hpct.config.loader import load_config
from hpct.control import hierarchy
from hpct.control.drivable import DRIVABLE
from hpct.plain import plain
from hpct.suggest import did_you_mean
from hpct.timestep import substeps
from tests.conftest import CONFIGS


def test_did_you_mean_names_the_closest_or_nothing() -> None:
    assert did_you_mean("kp_", ["kp", "ki", "kd"]) == " (did you mean 'kp'?)"
    assert did_you_mean("xyz", ["kp", "ki"]) == ""
    assert did_you_mean("a", iter([])) == ""


def test_substeps_are_whole_multiples_only() -> None:
    assert substeps(0.01, 0.001) == 10
    assert substeps(0.3, 0.1) == 3  # 2.9999999999999996 in floats
    with pytest.raises(ValueError, match=r"whole multiple of physics_dt \(0\.001\); ratio is 2\.5"):
        substeps(0.0025, 0.001)
    with pytest.raises(ValueError, match=r"ratio is 0\.5"):
        substeps(0.0005, 0.001)


def test_the_step_ratio_is_checked_against_the_plant_default_too() -> None:
    """timing without physics_dt: the plant's default physics_dt (0.001 s) is used, and the
    same check refuses a control_dt that is no whole multiple of it."""
    with pytest.raises(ConfigError) as info:
        load_config(CONFIGS / "pendulum.yaml",
                    ["timing.physics_dt=null", "timing.control_dt=0.0025"])
    messages = [p.message for p in info.value.problems]
    assert any("whole multiple of physics_dt (0.001); ratio is 2.5" in m for m in messages)


def test_plain_gives_json_types() -> None:
    value = {1: (np.float64(0.5), [np.int64(2)]), "a": np.array([1.0, 2.0]), "b": None}
    out = plain(value)
    assert out == {"1": [0.5, [2]], "a": [1.0, 2.0], "b": None}
    assert type(out["1"][0]) is float and type(out["1"][1][0]) is int


def test_the_drivable_names_have_one_home() -> None:
    assert hierarchy.PARAMS is DRIVABLE
    with pytest.raises(ConfigError) as info:
        load_config(CONFIGS / "two_level.yaml",
                    ["levels.position.controllers.x.drives=[{target: vx.gain}]"])
    (problem,) = info.value.problems
    assert f"{', '.join(DRIVABLE)}, or linkage.UPPER.LOWER" in problem.message
