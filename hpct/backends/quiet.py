"""pybullet's banner kept out of hpct's output (issue 29, item 17).

pybullet's C code prints ``pybullet build time: ...`` when it is imported and ``argv[0]=``
on every new connection, straight to the process's file descriptors 1 and 2: Python's
``sys.stdout`` never sees them. :func:`quiet_engine` points both descriptors at a temporary
file around such a call, then writes to stderr whatever the engine printed except those
banner lines: a real engine error or warning still shows.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import re
import sys
import tempfile
from collections.abc import Iterator

BANNER = re.compile(rb"^(pybullet build time: .*|argv\[0\]=.*)$")


def _flush_c_streams() -> None:
    with contextlib.suppress(OSError, AttributeError, TypeError):
        ctypes.CDLL(None).fflush(None)  # what C's stdio still buffers


def _keep(data: bytes) -> bytes:
    lines = data.splitlines(keepends=True)
    return b"".join(line for line in lines if not BANNER.match(line.rstrip(b"\r\n")))


@contextlib.contextmanager
def quiet_engine() -> Iterator[None]:
    """Run the block with fds 1 and 2 captured; afterwards write what was printed, minus
    pybullet's banner lines, to stderr."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(AttributeError, ValueError, OSError):
            stream.flush()
    with tempfile.TemporaryFile() as captured:
        saved = os.dup(1), os.dup(2)
        try:
            os.dup2(captured.fileno(), 1)
            os.dup2(captured.fileno(), 2)
            yield
        finally:
            _flush_c_streams()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            captured.seek(0)
            rest = _keep(captured.read())
            if rest:
                os.write(2, rest)
