"""The gait sequencer: the stateful bank of a gait level, stepping legs between support and
swing with the controller bank's ``update(r, y)`` interface.

Each tick runs these phases (:meth:`GaitSequencer.update`): sense the feet and their
contacts; stand (before ``start``); begin walking (take the homes, regroup after a lost
leg, follow the direction of travel); advance the central phase (it waits while a late
foot descends or a due leg waits for support); open each leg's window; then per leg: a
due leg lifts when enough others bear load, a swing advances and ends at sensed
touchdown, a late foot descends; then the footing is mended (reseat, step out); last,
the foot targets, stance flags and extra channels are written.

A central phase advances at 1 / period; leg i is due while ``(phase - offset_i) mod 1``
is below ``1 - duty``. A lifted foot swings from where it left the ground to its landing
(:mod:`hpct.control.gait.swing`); the swing follows the central phase (or its own clock)
and ends at sensed touchdown, or, late, descends until touchdown. The stance outputs
rewrite the linkage two levels down: the gait acts by means of the levels below. What
each option does is described once, in :class:`hpct.config.gait.Gait`. Plain numpy; no
backend is imported.
"""

from __future__ import annotations

import numpy as np

from hpct.control.gait.channels import SHIFT
from hpct.control.gait.patterns import TRAVEL
from hpct.control.gait.settings import GaitSettings
from hpct.control.gait.support import body_shift, regroup, support_offsets
from hpct.control.gait.swing import heading_lead, landing, swing_point, turned
from hpct.control.gait.terrain import Unevenness

STANCE, SWING, DESCEND, SEEK = 0, 1, 2, 3
TRAVEL_BAND = 0.03  # m/s of stride: the hysteresis of a switch of travel order
# ``swing: arrive``: a support foot sensed off the ground this long (s, after the contact
# sensor's own release time) reaches down for it (an immediate seek upset fast turns on
# flat ground: feet that skid for a tick were taken out of the support)
SEEK_AFTER = 0.02


