"""``hpct compare``: HPCT beside a conventional baseline on the same plant."""

from __future__ import annotations

import json
import sys
from typing import Annotated

import typer

from hpct.atomic import json_default
from hpct.cli.common import bad_input, fmt, out


def compare(
    topic: Annotated[str, typer.Argument(help="which comparison (see `hpct compare --help`)")],
    as_json: Annotated[bool, typer.Option("--json", help="print JSON rows")] = False,
    quick: Annotated[bool, typer.Option("--quick", help="fewer scenarios or a coarser search")]
    = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress on stderr")] = False,
    markdown: Annotated[bool, typer.Option("--markdown", help="print a markdown table")]
    = False,
) -> None:
    """Side-by-side table of HPCT and a conventional baseline on the same plant."""
    from hpct.baselines import available, load_topic, markdown_table

    topics = available()
    if topic not in topics:
        from hpct.backends.registry import did_you_mean

        raise bad_input(f"TOPIC:1:1: unknown comparison {topic!r}{did_you_mean(topic, topics)}; "
                        f"available: {', '.join(topics) or 'none'}")
    module = load_topic(topic)
    from hpct.cli.common import err
    from hpct.progress import Progress

    with Progress(err, f"compare {topic}", module.runs(quick), "runs", quiet=quiet,
                  at_most=getattr(module, "RUNS_AT_MOST", False)) as bar:
        rows = module.compare(quick=quick, step=bar.advance)
    if as_json:
        sys.stdout.write(json.dumps(rows, default=json_default) + "\n")
        return
    if markdown:
        sys.stdout.write(markdown_table(rows) + "\n")
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=module.TITLE)
    keys = list(rows[0]) if rows else []
    for key in keys:
        table.add_column(key)
    for row in rows:
        table.add_row(*(fmt(row[k]) for k in keys))
    Console(emoji=False, width=max(out.width, 160)).print(table)  # wide tables stay legible


