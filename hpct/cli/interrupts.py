"""Ctrl-C while ``hpct run`` runs: the first press ends the run as ``interrupted`` (what
was simulated is kept, summarised and written); further presses within :data:`GRACE`
seconds of it count as the same press, so a double tap still gets its results; a press
after that stops the command at once (the files already written are whole)."""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
import time
from collections.abc import Iterator
from types import FrameType

GRACE = 2.0  # s after the first Ctrl-C during which another one is taken as the same


@contextlib.contextmanager
def one_press_in(grace: float = GRACE) -> Iterator[None]:
    """Within the block, a Ctrl-C raises KeyboardInterrupt once; another within ``grace``
    seconds is reported on stderr and ignored, a later one raises again."""
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers belong to the main thread
        return
    first: list[float] = []

    def pressed(signum: int, frame: FrameType | None) -> None:
        now = time.monotonic()
        if not first:
            first.append(now)
            raise KeyboardInterrupt
        if now - first[0] >= grace:
            raise KeyboardInterrupt
        if len(first) == 1:  # said once
            first.append(now)
            sys.stderr.write(f"hpct: Ctrl-C again: the results of what was simulated are "
                             f"still being written (a Ctrl-C {grace:g} s after the first "
                             "stops at once)\n")
            sys.stderr.flush()

    previous = signal.signal(signal.SIGINT, pressed)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
