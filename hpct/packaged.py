"""The configs, sweep files and tune files shipped with hpct, found by name.

They are package data: ``hpct/configs``, ``hpct/sweeps``, ``hpct/tunes`` and ``hpct/schema``
(in a checkout, symlinks to the top-level folders of the same names, which stay the single
source). A name is a file's stem, optionally prefixed ``hpct:`` (``quadruped``,
``hpct:quadruped``); a path to an existing file always wins over a packaged file of the
same name, and ``hpct:`` asks for the packaged file only.
"""

from __future__ import annotations

import fnmatch
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Literal

from hpct.config.errors import ConfigError, Problem
from hpct.suggest import did_you_mean

Kind = Literal["configs", "sweeps", "tunes"]
PREFIX = "hpct:"
_HERE = Path(__file__).parent
_SUFFIXES = (".yaml", ".yml")
_GLOB = re.compile(r"[*?\[]")


def folder(kind: Kind = "configs") -> Path:
    """Where the packaged files of ``kind`` are (symlinks resolved)."""
    return (_HERE / kind).resolve()


def names(kind: Kind = "configs") -> list[str]:
    """The packaged names of ``kind``, sorted."""
    return sorted(p.stem for p in folder(kind).glob("*.yaml"))


def find(name: str, kind: Kind = "configs") -> Path | None:
    """The packaged file called ``name`` (a stem, ``.yaml`` allowed), or None."""
    stem = _stem(name)
    path = folder(kind) / f"{stem}.yaml"
    return path if stem and "/" not in stem and path.is_file() else None


def summary(path: Path) -> str:
    """The first sentence of a file's ``description:`` (or '')."""
    import yaml

    try:
        data = yaml.load(path.read_text(encoding="utf-8"),
                         Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except (OSError, yaml.YAMLError):
        return ""
    text = " ".join(str(data.get("description") or "").split()) if isinstance(data, dict) else ""
    first = re.split(r"(?<=[a-z0-9)])\.\s", text, maxsplit=1)[0].rstrip(".")
    return f"{first}." if first else ""


def resolve(target: str | Path, kinds: Sequence[Kind] = ("configs",)) -> Path:
    """The file ``target`` means: itself if it exists, else the packaged file of that name.

    Raises :class:`ConfigError` (one line, with a "did you mean") for a name that is
    neither. A path that does not exist is returned as it is (the loader reports it),
    unless a packaged file has its stem: then the error says so.
    """
    text = str(target)
    if not text.startswith(PREFIX) and Path(text).exists():
        return Path(text)
    if is_name(text):
        for kind in kinds:
            found = find(text.removeprefix(PREFIX), kind)
            if found is not None:
                return found
        raise _unknown(text, kinds)
    hint = next((f"{PREFIX}{_stem(Path(text).name)}" for kind in kinds
                 if find(Path(text).name, kind) is not None), None)
    if hint is not None:
        raise ConfigError([Problem(text, 1, 1, "", "cannot read: No such file or directory "
                                   f"(a packaged file has this name: {hint})")])
    return Path(text)


def resolve_all(targets: Sequence[str | Path], kinds: Sequence[Kind] = ("configs",)
                ) -> list[Path]:
    """Like :func:`resolve` for each target; a name with ``* ? [`` (``hpct:*``,
    ``'quadruped*'``) that is not a file stands for every packaged name it matches."""
    paths: list[Path] = []
    for target in targets:
        text = str(target)
        if is_name(text) and _GLOB.search(text) and not Path(text).exists():
            pattern = _stem(text.removeprefix(PREFIX))
            matched = [p for kind in kinds for n in names(kind)
                       if fnmatch.fnmatchcase(n, pattern) and (p := find(n, kind))]
            if not matched:
                raise _unknown(text, kinds)
            paths += matched
        else:
            paths.append(resolve(text, kinds))
    return paths


def _stem(name: str) -> str:
    for suffix in _SUFFIXES:
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return name


def is_name(text: str) -> bool:
    """``hpct:X``, or a bare word without a directory part."""
    return text.startswith(PREFIX) or ("/" not in text and "\\" not in text and bool(text))


def _unknown(text: str, kinds: Sequence[Kind]) -> ConfigError:
    known = [n for kind in kinds for n in names(kind)]
    what = " or ".join(k[:-1] for k in kinds)
    message = (f"no such file, and no packaged {what} of that name"
               f"{did_you_mean(_stem(text.removeprefix(PREFIX)), known)}; "
               f"`hpct list --configs` lists them")
    return ConfigError([Problem(text, 1, 1, "", message)])
