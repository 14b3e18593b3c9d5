"""``hpct schema`` and ``hpct list``: what configs may say (the JSON Schema, the plants,
the linkage patterns, the packaged files)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from hpct.cli.common import bad_input, check_target, out


def schema(
    output: Annotated[Path | None, typer.Option("-o", "--output", help="write to FILE")] = None,
) -> None:
    """Print (or write) the JSON Schema of experiment files."""
    from hpct.config.schema import schema_text

    if output is None:
        sys.stdout.write(schema_text())
        return
    from hpct.atomic import write_text

    check_target("-o", output)
    try:
        write_text(output, schema_text())
    except OSError as exc:
        raise bad_input(f"{output}:1:1: cannot write: {exc.strerror}") from None
    out.print(f"wrote {output}")


def list_(
    plant: Annotated[
        str | None, typer.Argument(help="only this plant, as BACKEND:MODEL or MODEL")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="machine-readable")] = False,
    configs: Annotated[
        bool, typer.Option("--configs", help="the packaged configs, sweeps and tune files instead")
    ] = False,
) -> None:
    """Plants with their parameters, signals, actuators and kinematics; linkage patterns."""
    if configs:
        _list_packaged(as_json)
        return
    from hpct.catalog import catalog

    data = catalog()
    if plant is not None:
        keys = {f"{p['backend']}:{p['model']}": p for p in data["plants"]}
        chosen = [p for k, p in keys.items() if plant in (k, k.split(":")[1])]
        if not chosen:
            from hpct.backends.registry import did_you_mean

            names = [*keys, *(k.split(":")[1] for k in keys)]
            raise bad_input(f"PLANT:1:1: unknown plant {plant!r}{did_you_mean(plant, names)}; "
                            f"known: {', '.join(keys)}")
        data = {"plants": chosen, "patterns": data["patterns"]}
    if as_json:
        sys.stdout.write(json.dumps(data, indent=2, default=str) + "\n")
        return
    for entry in data["plants"]:
        out.print(f"[bold]{entry['backend']}:{entry['model']}[/] - {entry['summary']}")
        params = ", ".join(f"{k}={v['default']}" for k, v in entry["params"].items())
        out.print(f"  params: {params}", markup=False)
        for key in ("signals", "actuators", "kinematics", "metrics", "task_metrics"):
            if entry[key]:
                label = key.replace("_", " ")
                out.print(f"  {label}: {', '.join(entry[key])}", markup=False)
        if entry["disturbances"]:
            kinds = "; ".join(f"{k}: {', '.join(v)}" for k, v in entry["disturbances"].items())
            out.print(f"  disturbances: {kinds}", markup=False)
    out.print("[bold]linkage patterns[/]")
    for name, summary in data["patterns"].items():
        out.print(f"  {name}: {summary}", markup=False)


def _list_packaged(as_json: bool) -> None:
    from hpct import packaged

    kinds: tuple[packaged.Kind, ...] = ("configs", "sweeps", "tunes")
    data = {kind: [{"name": name, "description": packaged.summary(path), "path": str(path)}
                   for name in packaged.names(kind) if (path := packaged.find(name, kind))]
            for kind in kinds}
    if as_json:
        sys.stdout.write(json.dumps(data, indent=2) + "\n")
        return
    for kind in kinds:
        entries = data[kind]
        out.print(f"[bold]{kind}[/] (in {packaged.folder(kind)})", highlight=False,
                  soft_wrap=True)
        width = max((len(e["name"]) for e in entries), default=0)
        for e in entries:
            out.print(f"  {e['name']:<{width}}  {e['description']}", markup=False,
                      highlight=False, soft_wrap=True)


