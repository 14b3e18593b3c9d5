"""The ``sequence:`` block of a level: a sequence of states, each setting its channels'
outputs, that moves to the next state when a perception crosses a threshold (Powers'
sequence level: which state the level is in is what it has perceived so far).

A level with a sequence has its own controllers first, then one generated controller per
channel. A channel perceives what its ``perceive`` names (nothing, if it only sets a
value) and outputs the value its state sets: a reference sent down through the linkage,
or a parameter of the level below through the channel's ``drives``. At each tick the
current state's transitions are tried in order on this tick's perceptions; the first that
holds moves the sequence to its state, whose values are the tick's outputs.
"""

from __future__ import annotations

from pydantic import Field, model_validator

from hpct.config.base import DriveConfig, Name, Strict
from hpct.config.errors import FieldError
from hpct.control.sequence import SequenceSettings
from hpct.suggest import did_you_mean

Perception = str | dict[str, float]


class Channel(Strict):
    """One output (and perception) of a sequence."""

    name: Name = Field(description="unique within the experiment, like a controller's")
    perceive: Perception | None = Field(
        None, description="a signal or {signal: weight, ...} the transitions may watch "
        "(none: the channel perceives nothing)")
    value: float = Field(0.0, description="its output in a state that does not set it")
    drives: list[DriveConfig] = Field(
        default_factory=list, description="outputs routed to lower-level parameters, as a "
        "controller's `drives`")


class Transition(Strict):
    """Move to ``to`` when channel ``when``'s perception is ``below`` or ``above`` a value."""

    to: str = Field(description="the state moved to")
    when: str = Field(description="a channel with a perception")
    below: float | None = Field(None, description="holds when the perception is below this")
    above: float | None = Field(None, description="holds when the perception is above this")

    @model_validator(mode="after")
    def _one_test(self) -> Transition:
        if (self.below is None) == (self.above is None):
            raise ValueError("a transition needs exactly one of `below` or `above`")
        return self


class State(Strict):
    name: Name = Field(description="unique within the sequence")
    set: dict[str, float] = Field(default_factory=dict,
                                  description="channel outputs in this state")
    next: list[Transition] = Field(default_factory=list,
                                   description="tried in order each tick; the first that "
                                   "holds moves the sequence")


class Sequence(Strict):
    """A level's sequence of states (see :mod:`hpct.config.sequence`)."""

    channels: list[Channel] = Field(min_length=1, description="generated controllers, "
                                    "after the level's own")
    states: list[State] = Field(min_length=1, description="the states")
    start: str | None = Field(None, description="the first state (default the first listed)")

    @model_validator(mode="after")
    def _names(self) -> Sequence:
        channels = [c.name for c in self.channels]
        states = [s.name for s in self.states]
        for kind, names in (("channel", channels), ("state", states)):
            twice = sorted({n for n in names if names.count(n) > 1})
            if twice:
                raise ValueError(f"{kind} {twice[0]!r} appears twice")
        watched = {c.name for c in self.channels if c.perceive is not None}
        if self.start is not None and self.start not in states:
            raise FieldError("start", f"no state {self.start!r}"
                             f"{did_you_mean(self.start, states)}")
        for si, s in enumerate(self.states):
            for key in s.set:
                if key not in channels:
                    raise FieldError(("states", si, "set", key), f"{key!r} is no channel"
                                     f"{did_you_mean(key, channels)}")
            for ti, t in enumerate(s.next):
                if t.to not in states:
                    raise FieldError(("states", si, "next", ti, "to"), f"no state {t.to!r}"
                                     f"{did_you_mean(t.to, states)}")
                if t.when not in watched:
                    raise FieldError(("states", si, "next", ti, "when"), f"{t.when!r} is no "
                                     f"channel with a perception"
                                     f"{did_you_mean(t.when, sorted(watched))}")
        return self


def _threshold(t: Transition) -> float:
    value = t.above if t.below is None else t.below
    assert value is not None
    return float(value)


def settings(seq: Sequence, offset: int) -> SequenceSettings:
    """The core's form of ``seq``, its channels at ``offset`` in the level."""
    channels = [c.name for c in seq.channels]
    states = [s.name for s in seq.states]
    outputs = tuple(tuple(s.set.get(c.name, c.value) for c in seq.channels)
                    for s in seq.states)
    transitions = tuple(
        tuple((states.index(t.to), channels.index(t.when), _threshold(t), t.above is not None)
              for t in s.next)
        for s in seq.states)
    start = states.index(seq.start) if seq.start is not None else 0
    return SequenceSettings(offset, outputs, transitions, start, tuple(states))
