"""The one error type the sweep CLI turns into a one-line message and exit code 2.

Every message is located like a config problem: ``WHERE: message``, where WHERE is
``FILE:LINE:COL`` (a sweep file's entry, a config's token, ``FILE:1:1`` for a file as a
whole such as a store) or ``--OPTION:N:1`` (the N-th use of a command-line option).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager


class SweepError(ValueError):
    """Bad sweep input: an axis, a sweep file, a store, a metric name."""

    def __init__(self, message: str, where: str = "") -> None:
        super().__init__(f"{where}: {message}" if where else message)
        self.where = where
        self.message = message

    def at(self, where: str) -> SweepError:
        """This error placed at ``where``, unless it already has a place."""
        return self if self.where else SweepError(self.message, where)


def option(name: str, index: int = 1) -> str:
    """The place of the ``index``-th use of a command-line option: ``--grid:2:1``."""
    return f"{name}:{index}:1"


def whole_file(path: object) -> str:
    """The place of a file as a whole: ``PATH:1:1``."""
    return f"{path}:1:1"


@contextmanager
def placed(where: str | Callable[[], str]) -> Iterator[None]:
    """Give any unplaced SweepError raised inside the place ``where``."""
    try:
        yield
    except SweepError as exc:
        if exc.where:
            raise
        raise exc.at(where() if callable(where) else where) from None


def from_problem(problem: object) -> SweepError:
    """A located config problem (``hpct.config.errors.Problem``) as a SweepError."""
    file, line, col = (getattr(problem, k) for k in ("file", "line", "col"))
    where = f"{file}:{line}:{col}"
    return SweepError(str(problem).removeprefix(f"{where}: "), where)
