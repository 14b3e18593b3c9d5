"""A plant's world drawn per run, and imperfect sensing and actuation
(``plant.params.randomise``), shared by the plants that offer it (the legged plant:
:mod:`hpct.backends.legged.randomise`; the cart-pole: :mod:`hpct.backends.pymunk_cartpole`).

Every factor is drawn once per run from its own stream, seeded by the plant's seed and
the factor's name (:func:`stream`): adding a factor to a config leaves the other factors'
draws as they were. A range is ``[lo, hi]`` (uniform; ``lo == hi`` or a single number: that
value).

Sensing and actuation (:class:`Channel`, run by :class:`hpct.simulation.Simulation`
between the plant and the hierarchy):

* ``noise: {KIND: STD}``: Gaussian noise (standard deviation STD, times ``noise_scale``)
  added every control tick to each signal of that kind (the plant names its kinds and
  which signal is which, :meth:`RandomiseParams.kind_of`);
* ``sensing_delay``: the hierarchy sees the (noisy) readings this many control ticks late
  (the first reading until there are enough);
* ``actuation_delay``: the plant applies the hierarchy's command this many control ticks
  late (zero until then);
* ``delay_above: LEVEL``: the delays enter above that level instead (a servo's place):
  the levels above it see the late readings and their outputs (the references, a gait's
  rewrite of the linkage into it) reach it ``actuation_delay`` ticks late (zero until
  then); it and the levels below see this tick's readings (noisy: the noise stays on
  every level) and drive the plant at once.

The hierarchy sees only the noisy, late signals; the plant's metrics and the controllers'
metrics use the truth (each controller's perception recomputed from the true readings).

Not :class:`hpct.config.models.NoiseConfig`: that one perturbs a linkage's matrix entries
(a property of the controller), this one the plant's sensors and motors.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Callable, Sequence
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

MAX_DELAY = 1000  # control ticks

Range = tuple[float, float]


def stream(seed: int, name: str) -> np.random.Generator:
    """The factor ``name``'s own random stream for a run whose plant seed is ``seed``."""
    return np.random.default_rng(np.random.SeedSequence(
        seed, spawn_key=(zlib.crc32(name.encode()),)))


def parse_range(value: Any, *, low: float | None = None, low_open: bool = False,
                what: str = "") -> Range:
    """``[lo, hi]`` or one number, finite, ``lo <= hi``, and at least ``low`` (above it
    when ``low_open``); ValueError naming what is wrong."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        value = [value, value]
    if not isinstance(value, list | tuple) or len(value) != 2 or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value):
        raise ValueError("a range is [lo, hi] (two numbers) or one number"
                         + (" (an empty range draws nothing)" if value in ([], ()) else ""))
    lo, hi = float(value[0]), float(value[1])
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"the range [{value[0]}, {value[1]}] is not finite")
    if lo > hi:
        raise ValueError(f"the range [{lo:g}, {hi:g}] is reversed (lo > hi)")
    if low is not None and (lo <= low if low_open else lo < low):
        raise ValueError(f"the range [{lo:g}, {hi:g}] goes {'to' if low_open else 'below'} "
                         f"{low:g}{f' ({what})' if what else ''}")
    return lo, hi


def draw(seed: int, name: str, r: Range, size: int | None = None) -> Any:
    """Uniform over ``r`` from the factor's own stream (a float, or ``size`` of them)."""
    rng = stream(seed, name)
    if size is None:
        return float(rng.uniform(r[0], r[1])) if r[1] > r[0] else r[0]
    return rng.uniform(r[0], r[1], size) if r[1] > r[0] else np.full(size, r[0])


