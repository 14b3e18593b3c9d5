"""The ``hpct`` typer app and the registration of each command module.

Exit codes: 0 ok; 1 an expectation failed, a run diverged or failed mid-run
(``status: error``); 2 bad input (one line per problem as ``FILE:LINE:COL: path: message``,
no traceback); 130 interrupted (Ctrl-C: what was simulated is still summarised and written).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Annotated, Any

import typer
import typer.core

from hpct import __version__
from hpct.cli.analyze import analyze
from hpct.cli.common import BAD_INPUT, INTERRUPTED, OK, err, out
from hpct.cli.compare import compare
from hpct.cli.config import config
from hpct.cli.diagram import diagram
from hpct.cli.listing import list_, schema
from hpct.cli.report import plot, report_cmd
from hpct.cli.run import run
from hpct.cli.sweep import results, sweep
from hpct.cli.tune import tune
from hpct.cli.validate import validate


class _OneLineUsageErrors(typer.core.TyperGroup):
    """Command-line mistakes (an unknown option, a bad or missing value) as one located line,
    ``--option:1:1: message``, exit 2, like every other refusal; help is still help."""

    def main(self, args: Sequence[str] | None = None, prog_name: str | None = None,
             complete_var: str | None = None, standalone_mode: bool = True,
             windows_expand_args: bool = True, **kwargs: Any) -> Any:
        kwargs["windows_expand_args"] = windows_expand_args
        errors: Any = getattr(getattr(typer.core, "_click", None), "exceptions", None)
        if errors is None:  # pragma: no cover - a typer without its own click: click's
            import importlib

            errors = importlib.import_module("click.exceptions")
        if not standalone_mode:
            return super().main(args=args, prog_name=prog_name, complete_var=complete_var,
                                standalone_mode=False, **kwargs)
        try:
            code = super().main(args=args, prog_name=prog_name, complete_var=complete_var,
                                standalone_mode=False, **kwargs)
        except errors.NoArgsIsHelpError as exc:
            exc.show()
            sys.exit(exc.exit_code)
        except errors.UsageError as exc:
            err.print(_usage_line(exc), markup=False, highlight=False, soft_wrap=True)
            sys.exit(BAD_INPUT)
        except errors.ClickException as exc:
            exc.show()
            sys.exit(exc.exit_code)
        except typer.Abort:
            sys.exit(INTERRUPTED)
        sys.exit(code if isinstance(code, int) else OK)


def _usage_line(exc: Any) -> str:
    """``WHERE:1:1: message (see hpct CMD --help)``, WHERE the option or argument at fault."""
    param = getattr(exc, "param", None)
    where = getattr(exc, "option_name", None)
    if where is None and param is not None:
        opts = getattr(param, "opts", None) or []
        where = opts[0] if opts and opts[0].startswith("-") else str(param.name or "").upper()
    command = exc.ctx.command_path if exc.ctx is not None else "hpct"
    message = exc.format_message().replace("\n", " ")
    return f"{where or command}:1:1: {message} (see {command} --help)"


app = typer.Typer(
    cls=_OneLineUsageErrors,
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Hierarchical Perceptual Control Theory experiments: run, validate, analyse.",
)


def _version(value: bool) -> None:
    if value:
        out.print(f"hpct {__version__}")
        raise typer.Exit(OK)


@app.callback()
def main(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="show version")
    ] = False,
) -> None:
    """hpct: perceptual control hierarchies declared in YAML, on real physics engines."""


# One line per command, in the order `hpct --help` lists them.
app.command()(run)
app.command()(validate)
app.command(name="config")(config)
app.command()(schema)
app.command(name="list")(list_)
app.command()(analyze)
app.command()(compare)
app.command(name="report")(report_cmd)
app.command()(plot)
app.command()(diagram)
app.command(name="sweep")(sweep)
app.command(name="results")(results)
app.command(name="tune")(tune)
