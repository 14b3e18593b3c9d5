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


def check_outputs(directory: Path, names: tuple[str, ...], writer: str) -> str | None:
    """Why ``directory`` cannot take the files ``names`` (not writable, or a folder where a
    file goes), or None. Nothing is removed: a previous run's files stay until
    :meth:`Staging.commit` puts this run's in their place."""
    problem = check_writable(directory)
    if problem is not None:
        return problem
    for name in names:
        target = directory / name
        if target.is_dir():
            return f"{target} is a directory; the {writer} writes a file there"
    return None


class Staging:
    """A run's files for one folder, written into a hidden folder inside it
    (``.hpct-new.*``) and moved into place by :meth:`commit`: the folder keeps a previous
    run's files until this run has files of its own, and then holds this run's only (the
    other files named in ``clears`` go)."""

    def __init__(self, directory: Path, clears: tuple[str, ...], label: str = "") -> None:
        self.directory = directory
        self.clears = clears
        self.label = label  # who writes there, for messages (an option: ``--out``)
        self._stage: Path | None = None

    def path(self, name: str) -> Path:
        """Where to write the file ``name`` now (the hidden folder, made at first use)."""
        if self._stage is None:
            self.directory.mkdir(parents=True, exist_ok=True)
            self._stage = Path(tempfile.mkdtemp(prefix=".hpct-new.", dir=self.directory))
        return self._stage / name

    def target(self, name: str) -> Path:
        """Where the file ``name`` ends up."""
        return self.directory / name

    def commit(self) -> list[str]:
        """Move the complete files written so far into place (each rename atomic) and, if
        there were any, remove the folder's other files named in ``clears``; returns the
        names moved. Without any, the folder is left as it was."""
        moved: list[str] = []
        if self._stage is not None and self._stage.is_dir():
            for path in sorted(self._stage.iterdir()):
                if not path.name.startswith("."):  # a temporary file of an unfinished write
                    os.replace(path, self.directory / path.name)
                    moved.append(path.name)
        if moved:
            for name in self.clears:
                if name not in moved:
                    (self.directory / name).unlink(missing_ok=True)
        self.abandon()
        return moved

    def abandon(self) -> None:
        """Remove the hidden folder and what is in it (the folder itself is untouched)."""
        if self._stage is not None:
            import shutil

            shutil.rmtree(self._stage, ignore_errors=True)
            self._stage = None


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
