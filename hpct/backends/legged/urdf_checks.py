"""The numbers, names and files of a URDF checked before it is used (issue 29).

Each problem is a :class:`UrdfError` (also importable from ``urdf_model``) naming the file, the
line of the element and the element: masses and inertias finite and not negative (the
base's mass above zero, else Bullet fixes the base in the air), joint limits finite with
``lower <= upper``, efforts above zero and velocities not negative, geometry sizes finite
and not negative, origins three finite numbers, link and joint names unique, each link the
child of one joint at most, and every mesh file present where Bullet looks for it.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterator

MOVABLE = ("revolute", "continuous")  # the joint types a leg's joints may be


class UrdfError(ValueError):
    """The URDF cannot be used: missing, malformed, or its legs do not fit."""


Lines = dict[int, int]
# geometry element -> its size attributes and how many numbers each holds
SIZES = {"box": (("size", 3),), "sphere": (("radius", 1),),
         "cylinder": (("radius", 1), ("length", 1)), "capsule": (("radius", 1), ("length", 1))}
INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
MESH_TYPES = (".obj", ".stl", ".dae")


def _where(path: str, el: ET.Element, lines: Lines, what: str) -> str:
    line = lines.get(id(el))
    return f"URDF file {path}{'' if line is None else f':{line}'}: {what}"


def _numbers(text: str | None, n: int) -> list[float] | None:
    """``n`` finite numbers, or None."""
    try:
        vals = [float(v) for v in (text or "").split()]
    except ValueError:
        return None
    return vals if len(vals) == n and all(math.isfinite(v) for v in vals) else None


def _named(root: ET.Element, tag: str) -> Iterator[tuple[ET.Element, str]]:
    for el in root.findall(tag):
        yield el, f"{tag} {el.get('name') or '?'!r}"


def check_xml(root: ET.Element, lines: Lines, path: str) -> None:
    """Every check that needs only the XML; raise :class:`UrdfError` at the first
    problem."""
    _names(root, lines, path)
    for el, what in _named(root, "link"):
        _inertial(el, lines, path, what)
        for geometry in el.findall("visual/geometry") + el.findall("collision/geometry"):
            _geometry(geometry, lines, path, what)
        for origin in el.findall("*/origin"):
            _origin(origin, lines, path, what)
    for el, what in _named(root, "joint"):
        _limit(el, lines, path, what)
    check_meshes(root, lines, path)


def _names(root: ET.Element, lines: Lines, path: str) -> None:
    for tag in ("link", "joint"):
        seen: set[str] = set()
        for el in root.findall(tag):
            name = el.get("name")
            if not name:
                raise UrdfError(_where(path, el, lines, f"a <{tag}> without a name"))
            if name in seen:
                raise UrdfError(_where(path, el, lines, f"{tag} {name!r} is named twice"))
            seen.add(name)
    parent: dict[str, str] = {}
    for el, what in _named(root, "joint"):
        child = el.find("child")
        link = None if child is None else child.get("link")
        if link is not None and link in parent:
            raise UrdfError(_where(path, el, lines, f"link {link!r} is the child of "
                                   f"{what} and of joint {parent[link]!r}"))
        if link is not None:
            parent[link] = str(el.get("name"))


def _value(el: ET.Element, key: str, lines: Lines, path: str, what: str) -> float | None:
    text = el.get(key)
    if text is None:
        return None
    vals = _numbers(text, 1)
    if vals is None:
        raise UrdfError(_where(path, el, lines, f"{what}: {el.tag} {key}={text!r} is not a "
                               "finite number"))
    return vals[0]


def _inertial(link: ET.Element, lines: Lines, path: str, what: str) -> None:
    mass = link.find("inertial/mass")
    if mass is not None:
        value = _value(mass, "value", lines, path, what)
        if value is not None and value < 0:
            raise UrdfError(_where(path, mass, lines, f"{what}: mass {value:g} is negative"))
    inertia = link.find("inertial/inertia")
    if inertia is None:
        return
    for key in INERTIA:
        value = _value(inertia, key, lines, path, what)
        if value is not None and key in ("ixx", "iyy", "izz") and value < 0:
            raise UrdfError(_where(path, inertia, lines,
                                   f"{what}: inertia {key}={value:g} is negative"))


def check_base(base: ET.Element, lines: Lines, path: str) -> None:
    """The base needs a mass above zero: Bullet fixes a massless base where it starts."""
    mass = base.find("inertial/mass")
    value = None if mass is None else _value(mass, "value", lines, path, "base")
    if value is None or value <= 0:
        raise UrdfError(_where(path, base if mass is None else mass, lines,
                               f"base link {base.get('name')!r} has "
                               f"{'no mass' if value is None else f'mass {value:g}'}; a "
                               "robot that moves needs a base mass above zero"))


def _geometry(geometry: ET.Element, lines: Lines, path: str, what: str) -> None:
    for shape in geometry:
        for key, n in SIZES.get(shape.tag, ()):
            text = shape.get(key)
            vals = None if text is None else _numbers(text, n)
            if vals is None or min(vals) < 0:
                raise UrdfError(_where(path, shape, lines, f"{what}: {shape.tag} "
                                       f"{key}={text!r} is not {n} finite number"
                                       f"{'s' * (n > 1)}, none negative"))
        if shape.tag == "mesh" and shape.get("scale") is not None:
            vals = _numbers(shape.get("scale"), 3)
            if vals is None or 0 in vals:
                raise UrdfError(_where(path, shape, lines, f"{what}: mesh scale="
                                       f"{shape.get('scale')!r} is not 3 finite numbers, "
                                       "none zero"))


def _origin(origin: ET.Element, lines: Lines, path: str, what: str) -> None:
    for key in ("xyz", "rpy"):
        text = origin.get(key)
        if text is not None and _numbers(text, 3) is None:
            raise UrdfError(_where(path, origin, lines, f"{what}: origin {key}={text!r} is "
                                   "not 3 finite numbers"))


def _limit(joint: ET.Element, lines: Lines, path: str, what: str) -> None:
    limit = joint.find("limit")
    if limit is None:
        return
    lower, upper, effort, velocity = (_value(limit, key, lines, path, what)
                                      for key in ("lower", "upper", "effort", "velocity"))
    if lower is not None and upper is not None and lower > upper:
        raise UrdfError(_where(path, limit, lines, f"{what}: limit lower={lower:g} is above "
                               f"upper={upper:g}"))
    if effort is not None and (effort < 0 or (effort == 0 and joint.get("type") in MOVABLE)):
        raise UrdfError(_where(path, limit, lines, f"{what}: limit effort={effort:g}; a "
                               "driven joint needs an effort above zero (leave it out to "
                               "use torque_limit)"))
    if velocity is not None and velocity < 0:
        raise UrdfError(_where(path, limit, lines, f"{what}: limit velocity={velocity:g} "
                               "is negative"))


def mesh_candidates(filename: str, urdf_dir: str) -> list[str]:
    """Where Bullet's URDF importer looks for a mesh: ``package://`` and ``model://``
    dropped, then the name under the URDF's folder and up to five folders above it."""
    for prefix in ("package://", "model://", "file://"):
        if filename.startswith(prefix):
            filename = filename[len(prefix):]
            break
    if os.path.isabs(filename):
        return [filename]
    return [os.path.normpath(os.path.join(urdf_dir, "../" * up, filename))
            for up in range(6)]


def check_meshes(root: ET.Element, lines: Lines, path: str) -> None:
    """Every mesh a link names is a file Bullet can find and read (by its suffix)."""
    folder = os.path.dirname(os.path.abspath(path))
    for link, what in _named(root, "link"):
        for mesh in link.iter("mesh"):
            name = mesh.get("filename") or ""
            if not name.lower().endswith(MESH_TYPES):
                raise UrdfError(_where(path, mesh, lines, f"{what}: mesh {name!r} is not a "
                                       f"{', '.join(MESH_TYPES)} file"))
            if not any(os.path.isfile(c) for c in mesh_candidates(name, folder)):
                raise UrdfError(_where(path, mesh, lines, f"{what}: mesh file {name!r} not "
                                       f"found (looked in {folder} and the folders above)"))
