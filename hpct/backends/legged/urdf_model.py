"""A legged robot read from a URDF file, in numpy alone (no physics engine).

:func:`load` parses the XML (``xml.etree``), finds the base (the link that is no joint's
child) and the legs: each leg is the chain of joints from the base to a foot link (named,
or found: of the leaf links below each first movable joint, the one with the most movable
joints), with its movable (revolute or continuous) joints in order. Legs are numbered as
for the built-in robot: by the x of their first joint at the zero pose, front first, and
in each pair the left leg (y > 0) before the right one.

:class:`Chain` is a leg's forward kinematics in the body frame: the foot link's origin
(``foot_offset`` from it) as a function of the leg's joint angles, and its analytic
jacobian (``axis x (foot - joint)`` per revolute joint). The body frame is the base link's
frame turned by ``base_rpy`` (x forward, y left, z up).

The shipped models (:data:`SHIPPED`) are found in the ``pybullet_data`` directory of the
pybullet wheel, located without importing it.
"""

from __future__ import annotations

import contextlib
import functools
import importlib.util
import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from xml.parsers import expat

import numpy as np

from hpct.backends.legged import urdf_checks
from hpct.backends.legged.urdf_checks import MOVABLE, UrdfError

SHIPPED = {
    "a1": "a1/a1.urdf",
    "laikago": "laikago/laikago_toes.urdf",
    "aliengo": "aliengo/aliengo.urdf",
    "mini_cheetah": "mini_cheetah/mini_cheetah.urdf",
}
MAX_BYTES = 16 * 2**20  # the shipped models are 10-40 kB
MAX_ELEMENTS = 20_000  # links + joints + their children; the shipped models have < 400
MAX_LEGS = 12


@functools.cache  # asked for by every preset lookup; the installed package does not move
def data_dir() -> str | None:
    """The ``pybullet_data`` directory, found without importing pybullet."""
    try:
        found = importlib.util.find_spec("pybullet_data")
    except (ImportError, ValueError):
        return None
    if found is None or not found.submodule_search_locations:
        return None
    return str(next(iter(found.submodule_search_locations)))


def resolve(name: str, base_dir: str | None = None) -> str:
    """The absolute path of ``name``: a shipped model's name, an absolute path, or a path
    relative to ``base_dir`` (the config file's folder; the working directory without)."""
    if name in SHIPPED:
        root = data_dir()
        if root is None:
            raise UrdfError(f"model {name!r} comes with pybullet's pybullet_data, which is "
                            "not installed")
        return os.path.join(root, SHIPPED[name])
    path = os.path.expanduser(name)
    if not os.path.isabs(path):
        path = os.path.join(base_dir or os.getcwd(), path)
    return os.path.normpath(path)


def _floats(text: str | None, n: int, default: Sequence[float], what: str) -> np.ndarray:
    if text is None:
        return np.array(default, dtype=float)
    try:
        vals = [float(v) for v in text.split()]
    except ValueError:
        raise UrdfError(f"{what}: {text!r} is not {n} numbers") from None
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise UrdfError(f"{what}: {text!r} is not {n} finite numbers")
    return np.array(vals)


def rpy_matrix(rpy: np.ndarray | Sequence[float]) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


@dataclass(frozen=True)
class Joint:
    name: str
    kind: str
    parent: str
    child: str
    rotation: np.ndarray  # origin rpy as a matrix
    offset: np.ndarray  # origin xyz
    axis: np.ndarray  # unit axis in the joint frame
    lower: float | None
    upper: float | None
    effort: float | None

    @property
    def movable(self) -> bool:
        return self.kind in MOVABLE


Mat = tuple[float, float, float, float, float, float, float, float, float]
Vec = tuple[float, float, float]


def _mm(a: Mat, b: Mat) -> Mat:
    return (a[0] * b[0] + a[1] * b[3] + a[2] * b[6], a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
            a[0] * b[2] + a[1] * b[5] + a[2] * b[8], a[3] * b[0] + a[4] * b[3] + a[5] * b[6],
            a[3] * b[1] + a[4] * b[4] + a[5] * b[7], a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
            a[6] * b[0] + a[7] * b[3] + a[8] * b[6], a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
            a[6] * b[2] + a[7] * b[5] + a[8] * b[8])


def _mv(a: Mat, v: Vec) -> Vec:
    return (a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
            a[6] * v[0] + a[7] * v[1] + a[8] * v[2])


def _turn(axis: Vec, angle: float) -> Mat:
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return (t * x * x + c, t * x * y - s * z, t * x * z + s * y,
            t * x * y + s * z, t * y * y + c, t * y * z - s * x,
            t * x * z - s * y, t * y * z + s * x, t * z * z + c)


def _flat(m: np.ndarray) -> Mat:
    return tuple(float(x) for x in np.asarray(m, dtype=float).ravel())  # type: ignore[return-value]


