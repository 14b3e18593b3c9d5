"""``hpct diagram``: the hierarchy drawn with graphviz (or its DOT source)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from hpct.cli.common import (
    CONFIG_HELP,
    FAILED,
    SetOpt,
    bad_input,
    check_target,
    err,
    out,
    report,
    resolve,
)
from hpct.config.errors import ConfigError


def diagram(
    config: Annotated[Path, typer.Argument(help=CONFIG_HELP)],
    output: Annotated[
        Path, typer.Option("-o", "--output", help="FILE.svg, .png or .pdf (graphviz's dot); "
                           ".dot or .gv: the DOT source (no dot needed)")
    ],
    set_: SetOpt = None,
) -> None:
    """Draw the hierarchy: controllers per level, linkages, drives, actuators."""
    from hpct.config.loader import load_config
    from hpct.viz import diagram as dg

    suffix = output.suffix.lower()
    if suffix not in (*dg.FORMATS, *dg.SOURCE_SUFFIXES):
        raise bad_input(f"-o:1:1: unknown diagram format {suffix or '(none)'!r}; use "
                        + ", ".join((*dg.FORMATS, *dg.SOURCE_SUFFIXES)))
    try:
        _, resolved = load_config(resolve(config), set_ or [])
    except ConfigError as exc:
        raise report(exc) from None
    check_target("-o", output)
    try:
        dg.write(resolved, output)
    except dg.DiagramError as exc:
        err.print(f"hpct diagram: {exc}", markup=False, highlight=False, soft_wrap=True)
        raise typer.Exit(FAILED) from None
    except OSError as exc:
        raise bad_input(f"-o:1:1: cannot write {output}: {exc.strerror}") from None
    out.print(f"wrote {output}", markup=False, highlight=False)


