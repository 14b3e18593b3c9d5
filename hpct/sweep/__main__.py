"""``python -m hpct.sweep sweep ...`` / ``python -m hpct.sweep results ...`` without the
full hpct CLI (used by the tests to run a sweep as a separate process)."""

from __future__ import annotations

import typer

from hpct.sweep.commands import register

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False)
register(app)

if __name__ == "__main__":
    app()