class GaitSequencer:
    """Stateful stepping sequencer with the controller bank's ``update(r, y)`` interface."""

    def __init__(self, settings: GaitSettings, dt: float) -> None:
        self.settings = settings
        self.dt = dt
        self.legs = len(settings.cycle.offsets)
        self._lead = settings.step.turn == "rotate"
        self._arrive = settings.step.swing == "arrive"
        self._shift = bool(settings.body.shift) or settings.recovery.rehome is not None
        self._extra = int(self._lead) + (len(SHIFT) if self._shift else 0)
        travel = dict(settings.cycle.travel_offsets or ())
        self._travel_names = list(travel)  # directions with an order, their unit vectors
        self._travel_dirs = np.array([TRAVEL[d] for d in travel]).reshape(-1, 2)
        self._travel_orders = [np.asarray(o, dtype=float) for o in travel.values()]
        self.reset()

    @property
    def size(self) -> int:
        regrouping = self.settings.recovery.regroup
        return 3 + 4 * self.legs + self._extra + (self.legs if regrouping else 0)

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
        self._feet = np.zeros((n, 3))  # this tick's feet (body frame)
        cycle = self.settings.cycle
        self._offsets = np.asarray(cycle.offsets, dtype=float)
        self.travel = "forward"  # the direction whose order is stepped (_follow_travel)
        self.mean_stride = np.zeros(2)  # (vx, vy) stride low-passed over about a cycle
        self.period, self.duty, self.min_support = cycle.period, cycle.duty, cycle.min_support
        self.present = np.ones(n, dtype=bool)
        self.regroup_pending = False
        self.groups: list[list[int]] | None = None  # after a regroup; None: stand still
        self.hold = np.zeros(2)  # (surge, sway) the body is held at (rehome)
        self.place = np.zeros(2)  # (x, y) the placement loop adds to every landing
        self.ground = np.full(n, np.nan)  # arrive: the highest support foot at lift-off
        self.off = np.zeros(n)  # s a support foot has been sensed off the ground (arrive)
        self.uneven = Unevenness(n)  # arrive: the ground's unevenness, felt by the feet

    # ------------------------------------------------------------------ the tick's phases

    def update(self, r: np.ndarray, y: np.ndarray) -> np.ndarray:
        """One tick: references ``r`` (the stride's three first), perceptions ``y`` in
        channel order; returns the outputs in channel order."""
        stride = r[:3]
        n = self.legs
        legs = y[3:3 + 4 * n].reshape(n, 4)
        feet, contact = legs[:, :3], legs[:, 3] > 0.5
        self._feet = feet
        out = self._start_outputs(stride, feet, y)
        if not self._clock(stride):  # standing: the body is held still over its feet
            out[:3] = 0.0
            self._stand(out, feet, contact)
            return out
        self._begin(feet, stride)
        self.uneven.tick(self.dt)
        self._place(feet, contact)
        self._advance_phase()
        local, due = self._windows()
        self.waiting = False
        for i in range(n):
            self._step_leg(i, feet, contact, stride, local, due)
        self._mend_footing(feet, contact, stride)
        self._write_targets(out, feet, stride)
        return out

    def _start_outputs(self, stride: np.ndarray, feet: np.ndarray, y: np.ndarray
                       ) -> np.ndarray:
        """The outputs of a stepping tick before the legs' own: the stride passed through,
        every foot sent where it is, no heading lead or body shift; with regroup, the
        legs' attachment passed on and sensed."""
        n = self.legs
        out = np.empty(self.size)
        out[:3] = stride
        out[3:3 + 4 * n].reshape(n, 4)[:, :3] = feet
        out[3 + 4 * n:] = 0.0  # no heading lead or body shift until walking begins
        if self.settings.recovery.regroup:
            at = 3 + 4 * n + self._extra
            out[at:] = y[at:]
            self._sense_attached(y[at:] > 0.5)
        return out

    def _clock(self, stride: np.ndarray) -> bool:
        """Advance the time (and the low-passed stride that picks the travel order);
        whether walking has begun at the tick's start."""
        cycle = self.settings.cycle
        walking = self.time >= cycle.start - 1e-12
        if cycle.travel_offsets is not None:
            self.mean_stride += (stride[:2] - self.mean_stride) * min(1.0, self.dt / self.period)
        self.time += self.dt
        return walking

    def _stand(self, out: np.ndarray, feet: np.ndarray, contact: np.ndarray) -> None:
        """Before walking: every foot stays (or, with seek_standing or the arrive swing,
        reaches down)."""
        n = self.legs
        per_leg = out[3:3 + 4 * n].reshape(n, 4)
        if self.settings.footing.seek_standing or self._arrive:
            self._seek_standing(feet, contact)
        per_leg[:, 3] = self.state == STANCE
        seeking = self.state == SEEK
        per_leg[seeking, :3] = self.land[seeking] - self.depth[seeking, None] * (0, 0, 1)

    def _begin(self, feet: np.ndarray, stride: np.ndarray) -> None:
        """The homes (where the feet stand when walking begins), a pending regroup once no
        remaining leg is stepping, and the order of the direction of travel."""
        if self.home is None:
            self.home = feet.copy()
            self.uneven.start(feet)
        if self.regroup_pending and bool((self.state[self.present] == STANCE).all()):
            self._regroup()
        if self.settings.cycle.travel_offsets is not None:
            self._follow_travel(stride)

    def _place(self, feet: np.ndarray, contact: np.ndarray) -> None:
        """The foot-placement loop (``placement``): the landing offset integrates minus
        the support feet's mean offset from their homes (reference 0), within reach."""
        gain = self.settings.step.placement
        if not gain:
            return
        assert self.home is not None
        support = (self.state == STANCE) & contact & self.present
        if not support.any():
            return
        error = (feet[support, :2] - self.home[support, :2]).mean(axis=0)
        self.place -= gain * self.dt * error
        reach = self.settings.step.reach
        size = float(np.hypot(*self.place))
        if size > reach:
            self.place *= reach / size

    def _advance_phase(self) -> None:
        """The central phase moves on unless a late foot descends or a leg waits for
        support (reseated feet do not hold it, nor do late feet of the ``arrive``
        swing)."""
        holds = self.settings.step.swing != "arrive" and bool(
            ((self.state == DESCEND) & ~self.reseating).any())
        if not holds and not self.waiting:
            self.phase += self.dt / self.period

    def _windows(self) -> tuple[np.ndarray, np.ndarray]:
        """(each leg's phase, whether its step window is open); a window that has passed
        clears the leg's ``done``. While a lost leg's regroup is pending (or found no
        stable grouping) no new leg lifts."""
        local = (self.phase - self._offsets) % 1.0
        due = local < 1.0 - self.duty
        if self.regroup_pending or (self.settings.recovery.regroup and self.groups is None
                                    and not self.present.all()):
            due &= self.state != STANCE  # no new lifts until regrouped (or ever)
        due &= self.present
        self.done &= due  # a new window opens once the old one has passed
        return local, due

    def _step_leg(self, i: int, feet: np.ndarray, contact: np.ndarray, stride: np.ndarray,
                  local: np.ndarray, due: np.ndarray) -> None:
        """Leg i's tick: seek, lift, swing, descend, search (in that order)."""
        footing = self.settings.footing
        lost = self.state[i] == STANCE and not contact[i] and self.present[i]
        self.off[i] = self.off[i] + self.dt if lost else 0.0
        if lost and (footing.seek or (self._arrive and self.off[i] >= SEEK_AFTER - 1e-12)):
            self.state[i] = SEEK  # a support foot off the ground reaches down for it
            self.land[i] = feet[i]
            self.depth[i] = 0.0
        elif self.state[i] == SEEK and contact[i]:
            self.state[i] = STANCE
        if (self.state[i] in (STANCE, SEEK) or self.reseating[i]) and due[i] \
                and not self.done[i]:
            self._try_lift(i, feet, contact, stride, due)
        if self.state[i] == SWING:
            self._swing_on(i, bool(contact[i]), local, due)
        self._descend(i, bool(contact[i]))
        if footing.search_depth is not None and self.state[i] in (DESCEND, SEEK) \
                and feet[i][2] - (self.land[i][2] - self.depth[i]) > footing.search_depth:
            self._search(i, feet[i])

    def _try_lift(self, i: int, feet: np.ndarray, contact: np.ndarray, stride: np.ndarray,
                  due: np.ndarray) -> None:
        """A due leg lifts once ``min_support`` others bear load; otherwise the cycle
        waits. Recovering (or regrouped), legs that share an offset lift together or not
        at all: a group half lifted can hold the cycle with feet in the air."""
        together = self.settings.recovery.recover or self.groups is not None
        mates = [i] if not together else [
            int(j) for j in np.flatnonzero(np.abs(self._offsets - self._offsets[i]) < 1e-9)
            if self.state[j] == STANCE and due[j] and not self.done[j] and self.present[j]]
        others = (self.state == STANCE) & contact & self.present
        others[mates] = False
        if int(np.count_nonzero(others)) >= self.min_support:
            for j in mates:
                self._lift(j, feet[j], stride)
        else:
            self.waiting = True  # the cycle holds until the leg can lift
            if together:
                self._relower(feet, contact, mates)

    def _swing_on(self, i: int, contact: bool, local: np.ndarray, due: np.ndarray) -> None:
        """A swing's progress (the central phase's, or its own clock's with timed_swing);
        a sensed touchdown late enough ends it, the end of its time starts the descent."""
        step = self.settings.step
        swing_part = 1.0 - self.duty
        if step.timed_swing or self._arrive:  # its own clock: a held cycle does not hold it
            self.progress[i] = min(1.0, self.progress[i]
                                   + self.dt / (swing_part * self.settings.cycle.period))
        else:
            self.progress[i] = min(1.0, local[i] / swing_part) if due[i] else 1.0
        self.lifted[i] |= not contact
        if contact and self.lifted[i] and self.progress[i] > step.touchdown_after:
            self._touch(i)
        elif self.progress[i] >= 1.0:
            self.state[i] = DESCEND
            self.depth[i] = 0.0

    def _descend(self, i: int, contact: bool) -> None:
        """A late (or reseated) foot descends until it senses the ground; a seeking foot
        reaches down."""
        if self.state[i] == DESCEND:
            if contact:
                self._touch(i)
            else:
                self.depth[i] += self.settings.step.descend_speed * self.dt
        elif self.state[i] == SEEK:
            self.depth[i] += self.settings.step.descend_speed * self.dt

    def _mend_footing(self, feet: np.ndarray, contact: np.ndarray, stride: np.ndarray
                      ) -> None:
        """Support feet off the ground too long are lowered again (reseat_after); a foot
        drawn in under its hip steps out again (stance_inward)."""
        if self.settings.footing.reseat_after is not None:
            self._reseat(feet, contact)
        if self.settings.footing.stance_inward is not None:
            self._step_out(feet, contact, stride)

    def _write_targets(self, out: np.ndarray, feet: np.ndarray, stride: np.ndarray) -> None:
        """Each stepping foot's target, the stance flags, the heading lead and the body
        shift (or the rehomed hold)."""
        n = self.legs
        per_leg = out[3:3 + 4 * n].reshape(n, 4)
        for i in range(n):
            if self.state[i] == SWING:
                per_leg[i, :3] = self._arc(i)
            elif self.state[i] in (DESCEND, SEEK):
                per_leg[i, :3] = self.land[i] - (0.0, 0.0, self.depth[i])
        per_leg[:, 3] = self.state == STANCE
        if self._lead:
            out[3 + 4 * n] = self.lead(stride)
        at = 3 + 4 * n + self._lead
        if self._shift:
            out[at:at + len(SHIFT)] = self.hold
        if self.settings.body.shift:
            # the footprint once the swings under way are over: stance feet where they are,
            # stepping feet where they are sent
            footprint = np.where((self.state == STANCE)[:, None], feet, self.land)
            out[at:at + len(SHIFT)] += body_shift((self.phase - self._offsets) % 1.0,
                                                  support_offsets(footprint), self.settings)

    # ------------------------------------------------------------------ what the phases call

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
        """``seek_standing`` (or the arrive swing): feet off the ground (for
        ``reseat_after``, SEEK_AFTER with the arrive swing, or at once) seek it."""
        footing = self.settings.footing
        wait = footing.reseat_after if footing.reseat_after is not None else \
            SEEK_AFTER if self._arrive else 0.0
        for i in self._lost_for(contact, wait):
            self.state[i] = SEEK
            self.land[i] = feet[i]
            self.depth[i] = 0.0
        found = (self.state == SEEK) & contact
        self.state[found] = STANCE
        self.depth[self.state == SEEK] += self.settings.step.descend_speed * self.dt

    def _relower(self, feet: np.ndarray, contact: np.ndarray, mates: list[int]) -> None:
        """``recover``, waiting for support: the other support feet off the ground descend."""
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
        self.groups = regroup(self.home, legs, s.cycle.min_support)
        if self.groups is None:
            return
        k = len(self.groups)
        swing_time = (1.0 - s.cycle.duty) * s.cycle.period
        self.duty = 1.0 - 1.0 / k
        self.period = k * swing_time
        self.min_support = min(s.cycle.min_support, len(legs) - max(map(len, self.groups)))
        self._offsets = np.zeros(self.legs)
        for j, group in enumerate(self.groups):
            self._offsets[group] = j / k
        self.phase = 1e-9  # just inside the first group's window, clear of the last's
        self.done[:] = False
        if s.recovery.rehome is not None:
            self._rehome(legs)

    def _rehome(self, legs: list[int]) -> None:
        """``rehome``: homes moved by -f c (c: the remaining legs' centroid, body frame), the
        body held at -(1 - f) c."""
        assert self.home is not None and self.settings.recovery.rehome is not None
        centre = self.home[legs, :2].mean(axis=0)
        self.home[legs, :2] -= self.settings.recovery.rehome * centre
        self.hold = -(1.0 - self.settings.recovery.rehome) * centre

    def _lift(self, i: int, foot: np.ndarray, stride: np.ndarray) -> None:
        self._start_swing(i, foot, self._landings(stride, i))
        if self._arrive:
            self.ground[i] = self._ground_ahead(i, stride)

    def _ground_ahead(self, i: int, stride: np.ndarray) -> float:
        """The arrive swing's ground: the highest support foot among the legs whose homes
        lie ahead of leg i's along the stride (vx, vy), as a riser the feet ahead already
        stand on; NaN when there are none (the leading feet, or standing)."""
        assert self.home is not None
        v = stride[:2]
        speed = float(np.hypot(*v))
        if speed < 1e-6:
            return float("nan")
        ahead = (self.home[:, :2] - self.home[i, :2]) @ (v / speed) > 0.05
        down = ahead & (self.state == STANCE) & self.present
        return float(self._feet[down, 2].max()) if down.any() else float("nan")

    def _landings(self, stride: np.ndarray, leg: int | None = None) -> np.ndarray:
        """Where leg ``leg`` (or every leg) would land if it lifted now."""
        assert self.home is not None
        step, period = self.settings.step, self.settings.cycle.period
        if step.landing == "neutral":  # half the stance's travel, not the period's
            period *= self.duty
        home = self.home.copy()
        home[:, :2] += self.place
        if step.turn == "rotate":
            land = turned(home, stride, period, step.reach)
            return land if leg is None else land[leg]
        if leg is not None:
            return landing(home[leg], stride, period, step.reach)
        return np.array([landing(home[i], stride, period, step.reach)
                         for i in range(self.legs)])

    def lead(self, stride: np.ndarray) -> float:
        """The body's heading lead over its footprint for ``turn: rotate`` (rad, the
        reference added to the body yaw controller's; see
        :func:`~hpct.control.gait.swing.heading_lead`)."""
        if self.home is None:
            return 0.0
        return heading_lead(self.home, stride, self.settings.cycle.period,
                            self.settings.step.reach)

    def _start_swing(self, i: int, foot: np.ndarray, land: np.ndarray) -> None:
        self.uneven.lift(i, self._feet, self.state == STANCE)
        self.ground[i] = np.nan
        self.state[i] = SWING
        self.reseating[i] = False
        self.lift[i] = foot
        self.land[i] = land
        self.progress[i] = 0.0
        self.lifted[i] = False
        self.done[i] = True

    def _reseat(self, feet: np.ndarray, contact: np.ndarray) -> None:
        """``reseat_after``: support feet off the ground that long descend (not waited for)."""
        assert self.settings.footing.reseat_after is not None
        for i in self._lost_for(contact, self.settings.footing.reseat_after):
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
        """``search_depth``: leg i, sent down and finding no ground, is stepped to its home."""
        assert self.home is not None
        self._start_swing(i, foot, self.home[i].copy())
        self.searches += 1

    def _step_out(self, feet: np.ndarray, contact: np.ndarray, stride: np.ndarray) -> None:
        """``stance_inward``: the first drawn-in support foot is stepped out again."""
        assert self.home is not None and self.settings.footing.stance_inward is not None
        support = (self.state == STANCE) & contact & self.present
        if int(np.count_nonzero(support)) <= self.min_support:
            return
        land = self._landings(stride)
        out = np.abs(land[:, 1]) - np.abs(feet[:, 1])
        drawn_in = np.flatnonzero(support & (out > self.settings.footing.stance_inward))
        if drawn_in.size:  # one foot at a time: the first
            i = int(drawn_in[0])
            done = bool(self.done[i])
            self._start_swing(i, feet[i], land[i])
            self.done[i] = done  # its own step, when due, is still to come
            self.outward += 1

    def _arc(self, i: int) -> np.ndarray:
        """Leg i's target on its swing now."""
        ground = None if np.isnan(self.ground[i]) else float(self.ground[i])
        extra = self.uneven.extra(self.settings.step, self.lift[i], self.land[i])
        return swing_point(self.lift[i], self.land[i], self.progress[i], self.settings.step,
                           self.home, ground, extra)

    def _touch(self, i: int) -> None:
        self.uneven.touch(i, self._feet, self.state == STANCE)
        self.state[i] = STANCE
        self.reseating[i] = False
        self.touchdowns += 1
