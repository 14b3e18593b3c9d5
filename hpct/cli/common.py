"""What every command module shares: the consoles, the exit codes, the ``--set`` option,
and the one-line refusals (``WHERE:LINE:COL: message``, exit 2)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from hpct.config.errors import ConfigError
from hpct.console import LazyConsole
from hpct.sweep.errors import SweepError

out = LazyConsole(emoji=False)
err = LazyConsole(stderr=True, emoji=False)
# what `hpct sweep`, `results` and `tune` print (rich's defaults, as they always had)
sweep_out = LazyConsole()
sweep_err = LazyConsole(stderr=True)

OK, FAILED, BAD_INPUT, INTERRUPTED = 0, 1, 2, 130

CONFIG_HELP = "experiment YAML file, or a packaged config's name (`hpct list --configs`)"
SetOpt = Annotated[
    list[str] | None,
    typer.Option("--set", "-s", help="override PATH=VALUE (VALUE is YAML); repeatable"),
]

# the options that sweep and tune share
FixedSetOpt = Annotated[
    list[str] | None,
    typer.Option("--set", "-s", help="fixed override PATH=VALUE for every run"),
]
ExecutorOpt = Annotated[str, typer.Option(help="local | ray")]
AddressOpt = Annotated[
    str | None, typer.Option(help="ray: address of an existing cluster (or 'auto')")
]


def resolve(config: Path) -> Path:
    """A file path as given, or the packaged config it names (ConfigError if neither)."""
    from hpct.packaged import resolve as resolve_packaged

    return resolve_packaged(config)


def bad_input(message: str) -> typer.Exit:
    err.print(message, markup=False, highlight=False, soft_wrap=True)
    return typer.Exit(BAD_INPUT)


def report(exc: ConfigError) -> typer.Exit:
    for problem in exc.problems:
        err.print(str(problem), markup=False, highlight=False, soft_wrap=True)
    return typer.Exit(BAD_INPUT)


def check_target(option: str, target: Path) -> None:
    """Refuse an output file that is a directory or sits in a folder we cannot write."""
    from hpct.atomic import check_writable

    if target.is_dir():
        raise bad_input(f"{option}:1:1: {target} is a directory")
    problem = check_writable(target.parent)
    if problem is not None:
        raise bad_input(f"{option}:1:1: {problem}")


def fmt(value: Any) -> str:
    from hpct.viz import cell

    return cell(value, digits=4)


def bad_sweep(exc: SweepError, where: str) -> typer.Exit:
    """A sweep or study's bad input as one located line (``where`` when the error has no
    place of its own), exit 2."""
    sweep_err.print(str(exc.at(where)), markup=False, highlight=False, soft_wrap=True)
    return typer.Exit(BAD_INPUT)


def print_table(table: Any) -> None:
    """Full width when piped (logs, files); the terminal's width otherwise."""
    from rich.console import Console

    (sweep_out if sweep_out.is_terminal else Console(width=240)).print(table)