def _vec(v: np.ndarray | Sequence[float]) -> Vec:
    return (float(v[0]), float(v[1]), float(v[2]))


class Chain:
    """One leg: the fixed and movable joints from the base to the foot (plain floats: a
    leg of three joints costs microseconds, not numpy's per-call overhead)."""

    def __init__(self, joints: Sequence[Joint], base: np.ndarray,
                 foot_offset: np.ndarray | Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        self.joints = tuple(joints)
        self.movable = tuple(j for j in joints if j.movable)
        self.base = base
        self.foot_offset = _vec(foot_offset)
        self.n = len(self.movable)
        # (offset, rotation, axis or None) per joint, fixed joints folded into the next
        self._steps = [(_vec(j.offset),
                        None if np.allclose(j.rotation, np.eye(3), atol=0) else
                        _flat(j.rotation), _vec(j.axis) if j.movable else None)
                       for j in self.joints]
        self._base = _flat(base)

    def frames(self, q: Sequence[float]) -> tuple[list[tuple[Vec, Vec]], Vec]:
        """Each movable joint's (position, axis) in the body frame, and the foot."""
        rot, pos = self._base, (0.0, 0.0, 0.0)
        out: list[tuple[Vec, Vec]] = []
        k = 0
        for offset, rotation, axis in self._steps:
            d = _mv(rot, offset)
            pos = (pos[0] + d[0], pos[1] + d[1], pos[2] + d[2])
            if rotation is not None:
                rot = _mm(rot, rotation)
            if axis is not None:
                out.append((pos, _mv(rot, axis)))
                rot = _mm(rot, _turn(axis, float(q[k])))
                k += 1
        d = _mv(rot, self.foot_offset)
        return out, (pos[0] + d[0], pos[1] + d[1], pos[2] + d[2])

    def foot(self, q: Sequence[float]) -> Vec:
        return self.frames(q)[1]

    def jacobian(self, q: Sequence[float]) -> np.ndarray:
        """d(foot x, y, z)/d(joint angles), (3, n): axis x (foot - joint) per joint."""
        return np.array(self.foot_and_jacobian(q)[1]).reshape(3, -1)

    def foot_and_jacobian(self, q: Sequence[float]) -> tuple[Vec, list[float]]:
        """:meth:`foot` and :meth:`jacobian` (flat, row by row) from one pass down the
        chain."""
        frames, foot = self.frames(q)
        fx, fy, fz = foot
        rows: tuple[list[float], list[float], list[float]] = ([], [], [])
        for (px, py, pz), (ax, ay, az) in frames:
            rx, ry, rz = fx - px, fy - py, fz - pz
            rows[0].append(ay * rz - az * ry)
            rows[1].append(az * rx - ax * rz)
            rows[2].append(ax * ry - ay * rx)
        return foot, rows[0] + rows[1] + rows[2]


@dataclass(frozen=True)
class Leg:
    foot: str  # foot link name
    chain: Chain
    radius: float  # the foot link's collision sphere (0 without); its centre is the foot

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.chain.movable)


@dataclass(frozen=True)
class Robot:
    path: str
    name: str
    base: str
    links: tuple[str, ...]
    joints: Mapping[str, Joint]
    legs: tuple[Leg, ...]
    base_size: tuple[float, float, float] | None  # the base's collision box, if one
    mass: float  # the sum of the links' inertial masses, kg


def _read(data: bytes) -> tuple[ET.Element, dict[int, int]]:
    """The element tree of ``data`` and each element's line (by element identity); more
    than :data:`MAX_ELEMENTS` elements are refused as they are met."""
    builder = ET.TreeBuilder()
    parser = expat.ParserCreate()
    lines: dict[int, int] = {}

    def start(tag: str, attrs: dict[str, str]) -> None:
        if len(lines) >= MAX_ELEMENTS:
            raise UrdfError(f"more than {MAX_ELEMENTS:,} XML elements")
        lines[id(builder.start(tag, attrs))] = parser.CurrentLineNumber

    parser.StartElementHandler = start
    parser.EndElementHandler = builder.end
    parser.CharacterDataHandler = builder.data
    parser.Parse(data, True)
    return builder.close(), lines


def _parse(path: str) -> tuple[ET.Element, dict[int, int]]:
    """The root element and each element's line, sizes checked before anything is built."""
    if not os.path.isfile(path):
        raise UrdfError(f"URDF file {path} not found")
    try:
        size = os.path.getsize(path)
        if size > MAX_BYTES:
            raise UrdfError(f"{size:,} bytes; at most {MAX_BYTES:,} are read")
        with open(path, "rb") as fh:
            root, lines = _read(fh.read())
    except expat.ExpatError as exc:
        raise UrdfError(f"URDF file {path} is not valid XML ({exc})") from None
    except UrdfError as exc:
        raise UrdfError(f"URDF file {path}: {exc}") from None
    except OSError as exc:
        raise UrdfError(f"URDF file {path} cannot be read ({exc.strerror})") from None
    if root.tag != "robot":
        raise UrdfError(f"URDF file {path}: the root element is <{root.tag}>, not <robot>")
    return root, lines


