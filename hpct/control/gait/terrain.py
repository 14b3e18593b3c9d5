"""What the feet have felt of the ground: how uneven it is, for the ``arrive`` swing's
height.

A step that lands higher or lower than it lifted off, measured against the plane of the
other support feet (so that the body's own rise, pitch and roll cancel; only where three
or more fix one, at lift-off and at touchdown), says the ground is uneven; so do feet
that stand off one plane when walking begins. The largest such offset is held, decaying
slowly; once it passes UNEVEN_BAND the swings rise by up to ``step_height`` more (the
full amount UNEVEN_SPAN above the band), in proportion to the step's length up to
``reach``: a long step crosses more of the ground the foot has not felt (the hexapod's
steps at 0.4 m/s on +-4 cm ground are 12 cm long on average and rise 3.9 cm more;
measured against the mean of two feet where no plane was fixed, the trot's rough-ground
config at 0.1 m/s tilted 5.3 deg with the whole amount on its 3 cm steps, over its 5 deg
claim, 4.2 deg with this). On rough ground the offsets read larger than the ground's own
(tens of cm at times: a plane fitted over support feet nearly in a line is poorly fixed
across it, hence MAX_SLOPE), so there the measure acts as a switch. On flat ground the
offsets stay under the band (measured at every speed and turn of the walking matrix: at
most 17 mm, the crawl at 0.3 m/s, with the two-foot mean still counted; the worst cases
again since: at most 13.5 mm, the A1 at 0.6 m/s), so the swings there are unchanged.
"""

from __future__ import annotations

import numpy as np

from hpct.control.gait.settings import StepSettings

UNEVEN_BAND = 0.02  # m: an offset up to this is flat ground (the body's own sway)
UNEVEN_SPAN = 0.005  # m above the band over which the extra height rises to step_height
UNEVEN_DECAY = 0.002  # m/s: how fast the held offset is forgotten (5 cm in 25 s)
MAX_SLOPE = 1.0  # the steepest plane of the feet fitted (45 deg)


def plane_height(feet: np.ndarray, down: np.ndarray, x: float, y: float) -> float:
    """The height (body frame) at (x, y) of the plane through the feet ``down`` (a least
    squares fit about their centroid, no steeper than MAX_SLOPE either way: feet nearly
    in a line fix no plane across it); nan with fewer than three feet (two fix no plane:
    the A1's trot rocks its third foot 3-5 cm about the line of the other two)."""
    f = feet[down]
    if len(f) < 3:
        return float("nan")
    m = f.mean(axis=0)
    d = f - m
    slope = np.linalg.lstsq(d[:, :2], d[:, 2], rcond=None)[0]
    sx, sy = np.clip(slope, -MAX_SLOPE, MAX_SLOPE)
    return float(m[2] + sx * (x - m[0]) + sy * (y - m[1]))


class Unevenness:
    """The ground's unevenness as the feet have felt it (m), and the extra swing height
    it asks for."""

    def __init__(self, legs: int) -> None:
        self.value = 0.0
        self._lift = np.full(legs, np.nan)  # each swing's lift-off height over the plane

    def start(self, feet: np.ndarray) -> None:
        """Walking begins: the spread of the feet about their own plane."""
        every = np.ones(len(feet), dtype=bool)
        off = [feet[i][2] - plane_height(feet, every, feet[i][0], feet[i][1])
               for i in range(len(feet))]
        self.value = max(self.value, float(np.ptp(off)))

    def tick(self, dt: float) -> None:
        self.value = max(0.0, self.value - UNEVEN_DECAY * dt)

    def _over(self, i: int, feet: np.ndarray, down: np.ndarray) -> float:
        others = down.copy()
        others[i] = False
        return float(feet[i][2]) - plane_height(feet, others, float(feet[i][0]),
                                                float(feet[i][1]))

    def lift(self, i: int, feet: np.ndarray, down: np.ndarray) -> None:
        """Leg i lifts off; ``down``: the legs in support."""
        self._lift[i] = self._over(i, feet, down)

    def touch(self, i: int, feet: np.ndarray, down: np.ndarray) -> None:
        """Leg i's step ends on the ground: how far it landed off its lift-off's height."""
        rise = abs(self._over(i, feet, down) - self._lift[i])
        if not np.isnan(rise):  # both ends measured over a plane of three feet or more
            self.value = max(self.value, rise)
        self._lift[i] = np.nan

    def extra(self, step: StepSettings, a: np.ndarray, b: np.ndarray) -> float:
        """The height to add to a swing from ``a`` to ``b`` (m): 0 on flat ground, up to
        ``step_height`` for a step of ``reach`` or longer."""
        uneven = min(1.0, max(0.0, (self.value - UNEVEN_BAND) / UNEVEN_SPAN))
        length = min(1.0, float(np.hypot(*(b - a)[:2])) / step.reach)
        return step.step_height * uneven * length
