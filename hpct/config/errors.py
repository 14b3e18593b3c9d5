"""Config problems reported as ``FILE:LINE:COL: path.to.field: message``."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

Loc = tuple[str | int, ...]


@dataclass(frozen=True)
class Problem:
    file: str
    line: int  # 1-based
    col: int  # 1-based
    path: str
    message: str

    def __str__(self) -> str:
        """One line, whatever the message quotes (line breaks are shown as \\n)."""
        where = f"{_one_line(self.file, 300)}:{self.line}:{self.col}"
        message = _one_line(self.message, 1000)
        return f"{where}: {_one_line(self.path, 120)}: {message}" if self.path \
            else f"{where}: {message}"


def _one_line(text: str, most: int) -> str:
    """``text`` on one line, cut to ``most`` characters (a huge key stays a short line)."""
    text = text if len(text) <= most else text[:most - 3] + "..."
    return text.replace("\r", "\\r").replace("\n", "\\n")


class ConfigError(Exception):
    """One or more problems in a config file; ``str()`` has one line per problem."""

    def __init__(self, problems: Sequence[Problem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


@dataclass(frozen=True)
class Issue:
    """A problem located by its path in the data, before marks turn it into a Problem."""

    loc: Loc
    message: str
    also: tuple[Loc, ...] = ()  # other places that make the problem (a name used twice)


class FieldError(ValueError):
    """A model validator's refusal of one of the model's fields: placed at that field
    (its value, or the ``--set`` that gave it), not at the model as a whole; ``field`` a
    name, or a path of names and list indices below the model."""

    def __init__(self, field: str | tuple[str | int, ...], message: str) -> None:
        super().__init__(message)
        self.field = field


class SemanticError(Exception):
    """Problems found after the schema passed (names, shapes, plant interface)."""

    def __init__(self, issues: Iterable[Issue]) -> None:
        self.issues = list(issues)
        super().__init__("; ".join(i.message for i in self.issues))