def _joint(el: ET.Element, path: str) -> Joint:
    name = el.get("name") or "?"
    what = f"{path}: joint {name!r}"
    parent, child = el.find("parent"), el.find("child")
    if parent is None or child is None or not parent.get("link") or not child.get("link"):
        raise UrdfError(f"{what} needs <parent link=...> and <child link=...>")
    origin, axis, limit = el.find("origin"), el.find("axis"), el.find("limit")
    xyz = _floats(None if origin is None else origin.get("xyz"), 3, (0, 0, 0), what)
    rpy = _floats(None if origin is None else origin.get("rpy"), 3, (0, 0, 0), what)
    ax = _floats(None if axis is None else axis.get("xyz"), 3, (1, 0, 0), what)
    norm = float(np.linalg.norm(ax))
    kind = el.get("type") or "?"
    if kind in MOVABLE and norm < 1e-12:
        raise UrdfError(f"{what} has a zero axis")

    def num(key: str) -> float | None:
        text = None if limit is None else limit.get(key)
        if text is None:
            return None
        try:
            return float(text)
        except ValueError:
            raise UrdfError(f"{what}: limit {key}={text!r} is not a number") from None

    lower, upper = (num("lower"), num("upper")) if kind == "revolute" else (None, None)
    return Joint(name, kind, str(parent.get("link")), str(child.get("link")),
                 rpy_matrix(rpy), xyz, ax / (norm or 1.0), lower, upper, num("effort"))


def _sphere(link: ET.Element | None) -> tuple[float, np.ndarray]:
    """Radius and centre of the largest collision sphere of ``link`` (0 and its origin if
    none): the foot point is that centre."""
    best, centre = 0.0, np.zeros(3)
    if link is None:
        return best, centre
    for col in link.findall("collision"):
        sphere = col.find("geometry/sphere")
        if sphere is None:
            continue
        with contextlib.suppress(ValueError):
            radius = float(sphere.get("radius") or 0.0)
            if radius > best:
                origin = col.find("origin")
                best = radius
                centre = _floats(None if origin is None else origin.get("xyz"), 3,
                                 (0, 0, 0), f"link {link.get('name')!r} collision origin")
    return best, centre


def _box(link: ET.Element | None) -> tuple[float, float, float] | None:
    if link is None:
        return None
    for box in link.findall("collision/geometry/box"):
        vals = _floats(box.get("size"), 3, (0, 0, 0), f"link {link.get('name')!r} box")
        return (float(vals[0]), float(vals[1]), float(vals[2]))
    return None


_CACHE: dict[tuple[str, float, tuple[str, ...] | None, tuple[float, ...]], Robot] = {}