def parse_delay(value: Any) -> tuple[int, int]:
    """``N`` or ``[lo, hi]`` control ticks, whole, 0 to MAX_DELAY, lo <= hi."""
    if isinstance(value, bool) or not (isinstance(value, int | float) or (
            isinstance(value, list | tuple) and value)):
        raise ValueError("a delay is a number of control ticks N or a range [lo, hi]")
    if isinstance(value, int | float) and value < 0:
        raise ValueError(f"a delay is never negative, not {value:g}")
    lo, hi = parse_range(value, low=0.0, what="a delay is never negative")
    if lo != int(lo) or hi != int(hi):
        raise ValueError("a delay is a whole number of control ticks")
    if hi > MAX_DELAY:
        raise ValueError(f"a delay of {hi:g} ticks is beyond the {MAX_DELAY} allowed")
    return int(lo), int(hi)


class RandomiseParams(BaseModel):
    """The sensing and actuation part of ``plant.params.randomise`` (a plant's subclass
    adds its physical factors, names its signal kinds and says which signal is which)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    KINDS: ClassVar[tuple[str, ...]] = ()

    noise: dict[str, float] = Field(
        default_factory=dict, description="Gaussian sensor noise, standard deviation per "
        "kind of signal (the plant's kinds), added every control tick")
    noise_scale: float = Field(1.0, ge=0, description="every noise level times this")
    sensing_delay: tuple[int, int] | None = Field(
        None, description="control ticks the hierarchy sees the readings late: N or a "
        "range [lo, hi] drawn per run")
    actuation_delay: tuple[int, int] | None = Field(
        None, description="control ticks the plant applies the commands late: N or a range "
        "[lo, hi] drawn per run")

    delay_above: str | None = Field(
        None, description="a level's name: the delays enter above it (its references "
        "arrive late, the levels above see late readings); it and the levels below run on "
        "this tick's readings, as a servo does (none: the delays reach the whole hierarchy)")

    @field_validator("noise")
    @classmethod
    def _kinds(cls, v: dict[str, float]) -> dict[str, float]:
        for kind, std in v.items():
            if kind not in cls.KINDS:
                raise ValueError(f"no signal kind {kind!r}; kinds: {', '.join(cls.KINDS)}")
            if not math.isfinite(std) or std < 0:
                raise ValueError(f"noise.{kind}: a standard deviation is finite and >= 0, "
                                 f"not {std}")
        return v

    @field_validator("sensing_delay", "actuation_delay", mode="before")
    @classmethod
    def _delay(cls, v: Any) -> Any:
        return None if v is None else parse_delay(v)

    @classmethod
    def kind_of(cls, signal: str) -> str | None:
        """The kind of noise the plant's signal takes (None: none)."""
        return None

    @property
    def imperfect(self) -> bool:
        """Whether any sensing or actuation is imperfect (noise or a delay)."""
        return bool(self.noise and self.noise_scale > 0) or self._imperfect_extra() or any(
            d is not None and d[1] > 0 for d in (self.sensing_delay, self.actuation_delay))

    def _imperfect_extra(self) -> bool:
        """A subclass's further sensing errors (the legged plant's joint offsets)."""
        return False

    def delays(self, seed: int) -> dict[str, int]:
        """The run's sensing and actuation delays, control ticks (each its own draw)."""
        out = {}
        for name in ("sensing_delay", "actuation_delay"):
            r = getattr(self, name)
            if r is not None:
                out[name] = int(stream(seed, name).integers(r[0], r[1] + 1))
        return out

    def noise_std(self, signals: Sequence[str]) -> np.ndarray:
        """Each signal's noise, its kind's standard deviation times ``noise_scale``."""
        scale = self.noise_scale
        return np.array([scale * self.noise.get(k, 0.0) if (k := self.kind_of(s)) else 0.0
                         for s in signals])

    def channel(self, signals: Sequence[str], n_actuators: int, seed: int,
                plant: Any = None) -> Channel:
        """The run's sensing and actuation between ``plant`` and the hierarchy."""
        d = self.delays(seed)
        return Channel(self.noise_std(signals), d.get("sensing_delay", 0),
                       d.get("actuation_delay", 0), n_actuators, stream(seed, "noise"),
                       self.delay_above)


