"""The ``gait:`` block of a level, and the sequencer settings it resolves to.

Each field's description here is the one description of that gait option (the sequencer's
settings, :mod:`hpct.control.gait.settings`, carry the same names and no text of their
own).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from hpct.config.base import Strict
from hpct.control.gait import patterns
from hpct.control.gait.settings import GaitSettings

# the options the issue-26 design made unnecessary: kept for configs written before it
_OLD = "no shipped config sets it (the walking hierarchy before issue 26 did)"


class Gait(Strict):
    """A stepping sequencer level (see :mod:`hpct.control.gait`): its controllers are
    generated (stride_vx, stride_vy, stride_yaw_rate, and per leg leg<i>_step_x|y|z and
    leg<i>_stance), and its stance outputs switch each leg between the body rows and the
    foot rows of the linkage two levels down."""

    pattern: str | None = Field(
        None, description="a named gait (built in: "
        + "; ".join(f"{name}, {p.summary}" for name, p in patterns.BUILTIN.items())
        + "; or one registered with hpct.control.gait.register or an hpct.gait_patterns "
        "entry point); or give `offsets`",
    )
    offsets: list[float] | None = Field(
        None, description="phase offset of each leg (leg 2k left, 2k+1 right of pair k, "
        "pair 0 at the front), fractions of a cycle in [0, 1): a leg is due to step while "
        "(phase - offset) mod 1 is below 1 - duty",
    )
    period: float = Field(gt=0, description="step cycle, s (the central phase advances "
                          "at 1 / period)")
    duty: float = Field(gt=0, lt=1, description="fraction of the cycle a leg supports")
    step_height: float = Field(0.05, ge=0, description="height of the swing arc, m")
    min_support: int | None = Field(
        None, ge=0, description="other legs that must bear load (in stance since a sensed "
        "touchdown, and in contact now) before a due leg lifts; until then the central "
        "phase waits (default: 3, or all but the largest group that steps together when "
        "fewer)",
    )
    start: float = Field(2.0, ge=0, description="time stepping begins, s (the feet's "
                         "positions then are their homes; the default leaves the robot 2 s "
                         "to stand up)")
    touchdown_after: float = Field(
        0.6, ge=0, le=1, description="fraction of the swing after which a sensed contact "
        "ends it early",
    )
    descend_speed: float = Field(
        0.3, gt=0, description="a foot not down when its swing time is over keeps "
        "descending at this speed, m/s, while the central phase waits for it",
    )
    reach: float = Field(
        0.15, gt=0, description="a foot is sent at most this far from its home position, m "
        "(the landing and the placement loop's correction together; 0.15 m leaves the "
        "placement loop room beyond the stance's travel on the built-in legs)",
    )
    turn: Literal["linear", "rotate"] = Field(
        "linear", description="where turned feet are sent: `linear`, each foot along its "
        "home point's ground velocity; `rotate`, the homes rotated about the footprint "
        "centre (the instantaneous centre of rotation when also moving) by half the "
        "stride's rotation, all scaled together within reach, swung round it, with an extra "
        "channel heading_lead (perceiving body.yaw) that holds the body the other half "
        "ahead of its footprint; `rotate`: " + _OLD,
    )
    swing: Literal["arc", "clear", "arrive"] = Field(
        "arrive", description="swing path: `arc` (a sine arc step_height over the straight "
        "line from lift-off to landing), `clear` (up to step_height above the higher of "
        "lift-off and landing before moving forward, down only over the landing point: "
        "clears a riser) or `arrive` (up to step_height above the higher of the two, the "
        "travel over the ground done by three quarters of the swing, then down past the "
        "landing point; a foot not down when its swing time is over descends on without "
        "holding the cycle; the swing runs on its own clock, clears step_height over the "
        "highest support foot as well (a riser the feet ahead stand on), and up to "
        "step_height higher on ground the feet have felt to be uneven (steps landing over "
        "2 cm off the plane of the other feet; in proportion to the step's length up to "
        "reach); a support foot "
        "sensed off the ground for 20 ms reaches down for it, also while standing: the "
        "default, every shipped walking config's)",
    )
    landing: Literal["stride", "neutral"] = Field(
        "neutral", description="where a lifted foot lands: `stride`, its home plus half a "
        "stride of its home point's ground velocity over the whole period (stride x "
        "period / 2); `neutral`, the neutral point, home plus half the stance's travel "
        "(stride x duty x period / 2), about which the stance sweeps the foot evenly",
    )
    placement: float = Field(
        2.0, ge=0, description="gain (1/s) of the foot-placement loop: it perceives the "
        "mean offset of the support feet from their homes (reference 0) and integrates it "
        "into where the feet land, so that a body drifting ahead of (or beside) its "
        "footprint is caught by the next steps (Raibert's placement; 0: off, which " + _OLD + ")",
    )
    seek: bool = Field(
        False, description="a supporting foot sensed off the ground reaches down for it "
        "(at descend_speed) instead of hanging; it counts as stepping meanwhile (the arrive "
        "swing does this itself, after 20 ms; " + _OLD + ")",
    )
    shift: float = Field(
        0.0, ge=0, le=1, description="before a leg lifts, send the body this fraction of "
        "the way to the centroid of the other legs' feet (over the footprint once the "
        "swings under way are over), blended over the legs by a window around each swing "
        "(adds the channels surge_shift and sway_shift, which set the body surge and sway "
        "references; 0: off; no shipped config sets it)",
    )
    reseat_after: float | None = Field(
        None, gt=0, description="a support foot sensed off the ground this long (s) is "
        "lowered again by its foot controllers until it touches down; the cycle does not "
        "wait for it (none: never; no shipped config sets it: the arrive swing reaches "
        "down itself)",
    )
    shift_lead: float = Field(
        0.1, ge=0, le=0.5, description="fraction of a cycle over which the body shift "
        "rises before a lift (and falls after the swing)",
    )
    recover: bool = Field(
        False, description="legs that share a phase offset lift together or not at all, "
        "and while the cycle waits for support, feet that lost the ground are lowered "
        "(set by hexapod_walk_leg_loss, whose regrouped legs lift in groups)",
    )
    leg_loss: Literal["none", "regroup"] = Field(
        "none", description="regroup: perceive leg<i>.attached (adds a channel "
        "leg<i>_attached per leg) and, when a leg is lost, step the legs that remain in "
        "the fewest groups that keep the footprint's centroid inside the support polygon, "
        "each with the original swing time (none stable: the legs stand; set by "
        "hexapod_walk_leg_loss)",
    )
    timed_swing: bool = Field(
        False, description="a swing lasts its swing time from lift-off, on its own clock, "
        "instead of following the central phase (which holds while a leg waits for "
        "support; the arrive swing always does; " + _OLD + ")",
    )
    seek_standing: bool = Field(
        False, description="before walking begins, a foot sensed off the ground (for "
        "reseat_after, if set) reaches straight down for it at descend_speed, so the robot "
        "stands on every foot when the first leg lifts (the arrive swing does this itself; "
        + _OLD + ")",
    )
    search_depth: float | None = Field(
        None, gt=0, le=1.0, description="a descending or seeking foot that stays this far "
        "(m) above where it is sent down (it can go no further) without sensing the ground "
        "is stepped again, to its home (none: it keeps reaching down, and the cycle may "
        "wait for it; " + _OLD + ")",
    )
    stance_inward: float | None = Field(
        None, gt=0, le=1.0, description="a support foot drawn in toward the body's centre "
        "line (under its hip) is stepped again, to where a lift now would land, once that "
        "landing lies this far (m) further out from the centre line than the foot and "
        "more than min_support feet support the body; one foot at a time (none: it stays "
        "until its step falls due; " + _OLD + ")",
    )
    rehome: float | None = Field(
        None, ge=0, le=1, description="with leg_loss regroup: once regrouped, move the "
        "remaining legs' homes this fraction of the way to centring them under the body, "
        "and hold the body over the new homes' centre, the rest of the way from the "
        "centroid of the remaining feet to where it stood on all its legs (adds the "
        "channels surge_shift and sway_shift, which set the body surge and sway "
        "references); none: homes unchanged, the body over the centroid; set by "
        "hexapod_walk_leg_loss",
    )
    order: Literal["travel", "fixed"] = Field(
        "travel", description="for the back-to-front gaits (wave, crawl, ripple): `travel` "
        "steps from the trailing legs to the leading ones whichever way the stride goes "
        "(the order of the direction nearest the stride, averaged over about a cycle: "
        "mirrored front to back walking backwards; the wave and crawl step each pair "
        "across the body walking sideways); `fixed` keeps the forward order",
    )

    @field_validator("pattern")
    @classmethod
    def _known(cls, name: str | None) -> str | None:
        if name is not None:
            try:
                patterns.get(name)
            except patterns.UnknownGaitPattern as exc:
                raise ValueError(str(exc)) from None
        return name

    @model_validator(mode="after")
    def _one_source(self) -> Gait:
        if (self.pattern is None) == (self.offsets is None):
            raise ValueError("a gait needs exactly one of `pattern` or `offsets`")
        if self.rehome is not None and self.leg_loss != "regroup":
            raise ValueError("rehome moves the homes after a regroup: it needs "
                             "leg_loss: regroup")
        for o in self.offsets or []:
            if not 0.0 <= o < 1.0:
                raise ValueError(f"phase offsets are fractions of a cycle in [0, 1), got {o}")
        return self


# options the model and the settings share by name (the rest are resolved below)
_SHARED = [name for name in GaitSettings.options()
           if name in Gait.model_fields and name not in ("offsets", "min_support")]


def settings(gait: Gait, offsets: list[float], min_support: int, legs: int) -> GaitSettings:
    """The sequencer's settings for ``gait`` on ``legs`` legs, its offsets and min_support
    resolved (the pattern's travel orders, with ``order: travel``)."""
    orders = patterns.travel_orders(gait.pattern, legs, gait.duty) \
        if gait.pattern is not None and gait.order == "travel" else {}
    return GaitSettings.of(
        **{name: getattr(gait, name) for name in _SHARED},
        offsets=tuple(offsets), min_support=min_support,
        travel_offsets=tuple(orders.items()) or None,
        regroup=gait.leg_loss == "regroup")
