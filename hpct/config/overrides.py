"""``--set PATH=VALUE`` overrides on raw config data.

PATH is dotted; list items are addressed by index or by their ``name``; a mapping key
that itself contains dots (``cart.force``) is matched whole. Below ``plant.params`` a
missing mapping is made (``plant.params.world.start_yaw=1`` on a config without
``world:``): the plant's parameters are checked where they are validated. VALUE is parsed as YAML
(safely), so ``2``, ``[1, 2]`` and ``{kp: 3}`` all work.
"""

from __future__ import annotations

from typing import Any

from hpct.config.errors import Loc
from hpct.suggest import did_you_mean


class OverrideError(ValueError):
    def __init__(self, index: int, path: str, message: str) -> None:
        self.index, self.path, self.message = index, path, message
        super().__init__(f"--set {path}: {message}")


MAX_SEGMENTS = 100  # a config nests fewer than 10 deep (and the reader stops at 100)


def shorten(text: str, most: int = 60) -> str:
    """``text``, cut to ``most`` characters (with an ellipsis) for a one-line message."""
    return text if len(text) <= most else text[:most - 3] + "..."


def parse_override(text: str, index: int = 1) -> tuple[list[str], Any]:
    path, sep, raw = text.partition("=")
    path = path.strip()
    if not sep or not path:
        raise OverrideError(index, shorten(text), "expected PATH=VALUE")
    if path.count(".") >= MAX_SEGMENTS:
        raise OverrideError(index, shorten(path), f"a path of {path.count('.') + 1} "
                            f"segments; a config nests at most {MAX_SEGMENTS} deep")
    if not raw.strip():
        return path.split("."), ""
    from hpct.config.errors import ConfigError
    from hpct.config.yaml_doc import parse_yaml

    try:  # the config reader: safe, guarded against bombs and deep nesting
        value = parse_yaml(raw, "--set").data
    except ConfigError as exc:
        what = exc.problems[0].message.removeprefix("YAML: ")
        shown = raw.strip() if len(raw.strip()) < 60 else raw.strip()[:57] + "..."
        raise OverrideError(index, path, f"value {shown!r} is not valid YAML: {what}") \
            from None
    return path.split("."), value


def locate(data: Any, segments: list[str]) -> tuple[Loc, Any, str | int]:
    """Walk to the parent of the final segment; returns (loc of parent, parent, key)."""
    loc: list[str | int] = []
    cur = data
    i = 0
    while True:
        remaining = segments[i:]
        if isinstance(cur, dict):  # the longest key here that the path spells
            dots = max((k.count(".") for k in cur if isinstance(k, str)), default=0)
            width = next((w for w in range(min(len(remaining), dots + 1), 0, -1)
                          if ".".join(remaining[:w]) in cur), 1)
            key: str | int = ".".join(remaining[:width])
        elif isinstance(cur, list):
            key = _list_index(cur, remaining[0])
            width = 1
        else:
            raise KeyError(f"{'.'.join(segments[:i]) or 'the config'} is not a mapping or list")
        if i + width >= len(segments):
            return tuple(loc), cur, key
        if isinstance(cur, dict) and key not in cur and loc[:2] == ["plant", "params"]:
            cur[key] = {}  # a parameter group the config leaves at its defaults: the
            # plant's parameter model checks (and locates) every key set in it
        if isinstance(cur, dict) and key not in cur:
            hint = did_you_mean(str(key), [str(k) for k in cur])
            raise KeyError(f"no key {shorten(str(key))!r} under "
                           f"{shorten('.'.join(map(str, loc))) or 'the top level'}{hint}")
        loc.append(key)
        cur = cur[key]
        i += width


def _list_index(items: list[Any], segment: str) -> int:
    if segment.lstrip("-").isdigit():
        idx = int(segment)
        if not -len(items) <= idx < len(items):
            raise KeyError(f"index {idx} out of range (list has {len(items)} items)")
        return idx % len(items)
    for idx, item in enumerate(items):
        if isinstance(item, dict) and item.get("name") == segment:
            return idx
    names = [str(x.get("name")) for x in items if isinstance(x, dict) and "name" in x]
    raise KeyError(f"no item named {segment!r} (names: {', '.join(names) or 'none'})")


def apply_overrides(data: Any, overrides: list[str]) -> dict[Loc, tuple[int, str]]:
    """Apply in order; returns the loc of each set value -> (argument number, text)."""
    done: dict[Loc, tuple[int, str]] = {}
    for index, text in enumerate(overrides, start=1):
        segments, value = parse_override(text, index)
        try:
            parent_loc, parent, key = locate(data, segments)
        except KeyError as exc:
            raise OverrideError(index, shorten(".".join(segments)),
                                str(exc.args[0])) from None
        if isinstance(parent, list):
            assert isinstance(key, int)
            parent[key] = value
        else:
            parent[key] = value
        done[(*parent_loc, key)] = (index, text)
    return done
