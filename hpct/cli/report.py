"""``hpct report`` and ``hpct plot``: a run folder's page and traces made again, without
re-running."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from hpct.cli.common import SetOpt, bad_input, check_target, out, report
from hpct.config.errors import ConfigError


def report_cmd(
    directory: Annotated[Path, typer.Argument(help="a folder written by run --report or --out")],
    config: Annotated[
        Path | None, typer.Option(help="the run's config (needed for an --out folder)")
    ] = None,
    set_: SetOpt = None,
    seed: Annotated[int | None, typer.Option(help="the run's seed (default: metrics.json's)")]
    = None,
) -> None:
    """Make DIR/report.html again from DIR's metrics.json, trace and run.json."""
    from hpct.viz.report import remake

    try:
        page = remake(directory, config, set_ or [], seed)
    except ConfigError as exc:
        raise report(exc) from None
    except FileNotFoundError as exc:
        raise bad_input(f"{directory}:1:1: no {exc.filename} (a folder written by run --out "
                        "or --report has it)" if exc.filename
                        else f"{directory}:1:1: {exc}") from None
    except (OSError, ValueError, KeyError) as exc:
        raise bad_input(f"{directory}:1:1: cannot make the report: {exc}") from None
    out.print(f"wrote {page}", markup=False, highlight=False, soft_wrap=True)


def plot(
    directory: Annotated[Path, typer.Argument(help="a folder written by run --out or --report")],
    output: Annotated[Path | None, typer.Option("-o", "--output", help="FILE.png, .svg or "
                                                ".pdf (default DIR/plot.png)")] = None,
    controllers: Annotated[
        str | None, typer.Option(help="comma-separated controllers or levels (default all)")
    ] = None,
    signals: Annotated[
        str, typer.Option(help="comma-separated: perception, reference, output")
    ] = "perception,reference",
    start: Annotated[float | None, typer.Option("--from", help="start time (s)")] = None,
    stop: Annotated[float | None, typer.Option("--to", help="end time (s)")] = None,
) -> None:
    """Draw the traces of an existing run folder again, without re-running it."""
    from hpct.viz.plots import SIGNALS, plot_folder

    chosen = [s.strip() for s in signals.split(",") if s.strip()]
    unknown = [s for s in chosen if s not in SIGNALS]
    if unknown or not chosen:
        raise bad_input(f"--signals:1:1: unknown signal(s) {', '.join(unknown) or '(none)'}; "
                        f"choose from {', '.join(SIGNALS)}")
    if start is not None and stop is not None and stop <= start:
        raise bad_input(f"--to:1:1: the end ({stop:g} s) must come after the start ({start:g} s)")
    target = output or directory / "plot.png"
    from hpct.viz.report import trace_file

    if not trace_file(directory).is_file():
        raise bad_input(f"{directory}:1:1: no trace.csv or trace.npz here (write one with "
                        "run --out DIR or --report DIR)")
    check_target("-o", target)
    names = None if controllers is None else [c.strip() for c in controllers.split(",")
                                              if c.strip()]
    try:
        plot_folder(directory, target, names, chosen, (start, stop))
    except ValueError as exc:
        raise bad_input(f"--controllers:1:1: {exc}") from None
    except OSError as exc:
        raise bad_input(f"-o:1:1: cannot write {target}: {exc.strerror}") from None
    out.print(f"wrote {target}", markup=False, highlight=False, soft_wrap=True)


