"""Terminal output made at first use: importing rich costs some 35 ms of every command's
start-up, and most commands (``hpct analyze``, ``hpct run --json``) never print through it."""

from __future__ import annotations

from typing import Any


class LazyConsole:
    """A ``rich.console.Console(**options)`` created when first used."""

    def __init__(self, **options: Any) -> None:
        self._options = options
        self._console: Any = None

    def __getattr__(self, name: str) -> Any:
        if self._console is None:
            from rich.console import Console

            self._console = Console(**self._options)
        return getattr(self._console, name)


def escape(text: str) -> str:
    """``rich.markup.escape``: ``text`` printed as it is, not read as markup."""
    from rich.markup import escape as rich_escape

    return rich_escape(text)
