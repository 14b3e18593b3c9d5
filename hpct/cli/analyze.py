"""``hpct analyze``: closed-loop eigenvalues of linear plants, a root locus, a grid."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from hpct.cli.common import SetOpt, bad_input, check_target, fmt, out, report, resolve
from hpct.config.errors import ConfigError

ExportOpt = Annotated[Path | None, typer.Option(
    help="write the closed loop's state-space matrices A, B, C, D (inputs: the top level's "
         "references; outputs: its perceptions) to FILE.json, .npz or .mat")]


def analyze(
    config: Annotated[
        Path, typer.Argument(help="experiment YAML on a linear plant, or a packaged config")
    ],
    set_: SetOpt = None,
    as_json: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
    locus: Annotated[
        str | None, typer.Option(help="root locus: PATH=A:B:N varies PATH over N values")
    ] = None,
    plot: Annotated[Path | None, typer.Option(help="write the root-locus plot to FILE")] = None,
    grid: Annotated[
        list[str] | None,
        typer.Option(help="PATH=A:B:N, repeatable: eigenvalues over the grid (cross product) "
                     "in one batched call; prints how many points are stable and the fastest"),
    ] = None,
    csv: Annotated[
        Path | None, typer.Option(help="--grid: write every point's eigenvalues to FILE.csv")
    ] = None,
    export: ExportOpt = None,
) -> None:
    """Closed-loop eigenvalues, damping ratios and dominant time constant (linear plants)."""
    from hpct.analysis import AnalysisError, analyse, root_locus

    try:
        config = _export(resolve(config), set_ or [], export, bool(grid or locus))
        if grid:
            if locus is not None:
                raise bad_input("--grid:1:1: give --grid or --locus, not both")
            _analyse_grid(config, set_ or [], grid, csv, as_json)
            return
        if csv is not None:
            raise bad_input("--csv:1:1: --csv goes with --grid")
        if locus is None:
            result = analyse(config, set_ or [])
            if as_json:
                sys.stdout.write(json.dumps(result.as_dict()) + "\n")
            else:
                _print_analysis(result)
            return
        path, values = _span_arg(locus, "--locus:1:1", least=2, most=MAX_LOCUS_POINTS)
        loci = root_locus(config, set_ or [], path, values)
        if plot is not None:
            from hpct.viz.plots import plot_root_locus

            plot_root_locus(loci, plot, parameter=path)
        if as_json:
            sys.stdout.write(json.dumps([x.as_dict() for x in loci]) + "\n")
        else:
            sys.stdout.write("".join(  # plain lines: a thousand print in milliseconds
                f"{path} = {x.value:.4g}: " + ", ".join(_fmt_complex(z) for z in x.eigenvalues)
                + "\n" for x in loci))
            sys.stdout.flush()
            if plot is not None:
                out.print(f"wrote {plot}")
    except ConfigError as exc:
        # the varied paths are applied after the --set overrides: place them at their option
        axes = [("--grid", i) for i in range(1, len(grid or []) + 1)] or [("--locus", 1)]
        raise report(_placed_after_sets(exc, len(set_ or []), axes)) from None
    except AnalysisError as exc:
        raise bad_input(f"{config}:1:1: {exc}") from None


def _export(config: Path, overrides: list[str], path: Path | None, varied: bool) -> Path:
    """``--export``: the state-space matrices written whole (bad suffix, or given with
    --grid or --locus: bad input); returns ``config``."""
    from hpct.analysis import state_space_matrices
    from hpct.experiment import load

    if path is None:
        return config
    if varied:
        raise bad_input("--export:1:1: --export goes without --grid and --locus")
    if path.suffix not in (".json", ".npz", ".mat"):
        raise bad_input(f"--export:1:1: {path}: export to .json, .npz or .mat")
    try:
        state_space_matrices(load(config, overrides)).write(path)
    except OSError as exc:
        raise bad_input(f"--export:1:1: cannot write {path}: {exc.strerror}") from None
    return config


def _placed_after_sets(exc: ConfigError, sets: int, axes: list[tuple[str, int]]
                       ) -> ConfigError:
    """Problems of overrides appended after the ``sets`` --set ones, placed at the option
    (``axes[k]``: its name and use) that made the k-th of them."""
    import dataclasses

    problems = []
    for p in exc.problems:
        k = p.line - sets - 1
        if p.file == "--set" and 0 <= k < len(axes):
            name, use = axes[k]
            message = p.message.split(" (from --set ")[0]
            p = dataclasses.replace(p, file=name, line=use, message=message)
        problems.append(p)
    return ConfigError(problems)


MAX_LOCUS_POINTS = 10_000


MAX_GRID_POINTS = 10_000_000


def _analyse_grid(config: Path, overrides: list[str], specs: list[str], csv: Path | None,
                  as_json: bool) -> None:
    from hpct.analysis import analyse_grid

    axes: list[tuple[str, list[float]]] = []
    for i, spec in enumerate(specs, 1):
        path, values = _span_arg(spec, f"--grid:{i}:1", least=1, most=MAX_GRID_POINTS)
        axes.append((path.strip(), values))
    count = 1
    for _, values in axes:
        count *= len(values)
    if count > MAX_GRID_POINTS:
        raise bad_input(f"--grid:1:1: the grid has {count:,} points; at most "
                        f"{MAX_GRID_POINTS:,}")
    if csv is not None:
        check_target("--csv", csv)
    result = analyse_grid(config, overrides, axes)
    summary = result.summary()
    if csv is not None:
        result.write_csv(csv)
    if as_json:
        sys.stdout.write(json.dumps(summary) + "\n")
        return
    how = "from the grid's corners (multi-affine)" if summary["multilinear"] \
        else "point by point"
    out.print(f"{summary['points']:,} points over {len(axes)} axes, built {how}; stable: "
              f"{summary['stable']:,}", highlight=False, soft_wrap=True)
    for key in ("fastest", "slowest_stable"):
        if key in summary:
            at = ", ".join(f"{p}={v:.6g}" for p, v in summary[key]["point"].items())
            out.print(f"{key.replace('_', ' ')}: dominant time constant "
                      f"{summary[key]['dominant_time_constant']:.6g} s at {at}",
                      highlight=False, soft_wrap=True)
    if csv is not None:
        out.print(f"wrote {csv}", highlight=False)


def _span_arg(text: str, where: str, least: int, most: int) -> tuple[str, list[float]]:
    """``PATH=A:B:N`` as (PATH, N values from A to B); a located bad_input otherwise."""
    path, _, span = text.partition("=")
    try:
        a, b, n = span.split(":")
        return path, _linspace(float(a), float(b), int(n), most, least)
    except ValueError:
        raise bad_input(f"{where}: expected PATH=A:B:N (A, B finite, N whole in {least} .. "
                        f"{most:,}), got {text!r}") from None


def _linspace(a: float, b: float, n: int, most: int = MAX_LOCUS_POINTS,
              least: int = 2) -> list[float]:
    import math

    if n < least or n > most or not (math.isfinite(a) and math.isfinite(b)):
        raise ValueError
    if n == 1:
        return [a]
    return [a + (b - a) * i / (n - 1) for i in range(n)]


def _fmt_complex(z: complex) -> str:
    if abs(z.imag) < 1e-12:
        return f"{z.real:.6g}"
    return f"{z.real:.6g}{z.imag:+.6g}j"


def _print_analysis(result: Any) -> None:
    from rich.table import Table

    table = Table("eigenvalue", "damping ratio", "time constant s")
    for z, zeta, tau in zip(result.eigenvalues, result.damping, result.time_constants,
                            strict=True):
        table.add_row(_fmt_complex(z), fmt(zeta), fmt(tau))
    out.print(table)
    out.print(f"stable: {result.stable}; dominant time constant: "
              f"{fmt(result.dominant_time_constant)} s")


