"""The gait level: a stepping sequencer that switches legs between support and stepping.

It sits above the body and foot controllers and is the phase source of the hierarchy. Its
channels, one output each:

* ``stride_vx``, ``stride_vy``, ``stride_yaw_rate``: the stride the commands above ask
  for (m/s, m/s, rad/s of ground speed); each channel's reference is passed through;
* per leg ``leg<i>_step_x|y|z``: the foot position (body frame) the leg's foot
  controllers are sent to while it steps;
* per leg ``leg<i>_stance``: 1 while the leg supports the body, 0 while it steps. These
  outputs rewrite the linkage two levels down (body rows times stance, foot rows times
  1 - stance): that is how the gait acts, by means of the levels below, never past them.

A central phase advances at 1/period; leg i is due to step while its phase
``(phase - offset_i) mod 1`` is below ``1 - duty``. A due leg lifts only when at least
``min_support`` of the other legs support the body and bear load (in stance since a
sensed touchdown, and sensed in contact now); until then the central phase waits.

A lifted foot is swung from where it left the ground to its home position (where it stood
when walking began) plus half a stride, ``stride * period / 2`` in the direction of the
commanded ground velocity of that foot (translation plus yaw rate about the body centre),
at most ``reach`` from home, on an arc ``step_height`` high. With ``turn="rotate"`` the
landing points are instead the homes turned about the footprint centre (the centroid of
the homes) by half the stride's rotation, ``yaw_rate * period / 4``, plus the translation
as above, all scaled down together so that no foot is sent further than ``reach`` from
its home (the footprint keeps its shape); an extra channel ``heading_lead`` (perceiving
``body.yaw``, so that a ``matching`` linkage adds it to the body yaw controller's
reference) holds the body the other half ahead of its footprint, so that the stance feet
sweep symmetrically about their homes. A lifted foot is then swung round the footprint
centre (its angle and radius about it eased from lift to landing), not along the chord.

The swing ends at sensed touchdown: a foot that touches down after ``touchdown_after`` of
its swing is put down early; a foot that has not touched down when its swing time is over
keeps descending at ``descend_speed`` while the central phase waits for it. The swing
follows the central phase, so it pauses while the phase waits; with ``timed_swing`` it runs
on its own clock, one swing time from lift-off (a leg waiting for support then no longer
holds others mid-air, which at speed can deadlock: the lifted feet wait for the phase, the
phase for support).

The named back-to-front gaits (``wave``, ``crawl``, ``ripple``) follow the direction of
travel (``travel_offsets``, see :func:`travel_orders`): walking backwards their order is
mirrored front to back, and the wave and crawl walking sideways step each pair of legs
across the body from its trailing leg to its leading one, so the steps always run from the
trailing legs to the leading ones. The order is that of the direction nearest the stride
(vx, vy, averaged over about a cycle); at a switch, a leg whose window in the new order
is already under way waits for its next one, and swings under way go on.

Two more terrain options, both off by default: ``seek_standing`` lets a foot sensed off
the ground before walking begins (for ``reseat_after``, if set) reach straight down for
it, so that the robot stands on every foot when the first leg lifts; ``search_depth``
steps a descending or seeking foot again, to its home, once it stays that far above
where it is sent (it can go no further and has found no ground), instead of holding the
cycle for it. ``stance_inward`` (off by default) steps a support foot again, out to where
a lift now would land, once that landing lies that far further from the body's centre
line than the foot (a foot drawn in under its hip, its shoulder at its limit, anchors
the body against a turn) and more than ``min_support`` feet support the body.

Options for terrain (both off by default): ``swing: clear`` sends the foot up to
``step_height`` above the higher of lift-off and landing before it moves forward and down
only over the landing point, so it clears a riser anywhere in the step; ``seek`` sends a
supporting foot that is sensed off the ground (over a hollow, or left hanging as the body
tilts) straight down from where it is at ``descend_speed`` until it senses the ground; it
counts as stepping meanwhile (foot rows, no support for another leg's lift).

With ``shift`` set, two more channels, ``surge_shift`` and ``sway_shift`` (perceiving
``body.surge`` and ``body.sway``), move the body over the support polygon before a leg
lifts: their outputs set the references of the body's surge and sway controllers below
(the ``matching`` pattern). For each leg, its support offset is the centroid of the other
legs' feet relative to the centroid of all of them, over the footprint the feet will
have once the swings under way are over (support feet where they are perceived,
stepping feet where they are sent); the body is sent ``shift`` of the way there, blended
over the legs by a window that rises over ``shift_lead`` of a cycle before the leg's
lift, holds through its swing and falls over ``shift_lead`` after it (a weighted mean
when windows overlap). Legs that swing back to back share a side of the footprint, and
the blend moves the body across only between them.

With ``reseat_after`` set, a support foot sensed off the ground that long (a foot the
body has rocked off) is handed back to its foot controllers and lowered from where it is
until it is sensed down again; the cycle does not wait for it, and it may lift from
there when its step falls due.

Perceptions, in channel order: the three ground velocities, then per leg foot x, y, z and
contact (then body.yaw for the lead with ``turn="rotate"``, then body surge and sway with
``shift``; unused). Plain numpy; no backend is imported.

Recovering (``recover``, and always once regrouped): the legs that share a phase offset
lift together or not at all (a group half lifted while the rest waits for support would
hold the cycle with feet in the air), and while the cycle waits for support, a supporting
foot that has lost the ground (a kick can leave one hanging) is lowered again at
``descend_speed`` until it is sensed down.

Losing a leg (``regroup``): the gait then also perceives ``leg<i>.attached`` (one more
channel per leg, ``leg<i>_attached``, after the others; its output passes the perception
on). A detached leg is no longer stepped, waited for or counted as support. Once no
remaining leg is stepping, the remaining legs are regrouped (:func:`regroup`): the fewest
groups, stepping one after another, such that the feet left down while any group steps
hold the centroid of the remaining footprint inside their support polygon; each group keeps
the swing time of the original gait, so the cycle lengthens to ``groups * swing time``.
When no grouping leaves a stable support the remaining legs stand.

Rehoming (``rehome``, a fraction f, with ``regroup``): the body's surge and sway are
measured from the centroid of the remaining feet, which lies off the body's centre (for
the hexapod without its front left leg, 5-6 cm back and to the right), so a body held over
it stands off the homes the steps aim at, and every step pulls the footprint that way.
Once regrouped, the homes of the remaining legs are moved by -f times their centroid's
offset c, and the channels ``surge_shift`` and ``sway_shift`` (as with ``shift``) hold the
body over the homes' new centre, -(1 - f) c from the centroid of the feet: between the
centroid (the widest support margins, f = 1, where the feet on the side with more legs
are drawn in toward their hips and the shoulders' yaw range leaves a short step) and
where the body stood on all its legs (f = 0, over an edge of some group's support).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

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


def offsets(pattern: str, legs: int, duty: float = 0.75) -> list[float]:
    """Phase offsets of a named gait for ``legs`` legs (leg 2k left, 2k+1 right of pair
    k, pair 0 at the front). ``wave``: one leg at a time, back to front, left side then
    right; ``ripple``: a back-to-front wave on each side, the sides half a cycle apart;
    ``tripod`` (``trot`` on four legs): alternate legs in two groups half a cycle apart;
    ``crawl``: the wave's order, but the steps on a side follow each other back to back
    (``1 - duty`` apart), the other side half a cycle later, so that the body has the
    rest of each half cycle on all feet to move across."""
    pairs = legs // 2
    out = [0.0] * legs
    for k in range(pairs):
        back = pairs - 1 - k  # 0 for the rear pair
        if pattern == "wave":
            out[2 * k], out[2 * k + 1] = back / legs, 0.5 + back / legs
        elif pattern == "crawl":
            lag = round(back * (1.0 - duty), 12)  # 0.15, not 0.15000000000000002
            out[2 * k], out[2 * k + 1] = lag % 1.0, round(0.5 + lag, 12) % 1.0
        elif pattern == "ripple":
            out[2 * k], out[2 * k + 1] = back / pairs, (back / pairs + 0.5) % 1.0
        elif pattern in ("tripod", "trot"):
            out[2 * k], out[2 * k + 1] = (0.0, 0.5) if k % 2 == 0 else (0.5, 0.0)
        else:
            raise ValueError(f"unknown gait {pattern!r}")
    return out


TRAVEL_ORDERED = ("wave", "crawl", "ripple")  # named gaits whose order runs back to front
# the directions of travel a gait may have an order for, as unit vectors in the body frame
TRAVEL = {"forward": (1.0, 0.0), "backward": (-1.0, 0.0), "left": (0.0, 1.0),
          "right": (0.0, -1.0)}


def mirrored(phase_offsets: Sequence[float]) -> list[float]:
    """The same offsets with the pairs of legs taken front to back (pair k's legs get the
    offsets of pair ``pairs - 1 - k``): a back-to-front wave becomes a front-to-back one."""
    legs = len(phase_offsets)
    pairs = legs // 2
    return [float(phase_offsets[2 * (pairs - 1 - i // 2) + i % 2]) for i in range(legs)]


def sideways(pattern: str, legs: int, duty: float, left: bool) -> list[float]:
    """Offsets of a ``wave`` or ``crawl`` turned a quarter turn, for walking sideways: the
    pairs step one after another, front to back (``1 / pairs`` of a cycle apart), each
    from its trailing leg (the right one, walking left) to its leading one, ``1 - duty``
    apart for the crawl and ``1 / legs`` for the wave."""
    pairs = legs // 2
    lag = round(1.0 - duty, 12) if pattern == "crawl" else 1.0 / legs
    out = [0.0] * legs
    for k in range(pairs):
        trailing, leading = (2 * k + 1, 2 * k) if left else (2 * k, 2 * k + 1)
        out[trailing] = round(k / pairs, 12) % 1.0
        out[leading] = round(k / pairs + lag, 12) % 1.0
    return out


def travel_orders(pattern: str, legs: int, duty: float) -> dict[str, tuple[float, ...]]:
    """The orders of a back-to-front named gait by direction of travel (:data:`TRAVEL`):
    its own forwards, mirrored backwards; the wave and crawl also sideways."""
    forward = offsets(pattern, legs, duty)
    out = {"forward": tuple(forward), "backward": tuple(mirrored(forward))}
    if pattern in ("wave", "crawl"):
        out["left"] = tuple(sideways(pattern, legs, duty, left=True))
        out["right"] = tuple(sideways(pattern, legs, duty, left=False))
    return out


def default_min_support(phase_offsets: Sequence[float]) -> int:
    """Other legs that must bear load for one to lift: three (a support triangle), or all
    but the largest group stepping together when that is fewer (a trot's diagonal)."""
    groups: dict[float, int] = {}
    for o in phase_offsets:
        key = round(o % 1.0, 9)
        groups[key] = groups.get(key, 0) + 1
    return min(3, len(phase_offsets) - max(groups.values()))


def support_margin(points: np.ndarray, target: np.ndarray) -> float:
    """Signed distance (m) from ``target`` to the edge of the convex hull of ``points``
    (x, y rows): positive inside, negative outside; -inf for fewer than three points."""
    if len(points) < 3:
        return -math.inf
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))

    def cross(o: tuple, a: tuple, b: tuple) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    hull: list[tuple] = []  # Andrew's monotone chain, counter-clockwise
    for seq in (pts, pts[::-1]):
        part: list[tuple] = []
        for p in seq:
            while len(part) >= 2 and cross(part[-2], part[-1], p) <= 0:
                part.pop()
            part.append(p)
        hull += part[:-1]
    if len(hull) < 3:
        return -math.inf
    margin = math.inf
    for a, b in zip(hull, hull[1:] + hull[:1], strict=True):
        edge = math.hypot(b[0] - a[0], b[1] - a[1])
        margin = min(margin, cross(a, b, (float(target[0]), float(target[1]))) / edge)
    return margin


