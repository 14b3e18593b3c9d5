"""The gait level: a stepping sequencer that switches legs between support and stepping.

It sits above the body and foot controllers and is the phase source of the hierarchy. Its
modules, one concept each:

* :mod:`~hpct.control.gait.patterns`: the named patterns (phase offsets for N legs), a
  registry a user adds to (:func:`register`, or the ``hpct.gait_patterns`` entry points);
* :mod:`~hpct.control.gait.channels`: the level's controllers and what each perceives;
* :mod:`~hpct.control.gait.settings`: the sequencer's settings, grouped by purpose;
* :mod:`~hpct.control.gait.support`: support margins, regrouping, the body shift;
* :mod:`~hpct.control.gait.swing`: where a lifted foot lands and how it swings there;
* :mod:`~hpct.control.gait.sequencer`: the sequencer, its tick cut into named phases.

What each gait option does is written once, in :class:`hpct.config.gait.Gait`. The
sequencer is imported when first named, so that validating a config (which needs the
patterns, channels and settings) does not load it.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from hpct.control.gait.channels import (
    LEAD,
    LEAD_SIGNAL,
    SHIFT,
    SHIFT_SIGNALS,
    STEP_AXES,
    STRIDE,
    STRIDE_SIGNALS,
    channel_names,
    channel_perceptions,
)
from hpct.control.gait.patterns import (
    TRAVEL,
    GaitPattern,
    UnknownGaitPattern,
    back_to_front,
    mirrored,
    offsets,
    register,
    sideways,
    travel_orders,
    unregister,
)
from hpct.control.gait.settings import (
    BodySettings,
    CycleSettings,
    FootingSettings,
    GaitSettings,
    RecoverySettings,
    StepSettings,
)
from hpct.control.gait.support import (
    body_shift,
    default_min_support,
    regroup,
    shift_weights,
    support_margin,
    support_offsets,
)

if TYPE_CHECKING:
    from hpct.control.gait.sequencer import (
        DESCEND,
        SEEK,
        STANCE,
        SWING,
        TRAVEL_BAND,
        GaitSequencer,
    )

_LAZY = ("DESCEND", "SEEK", "STANCE", "SWING", "TRAVEL_BAND", "GaitSequencer")


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module("hpct.control.gait.sequencer"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "DESCEND", "LEAD", "LEAD_SIGNAL", "SEEK", "SHIFT", "SHIFT_SIGNALS", "STANCE", "STEP_AXES",
    "STRIDE", "STRIDE_SIGNALS", "SWING", "TRAVEL", "TRAVEL_BAND", "BodySettings",
    "CycleSettings", "FootingSettings", "GaitPattern", "GaitSequencer", "GaitSettings",
    "RecoverySettings", "StepSettings", "UnknownGaitPattern", "back_to_front", "body_shift",
    "channel_names", "channel_perceptions", "default_min_support", "mirrored", "offsets",
    "register", "regroup", "shift_weights", "sideways", "support_margin", "support_offsets",
    "travel_orders", "unregister",
]
