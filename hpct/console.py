"""Terminal output made at first use: importing rich costs some 35 ms of every command's
start-up, and most commands (``hpct analyze``, ``hpct run --json``) never print through it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from rich.console import Console


class LazyConsole:
    """A ``rich.console.Console(**options)`` created when first used."""

    def __init__(self, **options: Any) -> None:
        self._options = options
        self._console: Any = None

    @property
    def console(self) -> Console:
        """The console itself (made now if it was not yet), for rich's own classes."""
        if self._console is None:
            from rich.console import Console

            self._console = Console(**self._options)
        return self._console

    def __getattr__(self, name: str) -> Any:
        return getattr(self.console, name)


def escape(text: str) -> str:
    """``rich.markup.escape``: ``text`` printed as it is, not read as markup."""
    from rich.markup import escape as rich_escape

    return rich_escape(text)


def cell(value: object, digits: int = 3) -> str:
    """A value for a table: '-' when missing, floats to ``digits`` significant digits."""
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)
