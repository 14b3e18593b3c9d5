"""Files written atomically: to a temporary name beside the target, then renamed over it,
so a reader (or a second Ctrl-C) never sees a half-written file: the target is either the
old file, absent, or complete."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(target: str | Path) -> Iterator[Path]:
    """Yield a temporary path (same folder and suffix) to write; on success it replaces
    ``target``, on any exception (KeyboardInterrupt included) it is removed."""
    target = Path(target)
    fd, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=f".tmp{target.suffix}",
                                dir=target.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())  # as a plain open() would have made it
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def write_text(target: str | Path, text: str) -> None:
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_bytes(target: str | Path, data: bytes) -> None:
    """Write ``data`` atomically (the file is complete or not there)."""
    with atomic_path(target) as tmp:
        tmp.write_bytes(data)


def json_default(value: object) -> object:
    """``json.dumps(default=...)`` for numpy scalars in metrics."""
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def clear_outputs(directory: Path, names: tuple[str, ...], writer: str) -> str | None:
    """Why ``directory`` cannot take the files ``names`` (not writable, or a folder where a
    file goes), or None once the old files of those names are removed, so none is left
    from a previous run beside the new ones. ``writer`` names who writes them."""
    problem = check_writable(directory)
    if problem is not None:
        return problem
    for name in names:
        target = directory / name
        if target.is_dir():
            return f"{target} is a directory; the {writer} writes a file there"
        target.unlink(missing_ok=True)
    return None


def check_writable(directory: Path) -> str | None:
    """Why files cannot be written in ``directory`` (made if missing), or None."""
    if directory.exists() and not directory.is_dir():
        return f"{directory} is a file, not a directory"
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=".hpct-write-test.", dir=directory)
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        return f"cannot write in {directory}: {exc.strerror or exc}"
    return None