def _partitions(items: list[int], k: int) -> list[list[list[int]]]:
    """Every partition of ``items`` into exactly ``k`` non-empty groups."""
    out: list[list[list[int]]] = []

    def grow(i: int, groups: list[list[int]]) -> None:
        if len(groups) + len(items) - i < k:
            return
        if i == len(items):
            out.append([list(g) for g in groups])
            return
        for g in groups:
            g.append(items[i])
            grow(i + 1, groups)
            g.pop()
        if len(groups) < k:
            groups.append([items[i]])
            grow(i + 1, groups)
            groups.pop()

    grow(0, [])
    return out


def regroup(home: np.ndarray, legs: Sequence[int], min_support: int = 3,
            max_groups: int = 6) -> list[list[int]] | None:
    """The stepping groups for the legs that remain: the fewest groups such that while
    any one steps, at least ``min_support`` others stay down and hold the centroid of all
    ``legs``' home positions (x, y of ``home``) inside their support polygon; of those,
    the grouping with the largest least margin. Groups are ordered back to front (by the
    mean x of their feet). None when no grouping of at most ``max_groups`` is stable."""
    legs = [int(i) for i in legs]
    xy = np.asarray(home, dtype=float)[:, :2]
    centre = xy[legs].mean(axis=0)
    for k in range(2, min(max_groups, len(legs)) + 1):
        best: tuple[float, list[list[int]]] | None = None
        for groups in _partitions(legs, k):
            if any(len(legs) - len(g) < max(3, min_support) for g in groups):
                continue
            margin = min(support_margin(xy[[i for i in legs if i not in g]], centre)
                         for g in groups)
            if margin > 0.0 and (best is None or margin > best[0] + 1e-12):
                best = (margin, groups)
        if best is not None:
            return sorted(best[1], key=lambda g: float(xy[g, 0].mean()))
    return None


