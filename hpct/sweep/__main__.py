"""``python -m hpct.sweep sweep ...`` / ``python -m hpct.sweep results ...``: the same
commands as ``hpct sweep`` and ``hpct results`` (used by the tests to run a sweep as a
separate process). An entry point, like :mod:`hpct.__main__`: it may import the CLI."""

from __future__ import annotations

import typer

from hpct.cli import sweep as commands

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False)
app.command(name="sweep")(commands.sweep)
app.command(name="results")(commands.results)

if __name__ == "__main__":
    app()