class _Tree:
    """A parsed URDF's links and joints, and the way from each link up to the base."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.root, self.lines = _parse(path)
        root = self.root
        urdf_checks.check_xml(root, self.lines, path)
        self.elements = {str(el.get("name")): el for el in root.findall("link")}
        self.links = tuple(self.elements)
        self.joints = {j.name: j for j in (_joint(el, path) for el in root.findall("joint"))}
        if not self.links:
            raise UrdfError(f"URDF file {path} has no <link>")
        self.by_child = {j.child: j for j in self.joints.values()}
        self.children: dict[str, list[Joint]] = {}
        for j in self.joints.values():
            self.children.setdefault(j.parent, []).append(j)
        roots = [name for name in self.links if name not in self.by_child]
        if len(roots) != 1:
            raise UrdfError(f"URDF file {path}: expected one base link, found "
                            f"{roots[:5]}{' ...' * (len(roots) > 5)}")
        self.base = roots[0]
        urdf_checks.check_base(self.elements[self.base], self.lines, path)

    def chain_to(self, link: str) -> list[Joint]:
        """The joints from the base to ``link``, in order."""
        out: list[Joint] = []
        while link in self.by_child:
            j = self.by_child[link]
            out.append(j)
            link = j.parent
            if len(out) > len(self.joints):
                raise UrdfError(f"URDF file {self.path}: the joints form a loop")
        return out[::-1]

    def find_feet(self) -> list[str]:
        """Of the leaf links below each first movable joint, the one with the most movable
        joints on its way (one walk down from the base: linear in the links)."""
        # link -> (first movable joint on its way, movable joints on its way)
        way: dict[str, tuple[str | None, int]] = {self.base: (None, 0)}
        stack = [self.base]
        best: dict[str, tuple[int, int, str]] = {}  # first movable joint -> (n, order, leaf)
        seen: dict[str, int] = {}  # first movable joint -> the first leaf's order
        order = {name: k for k, name in enumerate(self.links)}
        while stack:
            link = stack.pop()
            first, n = way[link]
            below = self.children.get(link, [])
            if not below and first is not None and link != self.base:
                seen[first] = min(seen.get(first, order[link]), order[link])
                old = best.get(first)
                if old is None or n > old[0] or (n == old[0] and order[link] < old[1]):
                    best[first] = (n, order[link], link)
            for j in below:
                if j.child in way:
                    raise UrdfError(f"URDF file {self.path}: the joints form a loop")
                way[j.child] = ((first or j.name) if j.movable else first,
                                n + int(j.movable))
                stack.append(j.child)
        if len(best) > MAX_LEGS:
            raise UrdfError(f"URDF file {self.path}: {len(best)} legs found, at most "
                            f"{MAX_LEGS} are used")
        return [best[f][2] for f in sorted(best, key=lambda f: seen[f])]

    def named_feet(self, feet: Sequence[str]) -> list[str]:
        if len(feet) > MAX_LEGS:
            raise UrdfError(f"URDF file {self.path}: {len(feet)} feet named, at most "
                            f"{MAX_LEGS} are used")
        twice = sorted({f for f in feet if list(feet).count(f) > 1})
        if twice:
            raise UrdfError(f"URDF file {self.path}: foot link {twice[0]!r} is named twice")
        for f in feet:
            if f not in self.links:
                from hpct.backends.registry import did_you_mean

                raise UrdfError(f"URDF file {self.path} has no link {f!r}"
                                f"{did_you_mean(f, list(self.links))}")
        return list(feet)

    def legs(self, foot_links: list[str], base_rpy: Sequence[float]) -> list[Leg]:
        rot = rpy_matrix(base_rpy)
        legs = []
        for f in foot_links:
            radius, centre = _sphere(self.elements.get(f))
            chain = Chain(self.chain_to(f), rot, centre)
            if chain.n < 2:
                raise UrdfError(f"URDF file {self.path}: the leg to foot link {f!r} has "
                                f"{chain.n} movable joint{'s' * (chain.n != 1)} "
                                f"({', '.join(j.name for j in chain.movable) or 'none'}); "
                                "a leg needs at least two")
            legs.append(Leg(f, chain, radius))
        if len(legs) < 3:
            raise UrdfError(f"URDF file {self.path}: found {len(legs)} legs, at least three "
                            "needed")
        counts = {leg.chain.n for leg in legs}
        if len(counts) != 1:
            raise UrdfError(f"URDF file {self.path}: legs with different numbers of joints "
                            f"({sorted(counts)})")
        return legs

    def mass(self) -> float:
        mass = 0.0
        for el in self.root.findall("link/inertial/mass"):
            try:
                mass += float(el.get("value") or 0.0)
            except ValueError:
                raise UrdfError(f"URDF file {self.path}: mass {el.get('value')!r} is not a "
                                "number") from None
        return mass


def check(robot: Robot) -> None:
    """Checks of a parsed robot before it is used (none yet): the place for the input
    validation of issue 29 (limits, inertias, masses); raise :class:`UrdfError`."""


def load(path: str, feet: Sequence[str] | None = None,
         base_rpy: Sequence[float] = (0.0, 0.0, 0.0)) -> Robot:
    """Parse ``path`` and find its legs (``feet`` names the foot links in leg order)."""
    try:
        stamp = os.path.getmtime(path)
    except OSError:
        stamp = -1.0
    key = (path, stamp, None if feet is None else tuple(feet), tuple(base_rpy))
    if key in _CACHE:
        return _CACHE[key]
    tree = _Tree(path)
    legs = tree.legs(tree.find_feet() if feet is None else tree.named_feet(feet), base_rpy)
    if feet is None:
        legs = _numbered(legs)
    mass = tree.mass()
    robot = Robot(path, tree.root.get("name") or "", tree.base, tree.links, tree.joints,
                  tuple(legs), _box(tree.elements.get(tree.base)), mass)
    check(robot)
    _CACHE[key] = robot
    return robot


def _numbered(legs: list[Leg]) -> list[Leg]:
    """Front pair first; in each pair, left (y > 0) before right."""
    def hip(leg: Leg) -> Vec:
        return leg.chain.frames([0.0] * leg.chain.n)[0][0][0]

    ordered = sorted(legs, key=lambda leg: -float(hip(leg)[0]))
    out: list[Leg] = []
    for k in range(0, len(ordered), 2):
        pair = ordered[k:k + 2]
        out += sorted(pair, key=lambda leg: -float(hip(leg)[1]))
    return out