@dataclass(frozen=True)
class GaitSettings:
    offsets: tuple[float, ...]
    period: float
    duty: float
    step_height: float
    min_support: int
    start: float = 0.0
    touchdown_after: float = 0.6
    descend_speed: float = 0.3
    reach: float = 0.1
    turn: str = "linear"  # "rotate": turned feet are rotations about the footprint centre
    swing: str = "arc"  # arc | clear (see GaitSequencer._clear)
    seek: bool = False  # a support foot that loses contact reaches down for the ground
    shift: float = 0.0  # fraction of the way to the other legs' centroid; 0: no channels
    shift_lead: float = 0.1  # cycles over which the shift rises before a lift
    reseat_after: float | None = None  # s off the ground before a support foot is lowered
    regroup: bool = False  # perceive leg<i>.attached and regroup the legs that remain
    recover: bool = False  # lift groups whole; re-lower lost feet while waiting
    timed_swing: bool = False  # a swing runs on its own clock from lift-off
    seek_standing: bool = False  # before walking, feet off the ground reach down for it
    search_depth: float | None = None  # m: a foot this far down without ground steps again
    # orders by direction of travel (a TRAVEL key each; see travel_orders); none: fixed
    travel_offsets: tuple[tuple[str, tuple[float, ...]], ...] | None = None
    rehome: float | None = None  # after a regroup: homes moved this far under the body
    stance_inward: float | None = None  # m: a support foot drawn in this far steps again


