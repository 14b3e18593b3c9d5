"""Progress of long work (``hpct run``, ``sweep``, ``tune``, ``compare``) on stderr: a bar
with the time left in a terminal; plain lines when stderr is piped or in CI (``CI`` set):
one every :data:`EVERY` seconds (``HPCT_PROGRESS_EVERY`` sets another interval), the first
after that long, so work done sooner prints none, and one at the end if any was printed;
nothing with ``-q``. Lines other than progress (a failed run, a finished trial) go through
:meth:`Progress.say`, above the bar in a terminal."""

from __future__ import annotations

import os
import time
from types import TracebackType
from typing import Any

EVERY = 5.0  # s between plain progress lines


def _duration(seconds: float) -> str:
    """``42 s``, ``3 min 05 s``, ``2 h 07 min``."""
    s = round(seconds)
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


def _interval() -> float:
    try:
        value = float(os.environ.get("HPCT_PROGRESS_EVERY", EVERY))
    except ValueError:
        return EVERY
    return value if value >= 0 else EVERY


def in_terminal(console: Any) -> bool:
    """Whether ``console`` (a rich console) is a terminal a bar can redraw: not piped, not
    in CI."""
    return bool(console.is_terminal) and not os.environ.get("CI")


class Progress:
    """``with Progress(console, "two_level", 12.0, "s sim") as p: p.update(3.0)``.

    ``total`` may be an upper bound (``at_most``): the end line then gives what was done.
    ``digits``: decimals of the completed and total amounts."""

    def __init__(self, console: Any, label: str, total: float, unit: str, *,
                 quiet: bool = False, digits: int = 0, at_most: bool = False,
                 transient: bool = False, every: float | None = None) -> None:
        from hpct.console import LazyConsole

        if isinstance(console, LazyConsole):
            console = console.console  # rich's bar needs the console itself
        self.console, self.label, self.total, self.unit = console, label, float(total), unit
        self.quiet, self.digits, self.at_most = quiet, digits, at_most
        self.every = every if every is not None else _interval()
        self.transient = transient
        self.completed, self.note = 0.0, ""
        self._bar: Any = None
        self._task: Any = None
        self._start = self._last = 0.0
        self._shown: float | None = None  # the amount the last plain line gave

    # ------------------------------------------------------------------ use

    def __enter__(self) -> Progress:
        self._start = self._last = time.monotonic()
        if not self.quiet and in_terminal(self.console):
            self._start_bar()
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if kind is None and self.at_most:
            self.update(self.completed, total=self.completed)  # the bound was not all needed
        if self._bar is not None:
            self._bar.stop()
        elif self._shown is not None and kind is None and self.completed != self._shown:
            self._line()  # the end, after earlier lines

    def update(self, completed: float, note: str | None = None,
               total: float | None = None) -> None:
        """The amount done so far (a short note shown beside it; the total, if it changed)."""
        if total is not None:
            self.total = float(total)
        self.completed = min(float(completed), self.total)
        if note is not None:
            self.note = note
        if self.quiet:
            return
        if self._bar is not None:
            self._bar.update(self._task, completed=self.completed, total=self.total,
                             note=self.note)
        elif time.monotonic() - self._last >= self.every:
            self._line()

    def advance(self, amount: float = 1.0, note: str | None = None) -> None:
        self.update(self.completed + amount, note)

    def say(self, text: str) -> None:
        """A line of its own (``-q`` does not silence it: it is a result, not progress)."""
        target = self._bar.console if self._bar is not None else self.console
        target.print(text, markup=False, highlight=False, soft_wrap=True)

    # ------------------------------------------------------------------ drawing

    def _amount(self, value: float) -> str:
        return f"{value:.{self.digits}f}"

    def _line(self) -> None:
        """One plain progress line (piped stderr, CI)."""
        now = time.monotonic()
        elapsed = now - self._start
        done = self.completed >= self.total
        total = ("at most " if self.at_most and not done else "") + self._amount(self.total)
        share = 100.0 * self.completed / self.total if self.total > 0 else 100.0
        text = f"{self.label}: {self._amount(self.completed)}/{total} {self.unit} " \
               f"({share:.0f}%), {_duration(elapsed)} elapsed"
        if not done:
            left = elapsed * (self.total - self.completed) / self.completed \
                if self.completed > 0 else None
            text += f", {'ETA ?' if left is None else 'ETA ' + _duration(left)}"
        if self.note:
            text += f"; {self.note}"
        self.console.print(text, markup=False, highlight=False, soft_wrap=True)
        self._last, self._shown = now, self.completed

    def _start_bar(self) -> None:
        from rich.markup import escape
        from rich.progress import BarColumn, TextColumn, TimeElapsedColumn, TimeRemainingColumn
        from rich.progress import Progress as Bar

        amount = f"{{task.completed:.{self.digits}f}}/{{task.total:.{self.digits}f}}"
        self._bar = Bar(TextColumn(f"[bold]{escape(self.label)}"), BarColumn(),
                        TextColumn(f"{amount} {escape(self.unit)}"), TimeElapsedColumn(),
                        TextColumn("ETA"), TimeRemainingColumn(),
                        TextColumn("{task.fields[note]}", markup=False),
                        console=self.console, transient=self.transient)
        self._bar.start()
        self._task = self._bar.add_task(self.label, total=self.total, note=self.note)
