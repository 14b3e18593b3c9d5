"""The bank of a level with a ``sequence:`` (:mod:`hpct.config.sequence`): its own
controllers (a :class:`ControllerBank`, if it has any) and, after them, the sequence's
channels, whose outputs are the values of the state the sequence is in."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hpct.control.bank import ControllerBank


@dataclass(frozen=True)
class SequenceSettings:
    """What the core runs: per state its outputs (one per channel) and its transitions
    as (next state, channel index, threshold, above)."""

    offset: int  # the channels' first position in the level
    outputs: tuple[tuple[float, ...], ...]
    transitions: tuple[tuple[tuple[int, int, float, bool], ...], ...]
    start: int
    states: tuple[str, ...]


class SequenceBank:
    """``update(r, y)`` as a controller bank's: the controllers take their part of ``r``
    and ``y`` (and of driven gains), the channels' perceptions move the sequence, and the
    channels output the state's values. ``state`` is the current state's index."""

    def __init__(self, settings: SequenceSettings, controllers: ControllerBank | None) -> None:
        self.settings = settings
        self.controllers = controllers
        self._outputs = np.array(settings.outputs, dtype=float)
        self.state = settings.start

    def reset(self) -> None:
        self.state = self.settings.start
        if self.controllers is not None:
            self.controllers.reset()

    def step(self, perceived: np.ndarray) -> int:
        """Take the first transition of the current state that holds; the new state."""
        for to, channel, threshold, above in self.settings.transitions[self.state]:
            value = perceived[channel]
            if (value > threshold) if above else (value < threshold):
                self.state = to
                break
        return self.state

    def update(self, r: np.ndarray, y: np.ndarray, offset: np.ndarray | None = None,
               **gains: np.ndarray | None) -> np.ndarray:
        n = self.settings.offset
        channels = self._outputs[self.step(y[n:])]
        if self.controllers is None:
            return channels.copy()
        own = self.controllers.update(
            r[:n], y[:n], offset=None if offset is None else offset[:n],
            **{k: None if v is None else v[:n] for k, v in gains.items()})
        return np.concatenate([own, channels])
