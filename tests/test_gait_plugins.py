"""A gait pattern added from outside the package (a registry call, an entry point) and a
real pybullet walk with it; a mistyped pattern name is one located line."""

from __future__ import annotations

import importlib.metadata
import subprocess
from collections.abc import Iterator

import numpy as np
import pytest

import hpct
from hpct.config.errors import ConfigError
from hpct.control import gait
from hpct.control.gait import patterns
from tests.conftest import console_script


def swapped_tripod(legs: int, duty: float) -> list[float]:
    """The tripod with its groups swapped: the group holding leg 1 lifts first."""
    return [round(o + 0.5, 12) % 1.0 for o in gait.offsets("tripod", legs, duty)]


SWAPPED = gait.GaitPattern(swapped_tripod, "the tripod, the other group first")


@pytest.fixture
def registered() -> Iterator[str]:
    gait.register("swapped_tripod", SWAPPED)
    yield "swapped_tripod"
    gait.unregister("swapped_tripod")


def test_a_registered_pattern_walks_the_hexapod_on_pybullet(registered: str) -> None:
    """hexapod_walk with ``--set levels.gait.gait.pattern=swapped_tripod``, 4 s (2 s of
    walking): the first legs to lift are the new pattern's first group (1, 2, 5; the
    built-in tripod lifts 0, 3, 4 first), and the body walks forward without falling."""
    result = hpct.load("configs/hexapod_walk.yaml", overrides=[
        f"levels.gait.gait.pattern={registered}", "timing.duration=4"]).run()
    assert result.status == "ok" and result.metrics["plant"]["fell"] is False
    r = result.rollout
    stance = np.stack([r.output[:, r.index(f"leg{i}_stance")] for i in range(6)], axis=1)
    first = int(np.argmax((stance < 0.5).any(axis=1)))  # the first tick a leg steps
    assert r.time[first] == pytest.approx(2.0, abs=0.05)
    assert set(np.flatnonzero(stance[first] < 0.5)) == {1, 2, 5}
    x = r.recorded[:, r.records.index("body.x")]
    walked = float(x[-1] - x[first])
    assert walked > 0.05, f"walked {walked:.3f} m in 2 s"


def test_an_entry_point_pattern_is_found_by_name(monkeypatch: pytest.MonkeyPatch) -> None:
    """An installed package's ``hpct.gait_patterns`` entry point is registered when a name
    is first not found; its offsets and (none) travel orders are the pattern's."""
    ep = importlib.metadata.EntryPoint("swapped_ep", f"{__name__}:SWAPPED",
                                       patterns.ENTRY_POINT_GROUP)
    monkeypatch.setattr(importlib.metadata, "entry_points",
                        lambda group: [ep] if group == patterns.ENTRY_POINT_GROUP else [])
    monkeypatch.setattr(patterns._plugins, "loaded", False)
    try:
        assert gait.offsets("swapped_ep", 6) == [0.5, 0.0, 0.0, 0.5, 0.5, 0.0]
        assert gait.travel_orders("swapped_ep", 6, 0.5) == {}
        assert "swapped_ep" in patterns.names()
    finally:
        gait.unregister("swapped_ep")


def test_a_registered_pattern_cannot_shadow_a_built_in() -> None:
    with pytest.raises(gait.UnknownGaitPattern, match="built in"):
        gait.register("tripod", swapped_tripod)
    with pytest.raises(gait.UnknownGaitPattern, match="must be letters"):
        gait.register("two words", swapped_tripod)


def test_a_mistyped_pattern_is_one_located_line() -> None:
    """Located where the name was written (here the --set), with the closest name."""
    out = subprocess.run([*console_script(), "validate", "configs/hexapod_walk.yaml", "--set",
                          "levels.gait.gait.pattern=tripd"], capture_output=True, text=True)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr
    assert lines[0].startswith("--set:1:1: levels.gait.gait.pattern: unknown gait pattern "
                               "'tripd' (did you mean 'tripod'?); known: wave, crawl, ")


def test_a_pattern_that_fails_for_the_plant_is_one_located_line() -> None:
    """A registered pattern with no answer for six legs (here: it gives four offsets, or
    raises) is reported at the gait's pattern, not as a traceback. (The levels below it
    then report the channels they miss, as they do for a wrong count of ``offsets``.)"""
    def four(legs: int, duty: float) -> list[float]:
        return [0.0, 0.25, 0.5, 0.75]

    def broken(legs: int, duty: float) -> list[float]:
        raise ValueError("quadrupeds only")

    for name, fn, message in (("four_only", four, "gave 4 offsets for 6 legs"),
                              ("broken", broken, "failed for 6 legs: ValueError: "
                               "quadrupeds only")):
        gait.register(name, fn)
        try:
            with pytest.raises(ConfigError) as err:
                hpct.load("configs/hexapod_walk.yaml",
                          overrides=[f"levels.gait.gait.pattern={name}"])
            first = str(err.value).splitlines()[0]
            assert first.startswith("--set:1:1: levels.gait.gait.pattern: ") and message in first
        finally:
            gait.unregister(name)
