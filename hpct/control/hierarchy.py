"""The hierarchy tick: perceptions in, actuator commands out, levels computed top-down.

Each level reads its perceptions as a matrix product over the plant's base signals,
takes its references from the level above through its linkage (plus its own reference
signals), and updates its controller bank. Only the bottom level's outputs leave the
hierarchy. A controller may also drive parameters of the level below (``drives``) or
entries of the linkage under that level; levels are never skipped.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from hpct.control.bank import ControllerBank
from hpct.control.drivable import DRIVABLE
from hpct.control.fast import compile_tick
from hpct.control.linkage import Linkage
from hpct.control.perception import RateBlend

PARAMS = DRIVABLE  # the name hpct.experiment imports


@dataclass
class ParamDrive:
    """``value = where(set_mask, S @ o_above, base) + A @ o_above`` for one parameter."""

    add: np.ndarray  # (n_level, n_above)
    set_: np.ndarray  # (n_level, n_above)
    set_mask: np.ndarray  # (n_level,) bool

    def value(self, base: np.ndarray, above: np.ndarray) -> np.ndarray:
        out = base + self.add @ above
        if self.set_mask.any():
            out = np.where(self.set_mask, self.set_ @ above, out)
        return out


@dataclass
class EntryDrive:
    """Linkage entry (upper, lower) driven by controller ``source`` two levels up."""

    upper: int
    lower: int
    source: int
    gain: float
    mode: str


@dataclass
class RoleSwitch:
    """A gait's rewrite of the linkage two levels below it: each column belongs to a leg
    whose stance output (two levels up) scales it, by ``s`` on support rows (the body
    controllers) and by ``1 - s`` on the other rows (the leg's foot controllers)."""

    stance: np.ndarray  # (n_lower,) index of each column's stance output two levels up
    # (-1: a column of no leg, always support)
    support_rows: np.ndarray  # (n_upper, 1) bool

    def __post_init__(self) -> None:
        self._rows = self.support_rows[:, 0]
        self._ext: np.ndarray | None = None  # the outputs two up, then 1.0
        self._factor = np.empty((self.support_rows.shape[0], self.stance.shape[0]))

    def apply(self, matrix: np.ndarray, two_up: np.ndarray) -> np.ndarray:
        """``matrix`` with each column scaled, by ``s`` on support rows and ``1 - s`` on
        the others (the stance output ``s`` of its leg, 1 for no leg)."""
        if self._ext is None or self._ext.shape[0] != two_up.shape[0] + 1:
            self._ext = np.ones(two_up.shape[0] + 1)
        self._ext[:-1] = two_up
        s = self._ext.take(self.stance)
        self._factor[:] = 1.0 - s
        self._factor[self._rows] = s
        return matrix * self._factor


@dataclass
class Level:
    name: str
    bank: ControllerBank
    perception: np.ndarray  # (n, n_base)
    linkage: Linkage | None
    span: slice  # this level's controllers in the concatenated vectors
    drives: dict[str, ParamDrive] = field(default_factory=dict)
    entry_drives: list[EntryDrive] = field(default_factory=list)
    role_switch: RoleSwitch | None = None
    blend: RateBlend | None = None  # perceptions corrected by other signals' rates

    @property
    def size(self) -> int:
        return self.perception.shape[0]


class Hierarchy:
    """``fast``: use the generated tick of :mod:`hpct.control.fast`: it is built at the
    first tick after construction or ``reset``, from the gains and linkages then, and
    replaces ``tick`` on the instance until ``reset``. With ``fast=False`` the general tick
    below runs (``tick_count`` counts its ticks: the clock of the linkages it updates)."""

    def __init__(self, levels: list[Level], actuator_index: np.ndarray,
                 fast: bool = True) -> None:
        self.levels = levels
        self.actuator_index = actuator_index  # bottom-level positions, in actuator order
        n = levels[-1].span.stop
        # perceptions, references, outputs in that order: one buffer, written in one call
        self.buffer = np.zeros(3 * n)
        self.perceptions = self.buffer[:n]
        self.references = self.buffer[n:2 * n]
        self.outputs = self.buffer[2 * n:]
        self.tick_count = 0
        self.fast = fast
        self.fast_source: str | None = None  # the generated tick, when in use

    def reset(self) -> None:
        for level in self.levels:
            level.bank.reset()
            if level.blend is not None:
                level.blend.reset()
        self.__dict__.pop("tick", None)  # the generated tick, rebuilt at the next tick
        self.fast_source = None
        self.tick_count = 0

    def linkage_matrix(self, index: int) -> np.ndarray:
        """The linkage into level ``index`` as used this tick (with entry drives)."""
        level = self.levels[index]
        assert level.linkage is not None
        matrix = level.linkage.matrix
        if level.role_switch is not None:
            matrix = level.role_switch.apply(matrix, self.outputs[self.levels[index - 2].span])
        if level.entry_drives:
            matrix = matrix.copy()
            two_up = self.outputs[self.levels[index - 2].span]
            for d in level.entry_drives:  # a "set" entry starts from zero
                if d.mode == "set":
                    matrix[d.upper, d.lower] = 0.0
            for d in level.entry_drives:
                matrix[d.upper, d.lower] += d.gain * two_up[d.source]
        return matrix

    def tick(self, signals: np.ndarray, own_references: np.ndarray) -> np.ndarray:
        """One control tick. ``signals``: the plant's base readings; ``own_references``:
        every controller's reference signal at this time. Returns actuator commands."""
        if self.fast and self.tick_count == 0:
            fast_tick, self.fast_source = compile_tick(self)
            self.tick = fast_tick  # type: ignore[method-assign, assignment]
            return fast_tick(signals, own_references)
        above = self._levels(signals, own_references, 0, None)
        self.tick_count += 1
        return above[self.actuator_index]

    def tick_split(self, late: np.ndarray, fresh: np.ndarray, own_references: np.ndarray,
                   split: int, delay: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        """One control tick with the sensing and actuation delays above level ``split``
        (``plant.params.randomise.delay_above``): the levels above it perceive ``late``,
        it and the levels below ``fresh``, and every output of the levels above reaches it
        through ``delay`` (its references, and a gait's rewrite of the linkage into it).
        Always the general tick."""
        self._levels(late, own_references, 0, None, stop=split)
        upper = self.outputs[:self.levels[split].span.start]
        sent = upper.copy()
        upper[:] = delay(sent)  # as they arrive, for the levels below; then as sent
        above = self._levels(fresh, own_references, split, upper[self.levels[split - 1].span])
        upper[:] = sent
        self.tick_count += 1
        return above[self.actuator_index]

    def _levels(self, signals: np.ndarray, own_references: np.ndarray, start: int,
                above: np.ndarray | None, stop: int | None = None) -> np.ndarray:
        """Levels ``start`` to ``stop`` (the bottom when None) of this tick, ``above`` the
        outputs reaching the first; returns the last one's outputs."""
        tick = self.tick_count
        for index in range(start, len(self.levels) if stop is None else stop):
            level = self.levels[index]
            span = level.span
            y = np.matmul(level.perception, signals, out=self.perceptions[span])
            if level.blend is not None:  # the buffer keeps the perceived signal itself
                y = level.blend.perceive(y, signals)
            r = self.references[span]
            if above is None or level.linkage is None:
                r[:] = own_references[span]
            else:
                level.linkage.update(tick)  # a no-op for static linkages
                matrix = self.linkage_matrix(index) \
                    if level.entry_drives or level.role_switch is not None \
                    else level.linkage.matrix
                np.add(own_references[span], above @ matrix, out=r)
            if level.drives and above is not None:
                o, r[:] = self._driven_update(level, r.copy(), y, above)
            else:
                o = level.bank.update(r, y)
            self.outputs[span] = o
            above = o
        assert above is not None
        return above

    @staticmethod
    def _driven_update(level: Level, r: np.ndarray, y: np.ndarray,
                       above: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Update with driven parameters; returns (outputs, references used)."""
        bank = level.bank
        gains: dict[str, np.ndarray] = {}
        offset = None
        for name, drive in level.drives.items():
            if name == "reference":
                r = drive.value(r, above)
            elif name == "bias":
                offset = drive.value(np.zeros(level.size), above)
            elif name == "bias_rate":
                bank.bias_rate = drive.value(np.zeros(level.size), above)
            else:
                gains[name] = drive.value(getattr(bank.gains, name), above)
        return bank.update(r, y, offset=offset, **gains), r
