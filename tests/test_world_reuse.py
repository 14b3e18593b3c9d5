"""Reuse of the built pybullet world across runs in one process (issue 16, point 3).

A run on a world an earlier run left (restored, not rebuilt) must equal a run on a fresh
build bit for bit: metrics and the whole trace. What the world is kept under (the key),
when it is not kept, and the cache's bounds are checked on the plant itself. About 3 s.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

import hpct
from hpct.backends.base import Disturbance
from hpct.backends.legged import world as world_cache
from hpct.backends.legged.params import LeggedParams
from hpct.backends.legged.plant import LeggedPlant
from hpct.backends.legged.world import WORLDS, World, WorldCache
from tests.conftest import CONFIGS

DT = 1.0 / 240.0
# knocked over sideways: the world it leaves has the body and feet far from the start,
# in contact, moving
KICK = "disturbances=[{kind: velocity, target: body, at: 0.3, value: [4.0, 3.0, 1.5]}]"


@pytest.fixture(autouse=True)
def _no_idle_worlds(monkeypatch: pytest.MonkeyPatch) -> Any:
    monkeypatch.delenv(world_cache.ENV, raising=False)
    WORLDS.clear()
    WORLDS.hits = WORLDS.misses = 0
    yield
    WORLDS.clear()


def _run(config: str, *overrides: str) -> tuple[dict[str, Any], Any]:
    result = hpct.load(CONFIGS / config, overrides=list(overrides)).run()
    metrics = dict(result.metrics)
    metrics.pop("wall_time")
    return metrics, result.rollout


def _assert_same(a: tuple[dict[str, Any], Any], b: tuple[dict[str, Any], Any]) -> None:
    assert json.dumps(a[0], sort_keys=True, default=str) == \
        json.dumps(b[0], sort_keys=True, default=str)
    for name in ("recorded", "command", "controller_block"):
        assert np.array_equal(getattr(a[1], name), getattr(b[1], name)), name


@pytest.mark.parametrize("config", ["quadruped.yaml", "quadruped_walk.yaml"])
def test_a_run_on_a_reused_world_equals_one_on_a_fresh_build(
        config: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run A fresh; then A, B (the same plant knocked over) and A again, reusing the
    world: the last A is the fresh A exactly. quadruped_walk senses its feet's contacts
    from the first tick (a restored world must report none left from the run before)."""
    a = ("timing.duration=1.2",)
    monkeypatch.setenv(world_cache.ENV, "0")
    fresh = _run(config, *a)
    assert len(WORLDS) == 0  # reuse off: nothing kept
    monkeypatch.delenv(world_cache.ENV)
    _run(config, *a)
    assert (WORLDS.misses, WORLDS.hits, len(WORLDS)) == (1, 0, 1)
    knocked = _run(config, "timing.duration=1.0", KICK)
    assert WORLDS.hits == 1
    assert knocked[0]["plant"]["max_tilt_deg"] > 10.0  # the world was really disturbed
    again = _run(config, *a)
    assert (WORLDS.misses, WORLDS.hits) == (1, 2)
    _assert_same(fresh, again)


def _mass(plant: LeggedPlant) -> float:
    return float(plant._client.getDynamicsInfo(plant.robot, -1)[0])


def test_the_key_holds_every_parameter_and_a_held_world_is_never_shared() -> None:
    one = LeggedPlant(LeggedParams(), DT)
    one.reset(0)
    other = LeggedPlant(LeggedParams(), DT)
    other.reset(0)  # the same key while `one` holds its world: a world of its own
    assert other._cid != one._cid
    one.close()
    other.close()
    assert len(WORLDS) == 1  # one kept per key; the other closed
    heavy = LeggedPlant(LeggedParams(body={"mass": 9.0}), DT)
    heavy.reset(0)
    assert WORLDS.hits == 0 and _mass(heavy) == 9.0
    heavy.close()
    again = LeggedPlant(LeggedParams(), DT)
    again.reset(0)
    assert WORLDS.hits == 1 and _mass(again) == 8.0
    again.close()
    # the seed is in the key only where the build draws from it (the food blobs)
    assert again._world_key(0) == again._world_key(1)
    food = LeggedPlant(LeggedParams(objects={"food": {"count": 3}}), DT)
    assert food._world_key(0) != food._world_key(1)


def test_worlds_that_restoring_cannot_return_are_never_kept() -> None:
    for params in (LeggedParams(terrain={"kind": "rough", "size": 2.0}),  # differ when reused
                   LeggedParams(terrain={"kind": "stairs"}),
                   LeggedParams(body={"start_height": 0.08})):  # the body near the ground
        plant = LeggedPlant(params, DT)
        assert plant._world_key(0) is None
        plant.reset(0)
        plant.close()
    assert len(WORLDS) == 0
    plant = LeggedPlant(LeggedParams(), DT)
    plant.reset(0)
    plant.disturb(Disturbance("remove_leg", "leg0", np.zeros(0)))  # dynamics changed
    plant.close()
    plant.reset(0)
    _ = plant.client  # handed out: anything may have been done with it
    plant.close()
    assert len(WORLDS) == 0 and WORLDS.misses == 2


def test_the_cache_is_bounded_and_closes_what_it_drops() -> None:
    closed: list[str] = []

    def world(key: str) -> World:
        return World(key, None, 0, close=lambda: closed.append(key))

    cache = WorldCache(size=2)
    for key in ("a", "b", "c"):
        cache.give(world(key))
    assert closed == ["a"] and len(cache) == 2  # the least recently given goes
    taken = cache.take("b")
    assert taken is not None and cache.take("b") is None  # checked out: once
    cache.give(world("c"))  # a second world for a kept key replaces (closes) the first
    assert closed == ["a", "c"]
    cache.clear()
    assert sorted(closed) == ["a", "c", "c"] and len(cache) == 0


def test_a_run_that_drops_a_leg_copy_builds_its_own_world(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A leg's loose copy is a body added mid-run; on a restored world the run parted from
    the fresh one at the removal (docs/scripts/check_world_reuse.py found it). So a run
    with remove_leg scheduled takes no idle world (and leaves none): equal to fresh."""
    config, a = "quadruped_leg_loss.yaml", ("timing.duration=3.2",)  # the leg goes at 3 s
    monkeypatch.setenv(world_cache.ENV, "0")
    fresh = _run(config, *a)
    monkeypatch.delenv(world_cache.ENV)
    _run(config, "timing.duration=1.0", KICK)  # no leg lost: its world is kept
    assert len(WORLDS) == 1
    again = _run(config, *a)
    assert WORLDS.hits == 0 and len(WORLDS) == 1 and again[0]["plant"]["legs_removed"] == 1
    _assert_same(fresh, again)