class DelayLine:
    """A ring buffer of ``delay`` + 1 control ticks: :meth:`at` stores tick ``k``'s value
    and returns tick ``k - delay``'s; before that, the value of tick 0 (``hold_first``, a
    sensor's first reading) or zero (a command not yet sent)."""

    def __init__(self, delay: int, hold_first: bool) -> None:
        self.delay = delay
        self._hold_first = hold_first
        self._buffer: np.ndarray | None = None

    def at(self, k: int, x: np.ndarray) -> np.ndarray:
        d = self.delay
        if d == 0:
            return x
        if self._buffer is None:
            self._buffer = np.zeros((d + 1, x.size))
        if k == 0 and self._hold_first:
            self._buffer[:] = x
        self._buffer[k % (d + 1)] = x
        if k < d and not self._hold_first:
            return np.zeros_like(x)
        return self._buffer[(k - d) % (d + 1)].copy()


class Channel:
    """Sensor noise and ring-buffer delays for one run (see the module docstring);
    ``above``: the level the delays enter above (``delay_above``; None: the whole
    hierarchy)."""

    def __init__(self, std: np.ndarray, sensing_delay: int, actuation_delay: int,
                 n_actuators: int, rng: np.random.Generator, above: str | None = None
                 ) -> None:
        self._std = std if bool(std.any()) else None
        self._normal: Callable[[int], np.ndarray] = rng.standard_normal
        # a sensing error the plant computes into the signals (the legged plant's joint
        # encoders: hpct.backends.legged.randomise.EncoderError); applied first
        self.computed: Any = None
        self.sensing_delay, self.actuation_delay = sensing_delay, actuation_delay
        self._seen = DelayLine(sensing_delay, hold_first=True)
        # the commands to the plant, or with delay_above the outputs sent down to that level
        self._sent = DelayLine(actuation_delay, hold_first=False)
        self.above = above
        self._split: int | None = None  # the index of the level ``above`` names
        self._now = np.zeros(std.size)  # this tick's undelayed (noisy) reading
        self._k = 0  # the control tick, ended by act()

    def tick(self, hierarchy: Any, signals: np.ndarray, own: np.ndarray) -> np.ndarray:
        """The hierarchy's tick on the true ``signals``: on what it sees of them, and with
        ``delay_above`` the levels from that one down on this tick's reading, what the
        levels above send them late (:meth:`hpct.control.hierarchy.Hierarchy.tick_split`)."""
        late = self.sense(signals)
        if self.above is None:
            return hierarchy.tick(late, own)
        if self._split is None:
            self._split = [lv.name for lv in hierarchy.levels].index(self.above)
        return hierarchy.tick_split(late, self._now, own, self._split, self._sent_down)

    def sense(self, signals: np.ndarray) -> np.ndarray:
        """What the hierarchy sees this tick of the true ``signals``."""
        x = signals if self.computed is None else self.computed.apply(signals)
        if self._std is not None:
            x = x + self._std * self._normal(signals.size)
        self._now = x
        return self._seen.at(self._k, x)

    def _sent_down(self, outputs: np.ndarray) -> np.ndarray:
        """With ``delay_above``: the upper levels' outputs as they reach that level."""
        return self._sent.at(self._k, outputs)

    def act(self, command: np.ndarray) -> np.ndarray:
        """What the plant applies this tick of the hierarchy's ``command``; ends the
        tick. With ``delay_above`` (once :meth:`tick` has run) the command as it is: the
        delay was upstream."""
        k, self._k = self._k, self._k + 1
        return command if self._split is not None else self._sent.at(k, command)

    def drawn(self) -> dict[str, Any]:
        """The run's draws (delays, and the computed error's)."""
        out: dict[str, Any] = {"sensing_delay": self.sensing_delay,
                               "actuation_delay": self.actuation_delay}
        if self.computed is not None:
            out.update(self.computed.drawn())
        return out
