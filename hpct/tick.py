"""What a stepped run shows of one tick (:class:`Tick`, named :class:`Values`) and its
references between ticks (:class:`References`): views into a
:class:`~hpct.simulation.Simulation`'s recording."""

from __future__ import annotations

from collections.abc import Iterator, Mapping, MutableMapping
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from hpct.simulation import Simulation

__all__ = ["References", "Tick", "Values"]


class Values(Mapping[str, float]):
    """Named values of one tick: ``values["bob.x"]``; ``values.array`` is the array itself
    (in :attr:`names` order), a view into the run's recording."""

    __slots__ = ("_index", "array")

    def __init__(self, index: Mapping[str, int], array: np.ndarray) -> None:
        self._index, self.array = index, array

    def __getitem__(self, name: str) -> float:
        return float(self.array[self._index[name]])

    def __iter__(self) -> Iterator[str]:
        return iter(self._index)

    def __len__(self) -> int:
        return len(self._index)

    @property
    def names(self) -> list[str]:
        return list(self._index)

    def __repr__(self) -> str:
        return "{" + ", ".join(f"{k!r}: {self[k]:.6g}" for k in self._index) + "}"


class Tick:
    """What one control tick saw and did: its start ``time`` (s), the plant ``signals`` the
    hierarchy perceives, every controller's ``perceptions``, ``references`` and ``outputs``,
    and the actuator ``command`` written (each a :class:`Values`, read from the run's
    recording when asked for)."""

    __slots__ = ("_sim", "index")

    def __init__(self, sim: Simulation, index: int) -> None:
        self._sim, self.index = sim, index

    @property
    def time(self) -> float:
        return self.index * self._sim.dt

    @property
    def signals(self) -> Values:
        sim = self._sim
        return Values(sim._sig_index, sim._readings[self.index, :sim._n_base])

    def _block(self, part: int) -> Values:
        sim = self._sim
        n = len(sim.controllers)
        row = sim.rollout.controller_block[self.index]  # type: ignore[index]
        return Values(sim._ctrl_index, row[part * n:(part + 1) * n])

    @property
    def perceptions(self) -> Values:
        return self._block(0)

    @property
    def references(self) -> Values:
        return self._block(1)

    @property
    def outputs(self) -> Values:
        return self._block(2)

    @property
    def command(self) -> Values:
        return Values(self._sim._act_index, self._sim.rollout.command[self.index])

    def __repr__(self) -> str:
        return f"Tick({self.index}, t={self.time:g} s)"


class References(MutableMapping[str, float]):
    """The controllers' own references (the config's ``references:``, added to what a
    linkage delivers): reading gives the value the next tick uses; setting one holds the
    new value from the next tick to the end of the run."""

    def __init__(self, sim: Simulation) -> None:
        self._sim = sim

    def __getitem__(self, name: str) -> float:
        sim = self._sim
        return float(sim._own[min(sim.tick_index, sim.ticks - 1), sim._column(name)])

    def __setitem__(self, name: str, value: float) -> None:
        sim = self._sim
        sim._own[sim.tick_index:, sim._column(name)] = float(value)

    def __delitem__(self, name: str) -> None:
        raise TypeError("a controller always has a reference; set it to 0.0 instead")

    def __iter__(self) -> Iterator[str]:
        return iter(self._sim.controllers)

    def __len__(self) -> int:
        return len(self._sim.controllers)