def _smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def shift_weights(local: np.ndarray, swing_part: float, lead: float) -> np.ndarray:
    """Each leg's share of the body shift at its phase ``local`` in [0, 1): 1 through its
    swing [0, swing_part), rising smoothly over ``lead`` before it and falling over
    ``lead`` after it, 0 otherwise."""
    if lead <= 0.0:
        return (local < swing_part).astype(float)
    rise = _smoothstep((local - (1.0 - lead)) / lead)
    fall = 1.0 - _smoothstep((local - swing_part) / lead)
    return np.where(local < swing_part, 1.0, np.maximum(rise, fall))


def support_offsets(feet: np.ndarray) -> np.ndarray:
    """(legs, 2): per leg, the centroid of the other legs' feet minus that of all feet."""
    xy = np.asarray(feet, dtype=float)[:, :2]
    n = xy.shape[0]
    total = xy.sum(axis=0)
    return (total[None, :] - xy) / (n - 1) - total[None, :] / n


def body_shift(local: np.ndarray, offsets_xy: np.ndarray, settings: GaitSettings
               ) -> np.ndarray:
    """(surge, sway) the body is sent to at these leg phases: ``shift`` times the
    window-weighted mean of the legs' support offsets."""
    w = shift_weights(local, 1.0 - settings.duty, settings.shift_lead)
    total = float(w.sum())
    return settings.shift * (w @ offsets_xy) / max(1.0, total)


STANCE, SWING, DESCEND, SEEK = 0, 1, 2, 3
TRAVEL_BAND = 0.03  # m/s of stride: the hysteresis of a switch of travel order
# the "clear" swing: the foot rises over the first CLEAR_RISE of the swing, descends over
# the last CLEAR_RISE, and moves over the ground between CLEAR_MOVE and 1 - CLEAR_MOVE
CLEAR_RISE, CLEAR_MOVE = 0.3, 0.2


