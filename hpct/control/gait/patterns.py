"""Named gait patterns: the phase offsets of N legs, and their orders by direction of travel.

Leg ``2k`` is the left and ``2k + 1`` the right leg of pair ``k``, pair 0 at the front; an
offset is the fraction of a cycle by which a leg's step follows the central phase. A
pattern is a function ``(legs, duty) -> offsets`` and, for a gait whose order runs from
the trailing legs to the leading ones, a function giving its order for each direction of
travel (:data:`TRAVEL`).

Patterns come from three places: the built-ins below, :func:`register` calls, and the
``hpct.gait_patterns`` entry points of installed packages (each names a
:class:`GaitPattern`, or an offsets function: ``skip = "my_gaits:SKIP"``). A config names
one with ``gait: {pattern: NAME}``.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from hpct.plugins import EntryPoints
from hpct.suggest import did_you_mean

ENTRY_POINT_GROUP = "hpct.gait_patterns"
_plugins = EntryPoints(ENTRY_POINT_GROUP, lambda ep: register(ep.name, ep.load()))

Offsets = Callable[[int, float], Sequence[float]]  # (legs, duty) -> one offset per leg
Orders = Callable[[int, float], Mapping[str, Sequence[float]]]  # direction -> offsets

# the directions of travel a gait may have an order for, as unit vectors in the body frame
TRAVEL = {"forward": (1.0, 0.0), "backward": (-1.0, 0.0), "left": (0.0, 1.0),
          "right": (0.0, -1.0)}


class UnknownGaitPattern(LookupError, ValueError):
    """A pattern name no one registered, or a pattern that cannot be registered or used."""


@dataclass(frozen=True)
class GaitPattern:
    """A named gait: its offsets and, if it follows the direction of travel, its orders
    (``forward`` among them; the sequencer steps the order nearest the stride)."""

    offsets: Offsets
    summary: str = ""
    orders: Orders | None = None


# the built-in patterns' offsets (what each does: its summary in BUILTIN below)


def _wave(legs: int, duty: float) -> list[float]:
    pairs = legs // 2
    out = [0.0] * legs
    for k in range(pairs):
        back = pairs - 1 - k  # 0 for the rear pair
        out[2 * k], out[2 * k + 1] = back / legs, 0.5 + back / legs
    return out


def _crawl(legs: int, duty: float) -> list[float]:
    pairs = legs // 2
    out = [0.0] * legs
    for k in range(pairs):
        lag = round((pairs - 1 - k) * (1.0 - duty), 12)  # 0.15, not 0.15000000000000002
        out[2 * k], out[2 * k + 1] = lag % 1.0, round(0.5 + lag, 12) % 1.0
    return out


def _ripple(legs: int, duty: float) -> list[float]:
    pairs = legs // 2
    out = [0.0] * legs
    for k in range(pairs):
        back = pairs - 1 - k
        out[2 * k], out[2 * k + 1] = back / pairs, (back / pairs + 0.5) % 1.0
    return out


def _alternate(legs: int, duty: float) -> list[float]:
    out = [0.0] * legs
    for k in range(legs // 2):
        out[2 * k], out[2 * k + 1] = (0.0, 0.5) if k % 2 == 0 else (0.5, 0.0)
    return out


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


def back_to_front(offsets_of: Offsets) -> Orders:
    """Orders for a gait whose steps run back to front: its own forwards, mirrored front to
    back walking backwards."""
    def orders(legs: int, duty: float) -> dict[str, tuple[float, ...]]:
        forward = [float(o) for o in offsets_of(legs, duty)]
        return {"forward": tuple(forward), "backward": tuple(mirrored(forward))}
    return orders


def _across(name: str) -> Orders:
    """Back to front, and sideways each pair across the body (:func:`sideways`)."""
    along = back_to_front(_BUILTIN_OFFSETS[name])

    def orders(legs: int, duty: float) -> dict[str, Sequence[float]]:
        return {**along(legs, duty),
                "left": tuple(sideways(name, legs, duty, left=True)),
                "right": tuple(sideways(name, legs, duty, left=False))}
    return orders


_BUILTIN_OFFSETS: dict[str, Offsets] = {"wave": _wave, "crawl": _crawl, "ripple": _ripple}
BUILTIN: dict[str, GaitPattern] = {
    "wave": GaitPattern(_wave, "one leg at a time, back to front, left side then right",
                        _across("wave")),
    "crawl": GaitPattern(_crawl, "the wave's order with a side's steps back to back, "
                         "1 - duty apart, the other side half a cycle later",
                         _across("crawl")),
    "ripple": GaitPattern(_ripple, "a back-to-front wave on each side, the sides half a "
                          "cycle apart", back_to_front(_ripple)),
    "tripod": GaitPattern(_alternate, "alternate legs in two groups half a cycle apart"),
    "trot": GaitPattern(_alternate, "the tripod's two groups on four legs (the diagonals)"),
}
_registered: dict[str, GaitPattern] = {}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def register(name: str, pattern: GaitPattern | Offsets, *, replace: bool = False
             ) -> GaitPattern:
    """Add a named pattern (a :class:`GaitPattern`, or just its offsets function) that
    configs can name; returns it. A built-in cannot be replaced, another registered
    pattern only with ``replace``."""
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise UnknownGaitPattern(f"gait pattern name {name!r} must be letters, digits and _")
    if not isinstance(pattern, GaitPattern):
        if not callable(pattern):
            raise UnknownGaitPattern(f"gait pattern {name!r}: {pattern!r} is neither a "
                                     "GaitPattern nor an offsets function (legs, duty)")
        pattern = GaitPattern(pattern)
    if name in BUILTIN:
        raise UnknownGaitPattern(f"gait pattern {name!r} is built in")
    if name in _registered and _registered[name] is not pattern and not replace:
        raise UnknownGaitPattern(f"gait pattern {name!r} is already registered")
    _registered[name] = pattern
    return pattern


def unregister(name: str) -> None:
    """Remove a pattern added with :func:`register` (no error if it is not there)."""
    _registered.pop(name, None)


def names() -> dict[str, str]:
    """Every pattern a config may name, with its summary."""
    _plugins.discover()
    return {name: p.summary for name, p in {**BUILTIN, **_registered}.items()}


def get(name: str) -> GaitPattern:
    """The pattern called ``name``; :class:`UnknownGaitPattern` names the closest."""
    found = BUILTIN.get(name) or _registered.get(name)
    if found is None:
        _plugins.discover()
        found = _registered.get(name)
    if found is None:
        broken = "".join(f"; entry point {n!r} failed: {why}" for n, why in _plugins.broken.items())
        raise UnknownGaitPattern(f"unknown gait pattern {name!r}"
                                 f"{did_you_mean(name, list(names()))}; "
                                 f"known: {', '.join(names())}{broken}")
    return found


def offsets(pattern: str, legs: int, duty: float = 0.75) -> list[float]:
    """Phase offsets of the named gait for ``legs`` legs."""
    found = get(pattern)
    try:
        out = [float(o) for o in found.offsets(legs, duty)]
    except Exception as exc:  # a plugin's bug is reported, located, not a traceback
        raise UnknownGaitPattern(f"gait pattern {pattern!r} failed for {legs} legs: "
                                 f"{type(exc).__name__}: {exc}") from None
    if len(out) != legs:
        raise UnknownGaitPattern(f"gait pattern {pattern!r} gave {len(out)} offsets for "
                                 f"{legs} legs")
    return out


def travel_orders(pattern: str, legs: int, duty: float) -> dict[str, tuple[float, ...]]:
    """The orders of the named gait by direction of travel (:data:`TRAVEL`); empty for a
    gait that keeps one order whichever way it goes."""
    orders = get(pattern).orders
    if orders is None:
        return {}
    try:
        out = {d: tuple(float(o) for o in order) for d, order in orders(legs, duty).items()}
    except Exception as exc:
        raise UnknownGaitPattern(f"gait pattern {pattern!r}: its orders failed for {legs} "
                                 f"legs: {type(exc).__name__}: {exc}") from None
    unknown = sorted(set(out) - set(TRAVEL))
    if unknown or "forward" not in out:
        raise UnknownGaitPattern(f"gait pattern {pattern!r}: orders need 'forward' and may "
                                 f"have {', '.join(TRAVEL)}; got {', '.join(out)}")
    return out
