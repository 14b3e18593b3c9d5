"""The legged robot's pybullet world: connecting to the engine, the world's settings
(``plant.params.world``), and built worlds kept for the next run of the same plant in
this process.

Building a pybullet world (a client, the terrain, the robot's URDF) costs about 30 ms, as
much as a tenth of a short run. A sweep worker, ``hpct compare`` and the tests run the
same plant again and again, so a plant that closes a clean world hands it here instead of
disconnecting it, and the next plant with the same key takes it back and restores its
saved initial state instead of building it again.

Rules that keep a reused world from leaking anything between runs:

* The key names everything the build depends on (the plant class, every parameter, the
  physics step, the seed where the build draws from it, the robot file's identity); a
  world is only ever handed to a plant with an equal key.
* A world is checked out while a plant holds it: two plants never share one.
* A plant offers a world back only if its run changed nothing that restoring the saved
  state does not undo (positions, velocities, contacts); a run that changed the world's
  structure or dynamics (a removed leg, an eaten food blob) closes it instead.
* At most :data:`MAX_WORLDS` are kept, least recently used evicted (closed); every kept
  world is closed when the process exits.

``HPCT_WORLD_REUSE=0`` (or ``false``/``no``/``off``) turns reuse off: every reset builds
a fresh world, as before (``benchmarks/bench_sweep.py --reuse`` compares the two).
"""

from __future__ import annotations

import atexit
import contextlib
import os
import sys
from collections import OrderedDict
from collections.abc import Callable, Hashable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

ENV = "HPCT_WORLD_REUSE"
MAX_WORLDS = 2  # enough for two plants run in turn (hpct compare A B); each is a few MB


class WorldParams(BaseModel):
    """``plant.params.world``: the engine's settings and where the robot starts."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    solver_iterations: int = Field(50, ge=1, le=10_000,
                                   description="Bullet constraint solver iterations")
    start_yaw: float = Field(0.0, description="initial world heading, rad")


@contextmanager
def stdout_to_stderr() -> Iterator[None]:
    """Send what C code prints to stdout (pybullet's banners) to stderr meanwhile, so that
    stdout carries only hpct's own output (``hpct run --json``)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def pybullet_module() -> ModuleType:
    """pybullet, imported quietly (its import prints a build banner to stdout)."""
    from hpct.backends.quiet import quiet_engine

    with quiet_engine():
        import pybullet
    return pybullet


def connect(gui: bool) -> Any:
    """A fresh BulletClient (DIRECT, or GUI when asked and a display exists)."""
    pybullet = pybullet_module()
    from pybullet_utils import bullet_client

    mode = pybullet.GUI if gui and os.environ.get("DISPLAY") else pybullet.DIRECT
    from hpct.backends.quiet import quiet_engine

    with quiet_engine():  # its argv[0]= banner
        return bullet_client.BulletClient(connection_mode=mode)


def restore(c: Any, state: int, robot: int) -> None:
    """Return a used world to the state saved right after its build. ``restoreState``
    sets positions and velocities but keeps the run's contact pairs, whose stale points
    ``getContactPoints`` would report before the first step (a fresh world has none):
    so the robot is first moved out of reach of everything and a collision pass drops
    every pair of it, then the state is restored again."""
    c.restoreState(state)
    c.resetBasePositionAndOrientation(robot, (0.0, 0.0, 1e6), (0.0, 0.0, 0.0, 1.0))
    c.performCollisionDetection()
    c.restoreState(state)


# ------------------------------------------------------------------ reuse


def enabled() -> bool:
    """Reuse is on unless the environment turns it off."""
    return os.environ.get(ENV, "1").strip().lower() not in ("0", "false", "no", "off")


@dataclass(eq=False)
class World:
    """One built world: the engine handle, its saved initial state and what the plant
    built into it (body ids, the terrain), closed by ``close``."""

    key: Hashable
    client: Any
    state: int
    built: dict[str, Any] = field(default_factory=dict)
    close: Callable[[], None] = lambda: None


class WorldCache:
    """A bounded, keyed store of idle worlds (see the module docstring)."""

    def __init__(self, size: int = MAX_WORLDS) -> None:
        self.size = size
        self._idle: OrderedDict[Hashable, World] = OrderedDict()
        self.hits = 0
        self.misses = 0

    def take(self, key: Hashable) -> World | None:
        """The idle world built for ``key``, now checked out; None if there is none."""
        world = self._idle.pop(key, None)
        if world is None:
            self.misses += 1
        else:
            self.hits += 1
        return world

    def give(self, world: World) -> None:
        """Keep an idle world for the next plant with its key (evicting the oldest)."""
        old = self._idle.pop(world.key, None)
        if old is not None and old is not world:
            _close(old)
        self._idle[world.key] = world
        while len(self._idle) > self.size:
            _close(self._idle.popitem(last=False)[1])

    def clear(self) -> None:
        """Close every idle world."""
        while self._idle:
            _close(self._idle.popitem()[1])

    def __len__(self) -> int:
        return len(self._idle)


def _close(world: World) -> None:
    with contextlib.suppress(Exception):  # already gone (engine shut down at exit)
        world.close()


WORLDS = WorldCache()
atexit.register(WORLDS.clear)
