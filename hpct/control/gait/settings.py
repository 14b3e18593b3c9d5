"""The gait sequencer's settings, grouped by purpose, keyword-only.

Each field is the gait option of the same name; :class:`hpct.config.gait.Gait` describes
every option (that description is the only one). Two fields are derived rather than
written: ``CycleSettings.travel_offsets`` (the pattern's orders by direction of travel,
see :func:`~hpct.control.gait.patterns.travel_orders`, for ``order: travel``) and
``RecoverySettings.regroup`` (``leg_loss: regroup``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

Orders = tuple[tuple[str, tuple[float, ...]], ...]  # (direction of travel, offsets), ...


@dataclass(frozen=True, kw_only=True)
class CycleSettings:
    """The stepping order and its timing."""

    offsets: tuple[float, ...]
    period: float
    duty: float
    min_support: int
    start: float = 0.0
    travel_offsets: Orders | None = None  # None: the order stays ``offsets``


@dataclass(frozen=True, kw_only=True)
class StepSettings:
    """Where a lifted foot is sent, the path it swings on, and how the swing ends."""

    step_height: float = 0.05
    reach: float = 0.1
    turn: str = "linear"
    swing: str = "arc"
    touchdown_after: float = 0.6
    descend_speed: float = 0.3
    timed_swing: bool = False
    landing: str = "stride"
    placement: float = 0.0


@dataclass(frozen=True, kw_only=True)
class FootingSettings:
    """What is done with a foot sensed off the ground when it should be down."""

    seek: bool = False
    seek_standing: bool = False
    reseat_after: float | None = None
    search_depth: float | None = None
    stance_inward: float | None = None


@dataclass(frozen=True, kw_only=True)
class BodySettings:
    """The body's shift over the support polygon before a lift."""

    shift: float = 0.0
    shift_lead: float = 0.1


@dataclass(frozen=True, kw_only=True)
class RecoverySettings:
    """Recovering from a kick, and stepping on after a leg is lost."""

    recover: bool = False
    regroup: bool = False
    rehome: float | None = None


_GROUPS = {"cycle": CycleSettings, "step": StepSettings, "footing": FootingSettings,
           "body": BodySettings, "recovery": RecoverySettings}


@dataclass(frozen=True, kw_only=True)
class GaitSettings:
    """Everything a :class:`~hpct.control.gait.sequencer.GaitSequencer` is built from."""

    cycle: CycleSettings
    step: StepSettings = field(default_factory=StepSettings)
    footing: FootingSettings = field(default_factory=FootingSettings)
    body: BodySettings = field(default_factory=BodySettings)
    recovery: RecoverySettings = field(default_factory=RecoverySettings)

    @staticmethod
    def options() -> list[str]:
        """The option names :meth:`of` takes, group by group."""
        return [f.name for kind in _GROUPS.values() for f in fields(kind)]

    @classmethod
    def of(cls, **options: Any) -> GaitSettings:
        """Settings from options by name (``period=0.8, shift=0.5, ...``), each put in
        the group that has it; an unknown name is a TypeError."""
        grouped: dict[str, dict[str, Any]] = {g: {} for g in _GROUPS}
        owner = {f.name: g for g, kind in _GROUPS.items() for f in fields(kind)}
        for name, value in options.items():
            if name not in owner:
                raise TypeError(f"no gait setting {name!r}")
            grouped[owner[name]][name] = value
        return cls(**{g: kind(**grouped[g]) for g, kind in _GROUPS.items()})

    def replace(self, **options: Any) -> GaitSettings:
        """These settings with some options (by name, as for :meth:`of`) changed."""
        flat = {f.name: getattr(getattr(self, g), f.name)
                for g, kind in _GROUPS.items() for f in fields(kind)}
        return GaitSettings.of(**{**flat, **options})
