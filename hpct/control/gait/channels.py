"""The gait level's channels: its controllers' names and the signal each perceives.

In output order: the stride (``stride_vx``, ``stride_vy``, ``stride_yaw_rate``, perceiving
the ground velocities; each reference passed through once stepping has begun, zero
before it: the body is held still over its feet), then per leg ``leg<i>_step_x|y|z``
(the foot position, body frame, its foot controllers are sent to while it steps) and
``leg<i>_stance`` (1 while it supports the body: the output that switches the linkage two
levels down), then ``heading_lead`` (``turn: rotate``), ``surge_shift`` and ``sway_shift``
(``shift`` or ``rehome``) and per leg ``leg<i>_attached`` (``leg_loss: regroup``).
"""

from __future__ import annotations

STRIDE = ("stride_vx", "stride_vy", "stride_yaw_rate")
STRIDE_SIGNALS = ("body.ground_vx", "body.ground_vy", "body.ground_yaw_rate")
STEP_AXES = ("x", "y", "z")
SHIFT = ("surge_shift", "sway_shift")
SHIFT_SIGNALS = ("body.surge", "body.sway")


LEAD, LEAD_SIGNAL = "heading_lead", "body.yaw"


def channel_names(legs: int, lead: bool = False, shift: bool = False,
                  attached: bool = False) -> list[str]:
    """Names of the gait level's controllers, in output order (then ``heading_lead``,
    with ``turn="rotate"``, then ``surge_shift`` and ``sway_shift``, with ``shift``, then
    ``leg<i>_attached`` per leg, with ``regroup``)."""
    out = list(STRIDE)
    for i in range(legs):
        out += [f"leg{i}_step_{a}" for a in STEP_AXES] + [f"leg{i}_stance"]
    return (out + [LEAD] * lead + list(SHIFT) * shift
            + ([f"leg{i}_attached" for i in range(legs)] if attached else []))


def channel_perceptions(legs: int, lead: bool = False, shift: bool = False,
                        attached: bool = False) -> list[str]:
    """The signal each channel perceives, in the same order."""
    out = list(STRIDE_SIGNALS)
    for i in range(legs):
        out += [f"leg{i}.foot.{a}" for a in STEP_AXES] + [f"leg{i}.contact"]
    return (out + [LEAD_SIGNAL] * lead + list(SHIFT_SIGNALS) * shift
            + ([f"leg{i}.attached" for i in range(legs)] if attached else []))

