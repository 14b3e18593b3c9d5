"""``hpct validate``: check configs without importing an engine."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from hpct.cli.common import BAD_INPUT, OK, SetOpt, err, out, report
from hpct.config.errors import ConfigError


def validate(
    configs: Annotated[
        list[Path],
        typer.Argument(help="experiment YAML files or packaged configs' names ('hpct:*': all)"),
    ],
    set_: SetOpt = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="print problems only")] = False,
    show: Annotated[
        bool, typer.Option("--show", help="print each resolved config (as `hpct config`) and "
                           "its hierarchy: perceptions, linkages, outputs")
    ] = False,
) -> None:
    """Check configs against the schema and the plants' interfaces (no engine imported)."""
    from hpct.config.loader import load_checked
    from hpct.packaged import resolve_all

    try:
        paths = resolve_all(configs)
    except ConfigError as exc:
        raise report(exc) from None
    failed = False
    for path in paths:
        try:
            _, resolved, doc = load_checked(path, set_ or [])
        except ConfigError as exc:
            failed = True
            for problem in exc.problems:
                err.print(str(problem), markup=False, highlight=False, soft_wrap=True)
            continue
        if not quiet:
            n = sum(len(lv.controllers) for lv in resolved.levels)
            out.print(f"{path}: ok ({resolved.spec.key}, {len(resolved.levels)} levels, "
                      f"{n} controllers)", markup=False, highlight=False, soft_wrap=True)
        if show:
            from hpct.config.extends import dump_yaml
            from hpct.config.lint import warnings
            from hpct.viz.hierarchy import show as show_hierarchy

            out.print(dump_yaml(doc.data).rstrip("\n"), markup=False, highlight=False,
                      soft_wrap=True)
            show_hierarchy(resolved, out.console)
            for line in warnings(path, resolved, set_ or []):
                err.print(line, markup=False, highlight=False, soft_wrap=True)
    raise typer.Exit(BAD_INPUT if failed else OK)