class GaitSequencer:
    """Stateful stepping sequencer with the controller bank's ``update(r, y)`` interface."""

    def __init__(self, settings: GaitSettings, dt: float) -> None:
        self.settings = settings
        self.dt = dt
        self.legs = len(settings.offsets)
        self._lead = settings.turn == "rotate"
        self._shift = bool(settings.shift) or settings.rehome is not None  # surge, sway
        self._extra = int(self._lead) + (len(SHIFT) if self._shift else 0)
        travel = dict(settings.travel_offsets or ())
        self._travel_names = list(travel)  # directions with an order, their unit vectors
        self._travel_dirs = np.array([TRAVEL[d] for d in travel]).reshape(-1, 2)
        self._travel_orders = [np.asarray(o, dtype=float) for o in travel.values()]
        self.reset()

    @property
    def size(self) -> int:
        return 3 + 4 * self.legs + self._extra + (self.legs if self.settings.regroup else 0)

    def reset(self) -> None:
        n = self.legs
        self.time = 0.0
        self.phase = 0.0
        self.state = np.full(n, STANCE)
        self.home: np.ndarray | None = None
        self.lift = np.zeros((n, 3))
        self.land = np.zeros((n, 3))
        self.progress = np.zeros(n)
        self.lifted = np.zeros(n, dtype=bool)  # the foot has left the ground this swing
        self.done = np.zeros(n, dtype=bool)  # stepped in this cycle's window
        self.depth = np.zeros(n)
        self.waiting = False
        self.touchdowns = 0
        self.unloaded = np.zeros(n)  # s a support foot has been sensed off the ground
        self.reseats = 0
        self.searches = 0  # feet stepped again after finding no ground (search_depth)
        self.outward = 0  # support feet stepped out again (stance_inward)
        self.reseating = np.zeros(n, dtype=bool)  # lowered again, not late: no waiting
        s = self.settings
        self._offsets = np.asarray(s.offsets, dtype=float)
        self.travel = "forward"  # the direction whose order is stepped (_follow_travel)
        self.mean_stride = np.zeros(2)  # (vx, vy) stride low-passed over about a cycle
        self.period, self.duty, self.min_support = s.period, s.duty, s.min_support
        self.present = np.ones(n, dtype=bool)
        self.regroup_pending = False
        self.groups: list[list[int]] | None = None  # after a regroup; None: stand still
        self.hold = np.zeros(2)  # (surge, sway) the body is held at (rehome)

    def update(self, r: np.ndarray, y: np.ndarray) -> np.ndarray:
        s, n = self.settings, self.legs
        stride = r[:3]
        legs = y[3:3 + 4 * n].reshape(n, 4)
        feet, contact = legs[:, :3], legs[:, 3] > 0.5
        out = np.empty(self.size)
        out[:3] = stride
        per_leg = out[3:3 + 4 * n].reshape(n, 4)
        out[3 + 4 * n:] = 0.0  # no heading lead or body shift until walking begins
        per_leg[:, :3] = feet
        if s.regroup:
            at = 3 + 4 * n + self._extra
            out[at:] = y[at:]
            self._sense_attached(y[at:] > 0.5)
        walking = self.time >= s.start - 1e-12
        if s.travel_offsets is not None:
            self.mean_stride += (stride[:2] - self.mean_stride) * min(1.0, self.dt / self.period)
        self.time += self.dt
        if not walking:
            if s.seek_standing:
                self._seek_standing(feet, contact)
            per_leg[:, 3] = self.state == STANCE
            seeking = self.state == SEEK
            per_leg[seeking, :3] = self.land[seeking] - self.depth[seeking, None] * (0, 0, 1)
            return out
        if self.home is None:
            self.home = feet.copy()
        if self.regroup_pending and bool((self.state[self.present] == STANCE).all()):
            self._regroup()  # once no remaining leg is stepping
        if s.travel_offsets is not None:
            self._follow_travel(stride)
        if not ((self.state == DESCEND) & ~self.reseating).any() and not self.waiting:
            self.phase += self.dt / self.period
        swing_part = 1.0 - self.duty
        local = (self.phase - self._offsets) % 1.0
        due = local < swing_part
        if self.regroup_pending or (s.regroup and self.groups is None
                                    and not self.present.all()):
            due &= self.state != STANCE  # no new lifts until regrouped (or ever)
        due &= self.present
        self.done &= due  # a new window opens once the old one has passed
        self.waiting = False
        together = s.recover or self.groups is not None
        for i in range(n):
            if s.seek and self.state[i] == STANCE and not contact[i]:
                self.state[i] = SEEK  # a support foot off the ground reaches down for it
                self.land[i] = feet[i]
                self.depth[i] = 0.0
            elif self.state[i] == SEEK and contact[i]:
                self.state[i] = STANCE
            if (self.state[i] in (STANCE, SEEK) or self.reseating[i]) and due[i] \
                    and not self.done[i]:
                # recovering (or regrouped), legs that share an offset lift together or
                # not at all: a group half lifted can hold the cycle with feet in the air
                mates = [i] if not together else [
                    int(j) for j in np.flatnonzero(np.abs(self._offsets - self._offsets[i])
                                                   < 1e-9)
                    if self.state[j] == STANCE and due[j] and not self.done[j]
                    and self.present[j]]
                others = (self.state == STANCE) & contact & self.present
                others[mates] = False
                if int(np.count_nonzero(others)) >= self.min_support:
                    for j in mates:
                        self._lift(j, feet[j], stride)
                else:
                    self.waiting = True  # the cycle holds until the leg can lift
                    if together:
                        self._relower(feet, contact, mates)
            if self.state[i] == SWING:
                if s.timed_swing:  # its own clock: a held cycle does not hold it mid-air
                    self.progress[i] = min(1.0, self.progress[i]
                                           + self.dt / (swing_part * s.period))
                else:
                    self.progress[i] = min(1.0, local[i] / swing_part) if due[i] else 1.0
                self.lifted[i] |= not contact[i]
                early = contact[i] and self.lifted[i] and self.progress[i] > s.touchdown_after
                if early:
                    self._touch(i)
                elif self.progress[i] >= 1.0:
                    self.state[i] = DESCEND
                    self.depth[i] = 0.0
            if self.state[i] == DESCEND:
                if contact[i]:
                    self._touch(i)
                else:
                    self.depth[i] += s.descend_speed * self.dt
            elif self.state[i] == SEEK:
                self.depth[i] += s.descend_speed * self.dt
            if s.search_depth is not None and self.state[i] in (DESCEND, SEEK) \
                    and feet[i][2] - (self.land[i][2] - self.depth[i]) > s.search_depth:
                self._search(i, feet[i])
        if s.reseat_after is not None:
            self._reseat(feet, contact)
        if s.stance_inward is not None:
            self._step_out(feet, contact, stride)
        for i in range(n):
            if self.state[i] == SWING:
                per_leg[i, :3] = self._arc(i)
            elif self.state[i] in (DESCEND, SEEK):
                per_leg[i, :3] = self.land[i] - (0.0, 0.0, self.depth[i])
        per_leg[:, 3] = self.state == STANCE
        if self._lead:
            out[3 + 4 * n] = self.lead(stride)
        if self._shift:
            at = 3 + 4 * n + self._lead
            out[at:at + len(SHIFT)] = self.hold
        if s.shift:
            # the footprint once the swings under way are over: stance feet where they are,
            # stepping feet where they are sent
            footprint = np.where((self.state == STANCE)[:, None], feet, self.land)
            out[at:at + len(SHIFT)] += body_shift((self.phase - self._offsets) % 1.0,
                                                  support_offsets(footprint), s)
        return out

    def _follow_travel(self, stride: np.ndarray) -> None:
        """Step from the trailing legs to the leading ones: take the order of the direction
        of travel nearest the stride (vx, vy; low-passed over a cycle, so that the body's
        shifts within a cycle do not count) once it goes that way faster than
        TRAVEL_BAND, and faster by TRAVEL_BAND than along the current direction (stepping
        in place, the order stays). Swings under way go on; a leg whose window in the new
        order is already under way waits for its next one."""
        along = self._travel_dirs @ self.mean_stride
        best = int(np.argmax(along))
        now = along[self._travel_names.index(self.travel)]
        if along[best] <= TRAVEL_BAND or along[best] - now <= TRAVEL_BAND \
                or self.groups is not None or self.regroup_pending:
            return
        self.travel = self._travel_names[best]
        self._offsets = self._travel_orders[best].copy()
        local = (self.phase - self._offsets) % 1.0
        self.done = (local < 1.0 - self.duty) & (local > 1.5 * self.dt / self.period)

    def _seek_standing(self, feet: np.ndarray, contact: np.ndarray) -> None:
        """Before walking: a foot sensed off the ground for ``reseat_after`` (or at once)
        reaches straight down for it at ``descend_speed`` until it senses it, so that the
        robot stands on every foot (and its foothold plane is the ground's) when the first
        leg lifts."""
        for i in self._lost_for(contact, self.settings.reseat_after or 0.0):
            self.state[i] = SEEK
            self.land[i] = feet[i]
            self.depth[i] = 0.0
        found = (self.state == SEEK) & contact
        self.state[found] = STANCE
        self.depth[self.state == SEEK] += self.settings.descend_speed * self.dt

    def _relower(self, feet: np.ndarray, contact: np.ndarray, mates: list[int]) -> None:
        """A recovering gait that waits for support lowers every other supporting foot
        that has lost the ground (from where it is, at ``descend_speed``) until it is
        sensed down again."""
        for j in np.flatnonzero((self.state == STANCE) & self.present & ~contact):
            if j not in mates:
                self.state[j] = DESCEND
                self.land[j] = feet[j]
                self.depth[j] = 0.0

    def _sense_attached(self, attached: np.ndarray) -> None:
        """A leg found detached is dropped at once (it is put in stance, never due and
        never support); the regrouping waits until no remaining leg is stepping."""
        lost = self.present & ~attached
        if not lost.any():
            return
        self.present &= ~lost
        self.state[lost] = STANCE
        self.done[lost] = False
        self.regroup_pending = True

    def _regroup(self) -> None:
        """Offsets, duty and cycle for the legs that remain (see :func:`regroup`)."""
        assert self.home is not None
        s = self.settings
        self.regroup_pending = False
        legs = [int(i) for i in np.flatnonzero(self.present)]
        self.groups = regroup(self.home, legs, s.min_support)
        if self.groups is None:
            return
        k = len(self.groups)
        swing_time = (1.0 - s.duty) * s.period
        self.duty = 1.0 - 1.0 / k
        self.period = k * swing_time
        self.min_support = min(s.min_support, len(legs) - max(map(len, self.groups)))
        self._offsets = np.zeros(self.legs)
        for j, group in enumerate(self.groups):
            self._offsets[group] = j / k
        self.phase = 1e-9  # just inside the first group's window, clear of the last's
        self.done[:] = False
        if s.rehome is not None:
            self._rehome(legs)

    def _rehome(self, legs: list[int]) -> None:
        """Move the remaining legs' homes by -f c (c: their centroid in the body frame, f:
        ``rehome``) and hold the body over their new centre: surge and sway references
        -(1 - f) c, the body's offset from the centroid of the feet once they stand at
        their homes."""
        assert self.home is not None and self.settings.rehome is not None
        centre = self.home[legs, :2].mean(axis=0)
        self.home[legs, :2] -= self.settings.rehome * centre
        self.hold = -(1.0 - self.settings.rehome) * centre

    def _lift(self, i: int, foot: np.ndarray, stride: np.ndarray) -> None:
        assert self.home is not None
        if self.settings.turn == "rotate":
            self._start_swing(i, foot, self._turned(stride)[i])
            return
        self._start_swing(i, foot, self._landing(i, stride))

    def _landing(self, i: int, stride: np.ndarray) -> np.ndarray:
        """Where leg i lands for ``turn="linear"``: its home plus half a stride of its
        home point's ground velocity, at most ``reach`` from home."""
        assert self.home is not None
        hx, hy, hz = self.home[i]
        half = 0.5 * self.settings.period
        vx = stride[0] - stride[2] * hy  # ground velocity of this foot's home point
        vy = stride[1] + stride[2] * hx
        dx, dy = vx * half, vy * half
        step = math.hypot(dx, dy)
        if step > self.settings.reach:  # a foot is sent no further than it can reach
            dx, dy = dx * self.settings.reach / step, dy * self.settings.reach / step
        return np.array([hx + dx, hy + dy, hz])

    def _turned(self, stride: np.ndarray) -> np.ndarray:
        """Landing points of every leg for ``turn="rotate"``: each home turned by half the
        rotation of a stride, phi / 2 with phi = yaw_rate * period / 2, about the
        footprint centre m (the centroid of the homes), then moved by the translation
        (vx, vy) * period / 2 as for ``linear``; all scaled down together so that no foot
        lands more than ``reach`` from its home. The other half of the rotation is the
        heading lead (:meth:`lead`)."""
        return self._rotated(stride * self._reach_scale(stride))

    def lead(self, stride: np.ndarray) -> float:
        """The body's heading lead over its footprint for ``turn="rotate"`` (rad, the
        reference added to the body yaw controller's): phi / 2 of the stride as scaled for
        reach. A footprint that lands turned by phi / 2 and a body held phi / 2 ahead of
        it sweep the stance feet from +phi / 2 to -phi / 2 about their homes, using the
        shoulders' yaw range both ways instead of from phi to 0."""
        if self.home is None:
            return 0.0
        return 0.25 * float(stride[2]) * self._reach_scale(stride) * self.settings.period

    def _reach_scale(self, stride: np.ndarray) -> float:
        """The factor (<= 1) on the stride that brings the farthest landing point to
        ``reach`` from its home (a few fixed-point steps: the distance is nearly linear
        in the stride)."""
        assert self.home is not None
        scale = 1.0
        for _ in range(8):
            land = self._rotated(stride * scale)
            worst = float(np.max(np.hypot(*(land - self.home)[:, :2].T)))
            if worst <= self.settings.reach * (1.0 + 1e-9):
                break
            scale *= self.settings.reach / worst
        return scale

    def _rotated(self, stride: np.ndarray) -> np.ndarray:
        assert self.home is not None
        half = 0.5 * self.settings.period
        vx, vy, w = (float(v) for v in stride)
        c, s = math.cos(0.5 * w * half), math.sin(0.5 * w * half)
        m = self.home[:, :2].mean(axis=0)
        rel = self.home[:, :2] - m
        land = self.home.copy()
        land[:, 0] = m[0] + c * rel[:, 0] - s * rel[:, 1] + vx * half
        land[:, 1] = m[1] + s * rel[:, 0] + c * rel[:, 1] + vy * half
        return land

    def _start_swing(self, i: int, foot: np.ndarray, land: np.ndarray) -> None:
        self.state[i] = SWING
        self.reseating[i] = False
        self.lift[i] = foot
        self.land[i] = land
        self.progress[i] = 0.0
        self.lifted[i] = False
        self.done[i] = True

    def _reseat(self, feet: np.ndarray, contact: np.ndarray) -> None:
        """A support foot that has lost the ground for ``reseat_after`` is lowered from
        where it is, like a late foot, until it is sensed down again; the cycle does not
        wait for it, and it may lift from there when its step is due."""
        assert self.settings.reseat_after is not None
        for i in self._lost_for(contact, self.settings.reseat_after):
            self.state[i] = DESCEND
            self.reseating[i] = True
            self.land[i] = feet[i]
            self.depth[i] = 0.0
            self.reseats += 1

    def _lost_for(self, contact: np.ndarray, wait: float) -> np.ndarray:
        """The support feet sensed off the ground for at least ``wait`` s (each foot's
        time off the ground is counted in ``unloaded``; theirs restarts)."""
        lost = (self.state == STANCE) & ~contact
        self.unloaded = np.where(lost, self.unloaded + self.dt, 0.0)
        out = np.flatnonzero(lost & (self.unloaded >= wait - 1e-12))
        self.unloaded[out] = 0.0
        return out

    def _search(self, i: int, foot: np.ndarray) -> None:
        """A foot sent down for the ground that stays ``search_depth`` above where it is
        sent (it can go no further: a hollow deeper than the leg reaches, or the foot is
        caught) is stepped again, to its home, where the leg reaches furthest down; the
        cycle goes on meanwhile."""
        assert self.home is not None
        self._start_swing(i, foot, self.home[i].copy())
        self.searches += 1

    def _step_out(self, feet: np.ndarray, contact: np.ndarray, stride: np.ndarray) -> None:
        """A support foot drawn in toward the body's centre line (under its hip, where the
        shoulder runs out of range and the foot anchors the body) is stepped again, to
        where a lift now would land, once that landing lies ``stance_inward`` further out
        from the centre line than the foot and ``min_support`` other feet support the
        body and bear load; one foot at a time, and the cycle goes on meanwhile."""
        assert self.home is not None and self.settings.stance_inward is not None
        support = (self.state == STANCE) & contact & self.present
        if int(np.count_nonzero(support)) <= self.min_support:
            return
        land = (self._turned(stride) if self.settings.turn == "rotate"
                else np.array([self._landing(i, stride) for i in range(self.legs)]))
        out = np.abs(land[:, 1]) - np.abs(feet[:, 1])
        drawn_in = np.flatnonzero(support & (out > self.settings.stance_inward))
        if drawn_in.size:  # one foot at a time: the first
            i = int(drawn_in[0])
            done = bool(self.done[i])
            self._start_swing(i, feet[i], land[i])
            self.done[i] = done  # its own step, when due, is still to come
            self.outward += 1

    def _touch(self, i: int) -> None:
        self.state[i] = STANCE
        self.reseating[i] = False
        self.touchdowns += 1

    def _arc(self, i: int) -> np.ndarray:
        if self.settings.swing == "clear":
            return self._clear(i)
        s = self.progress[i]
        ease = s * s * (3.0 - 2.0 * s)
        a, b = self.lift[i], self.land[i]
        z = a[2] + (b[2] - a[2]) * s + self.settings.step_height * math.sin(math.pi * s)
        if self.settings.turn == "rotate" and self.home is not None:
            # swung round the footprint centre: angle and radius about it eased together
            m = self.home[:, :2].mean(axis=0)
            ra, rb = math.hypot(a[0] - m[0], a[1] - m[1]), math.hypot(b[0] - m[0], b[1] - m[1])
            ta, tb = math.atan2(a[1] - m[1], a[0] - m[0]), math.atan2(b[1] - m[1], b[0] - m[0])
            turn = (tb - ta + math.pi) % (2 * math.pi) - math.pi
            r, t = ra + (rb - ra) * ease, ta + turn * ease
            return np.array([m[0] + r * math.cos(t), m[1] + r * math.sin(t), z])
        return np.array([a[0] + (b[0] - a[0]) * ease, a[1] + (b[1] - a[1]) * ease, z])

    def _clear(self, i: int) -> np.ndarray:
        """A swing that clears an obstacle of up to ``step_height`` anywhere between lift-off
        and landing: the foot rises to ``step_height`` above the higher of the two before it
        moves forward, and comes down only once it is over the landing point."""
        s, (a, b) = self.progress[i], (self.lift[i], self.land[i])
        apex = max(a[2], b[2]) + self.settings.step_height
        if s < CLEAR_RISE:
            z = a[2] + (apex - a[2]) * _ease(s / CLEAR_RISE)
        elif s > 1.0 - CLEAR_RISE:
            z = apex + (b[2] - apex) * _ease((s - 1.0 + CLEAR_RISE) / CLEAR_RISE)
        else:
            z = apex
        m = _ease(min(1.0, max(0.0, (s - CLEAR_MOVE) / (1.0 - 2.0 * CLEAR_MOVE))))
        return np.array([a[0] + (b[0] - a[0]) * m, a[1] + (b[1] - a[1]) * m, z])


def _ease(u: float) -> float:
    return u * u * (3.0 - 2.0 * u)
