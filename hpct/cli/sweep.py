"""``hpct sweep`` and ``hpct results``.

Exit codes of ``hpct sweep``: 0 every run of the sweep finished ok; 1 some run failed
(diverged, raised, its worker died or timed out) or ``--fail-fast`` stopped the sweep;
2 bad input (one-line message); 130 interrupted (finished runs stay stored).
``hpct results`` exits 0 when it could show the sweep, 2 on bad input.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from hpct import __version__
from hpct.console import LazyConsole
from hpct.sweep.errors import SweepError, option, placed, whole_file

OK, FAILED, BAD_INPUT, INTERRUPTED = 0, 1, 2, 130

_out = LazyConsole()
_err = LazyConsole(stderr=True)


def _bad(exc: SweepError, where: str) -> typer.Exit:
    """One located line (``where`` when the error has no place of its own), exit 2."""
    _err.print(str(exc.at(where)), markup=False, highlight=False, soft_wrap=True)
    return typer.Exit(BAD_INPUT)


def _print_table(table: Any) -> None:
    """Full width when piped (logs, files); the terminal's width otherwise."""
    from rich.console import Console

    (_out if _out.is_terminal else Console(width=240)).print(table)


def _point_label(point: dict[str, Any]) -> str:
    from hpct.sweep.axes import format_value

    return ", ".join(f"{k}={format_value(v)}" for k, v in point.items())


def sweep(
    target: Annotated[
        Path | None,
        typer.Argument(help="experiment config, or a sweep file (config + axes + seeds); "
                       "either may be a packaged name (`hpct list --configs`)"),
    ] = None,
    file: Annotated[
        Path | None, typer.Option("--file", "-f", help="sweep file (YAML: config, axes, ...)")
    ] = None,
    grid: Annotated[
        list[str] | None,
        typer.Option("--grid", "-g", help="axis PATH=1,2,3 | range(a,b,step) | "
                     "linspace(a,b,n); repeatable (cross product)"),
    ] = None,
    random: Annotated[
        list[str] | None,
        typer.Option("--random", "-r", help="axis PATH=uniform(a,b) | loguniform(a,b) | "
                     "normal(m,s) | randint(a,b); needs --samples"),
    ] = None,
    samples: Annotated[
        int | None, typer.Option(help="points drawn for the random axes")
    ] = None,
    seeds: Annotated[
        int | None, typer.Option(help="repeat each point with K seeds: config seed, +1, ...")
    ] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", "-s", help="fixed override PATH=VALUE for every run"),
    ] = None,
    metric: Annotated[
        list[str] | None,
        typer.Option("--metric", "-m", help="metric to summarise (dotted); repeatable"),
    ] = None,
    store: Annotated[
        Path | None, typer.Option(help="SQLite store (default runs/sweeps/NAME.sqlite)")
    ] = None,
    executor: Annotated[str, typer.Option(help="local | ray")] = "local",
    workers: Annotated[
        int | None, typer.Option(help="parallel runs (default: CPU count)")
    ] = None,
    address: Annotated[
        str | None, typer.Option(help="ray: address of an existing cluster (or 'auto')")
    ] = None,
    analysis: Annotated[
        bool | None,
        typer.Option("--analysis/--no-analysis",
                     help="also linearise each run (analysis.dominant_time_constant, ...)"),
    ] = None,
    fail_fast: Annotated[
        bool, typer.Option("--fail-fast", help="stop at the first failed run")
    ] = False,
    timeout: Annotated[
        float | None, typer.Option(help="fail a run that takes longer (seconds)")
    ] = None,
    dry_run: Annotated[
        bool, typer.Option("--dry-run", help="list the runs and what is already done; run none")
    ] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar")] = False,
) -> None:
    """Run a parameter sweep; resumable (finished runs are kept and skipped)."""
    from hpct.sweep import plan as plan_mod
    from hpct.sweep.executors import make_executor
    from hpct.sweep.runner import default_store, pending
    from hpct.sweep.store import Store

    try:
        if target is not None:
            target = plan_mod.packaged_file(target, "sweeps", "configs")
        config: Path | None = target
        if target is not None and plan_mod.is_sweep_file(target):
            if file is not None:
                raise SweepError("give the sweep file once (positionally or with --file)",
                                 option("--file"))
            config, file = None, target
        if config is None and file is None:
            raise SweepError("give CONFIG, or a sweep file (positional or --file)",
                             "CONFIG:1:1")
        if timeout is not None and not 0 < timeout < float("inf"):
            raise SweepError(f"must be a positive number of seconds, got {timeout}",
                             option("--timeout"))
        if workers is not None and workers < 1:
            raise SweepError(f"must be >= 1, got {workers}", option("--workers"))
        sw = plan_mod.build(config, sweep_file=file, grid=grid, random=random,
                            samples=samples, seeds=seeds, sets=set_, metrics=metric,
                            analysis=analysis)
        store_path = store or default_store(sw)
        n_workers = workers if workers is not None else (
            None if executor == "ray" and address else os.cpu_count() or 1)
        with placed(option("--executor")):
            ex = None if dry_run else make_executor(executor, n_workers, address=address,
                                                    timeout=timeout)
        if dry_run and not store_path.exists():
            todo = list(sw.runs)  # a dry run creates nothing
        else:
            with placed(whole_file(store_path)), Store(store_path, create=not dry_run) as st:
                st.check_code_version(__version__)
                todo = pending(sw, st)
    except SweepError as exc:
        raise _bad(exc, whole_file(target if target is not None else file)) from None

    n_seeds = len(sw.seeds)
    _err.print(
        f"sweep [bold]{sw.name}[/]: {len(sw.points)} points × {n_seeds} seed"
        f"{'s' if n_seeds != 1 else ''} = {len(sw.runs)} runs; "
        f"{len(sw.runs) - len(todo)} already done, {len(todo)} to run; store {store_path}",
        highlight=False, soft_wrap=True,
    )
    if dry_run:
        todo_ids = {r.run_id for r in todo}
        write = sys.stdout.write  # plain lines: a million of them print in seconds
        for r in sw.runs:
            state = "todo" if r.run_id in todo_ids else "done"
            write(f"{r.run_id}  {state}  seed={r.seed}  {_point_label(r.point)}\n")
        sys.stdout.flush()
        raise typer.Exit(OK)
    assert ex is not None
    try:
        report = _run_with_bar(sw, store_path, ex, fail_fast, quiet or not _err.is_terminal,
                               len(todo))
    except SweepError as exc:
        raise _bad(exc, whole_file(store_path)) from None
    except KeyboardInterrupt:
        _err.print("interrupted: finished runs are stored; run the same command to resume")
        raise typer.Exit(INTERRUPTED) from None
    try:
        code = _show(store_path, sw.sweep_id, list(sw.metrics))
    except SweepError as exc:
        raise _bad(exc, whole_file(store_path)) from None
    if report.stopped:
        _err.print("stopped by --fail-fast; run again to resume", highlight=False, soft_wrap=True)
    _err.print(f"ran {report.ran} ({report.ok} ok, {report.failed} failed), skipped "
               f"{report.skipped}; hpct results {store_path}", highlight=False, soft_wrap=True)
    raise typer.Exit(FAILED if report.stopped or code else OK)


def _run_with_bar(sw: Any, store_path: Path, ex: Any, fail_fast: bool, quiet: bool,
                  todo: int) -> Any:
    from hpct.sweep.runner import run_sweep

    if quiet:
        def plain(event: str, spec: Any, outcome: dict[str, Any] | None) -> None:
            if event == "done" and outcome and outcome["status"] != "ok":
                _err.print(f"failed: {_point_label(spec.point)} seed={spec.seed}: "
                           f"{outcome.get('error')}", markup=False, highlight=False, soft_wrap=True)

        return run_sweep(sw, store_path, ex, fail_fast=fail_fast, listener=plain)

    from rich.markup import escape
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    failed = 0
    with Progress(TextColumn(f"[bold]{sw.name}"), BarColumn(), MofNCompleteColumn(),
                  TextColumn("[red]{task.fields[failed]} failed"), TimeElapsedColumn(),
                  TextColumn("ETA"), TimeRemainingColumn(), console=_err.console) as bar:
        task = bar.add_task("sweep", total=todo, failed=0)

        def listener(event: str, spec: Any, outcome: dict[str, Any] | None) -> None:
            nonlocal failed
            if event != "done" or outcome is None:
                return
            if outcome["status"] != "ok":
                failed += 1
                text = escape(f"{_point_label(spec.point)} seed={spec.seed}: "
                              f"{outcome.get('error')}")
                bar.console.print(f"[red]failed[/]: {text}", highlight=False, soft_wrap=True)
            bar.update(task, advance=1, failed=failed)

        return run_sweep(sw, store_path, ex, fail_fast=fail_fast, listener=listener)


def _show(store_path: Path, sweep_id: str | None, metrics: list[str]) -> int:
    """Print the summary table and failures; returns 1 if the sweep has failed runs."""
    from hpct.sweep import summary
    from hpct.sweep.store import Store

    with Store(store_path, create=False) as st:
        _, plan = st.plan(sweep_id)
        rows = st.runs([r[0] for r in plan["runs"]])
    metrics = metrics or list(plan.get("metrics") or []) or summary.default_metrics(rows)
    summary.check_metrics(rows, metrics)
    records = summary.summarise(plan, rows, metrics)
    _print_table(summary.render(plan, records, metrics))
    _claims_held(rows, metrics)
    fails = summary.failures(plan, rows)
    for point, seed, reason in fails:
        _out.print(f"failed: {_point_label(point)} seed={seed}: {reason}", markup=False,
                   highlight=False, soft_wrap=True)
    return FAILED if fails else OK


def _claims_held(rows: list[Any], metrics: list[str]) -> None:
    """With the metric ``passed`` (the config's own claims as the outcome): on how many
    finished runs every claim held."""
    if "passed" in metrics:
        done = [r.metrics for r in rows if r.status == "ok" and r.metrics]
        held = sum(bool(m.get("passed")) for m in done)
        _out.print(f"claims held on {held} of {len(done)} finished runs", markup=False,
                   highlight=False, soft_wrap=True)


def results(
    store: Annotated[Path, typer.Argument(help="sweep store (.sqlite)")],
    metric: Annotated[
        list[str] | None,
        typer.Option("--metric", "-m", help="metric to summarise (dotted); repeatable"),
    ] = None,
    export: Annotated[
        Path | None, typer.Option(help="write every run to FILE.csv or FILE.parquet")
    ] = None,
    plot: Annotated[
        str | None, typer.Option(help="draw METRIC against the sweep's axis (or two: heatmap)")
    ] = None,
    out: Annotated[Path | None, typer.Option(help="plot file (default STORE-METRIC.png)")]
    = None,
    x: Annotated[str | None, typer.Option("--x", help="plot: axis on x")] = None,
    y: Annotated[str | None, typer.Option("--y", help="plot: axis on y (heatmap)")] = None,
    sweep_id: Annotated[
        str | None, typer.Option("--sweep", help="which sweep of the store (default: latest)")
    ] = None,
    report: Annotated[
        bool, typer.Option("--report", help="write STORE-report.html: the table, a plot per "
                           "metric, the best and worst runs (one self-contained page)")
    ] = False,
) -> None:
    """Show a stored sweep's summary again; export its runs; plot a metric. For a study
    (`hpct tune`): its best trials; --plot history | importance | all."""
    from hpct.sweep import summary
    from hpct.sweep.store import Store

    if importlib.util.find_spec("hpct.cli.tune") is not None:
        from hpct.cli import tune as tune_commands

        if tune_commands.is_tune_store(store):
            given = [f for f, v in (("--metric", metric), ("--export", export), ("--x", x),
                                    ("--y", y), ("--sweep", sweep_id)) if v] + \
                (["--report"] if report else [])
            if given:
                raise _bad(SweepError("not for a study (hpct tune): use --plot history | "
                                      "importance | all", option(given[0])), "")
            tune_commands.results(store, plot, out)
    try:
        if export is not None:
            with placed(option("--export")):
                summary.check_export(export)
        if not plot and (out is not None or x is not None or y is not None):
            flag = "--out" if out is not None else "--x" if x is not None else "--y"
            raise SweepError("--out, --x and --y go with --plot METRIC", option(flag))
        with Store(store, create=False) as st:
            _, plan = st.plan(sweep_id)
            rows = st.runs([r[0] for r in plan["runs"]])
        metrics = list(metric or []) or list(plan.get("metrics") or []) or \
            summary.default_metrics(rows)
        if plot and plot not in metrics:
            metrics.append(plot)
        _check_metrics(rows, metrics, list(metric or []), plot, store)
        if plot:
            with placed(option("--x" if x is not None else "--plot")):
                summary.plot_axes(plan, x, y)
        records = summary.summarise(plan, rows, metrics)
        _print_table(summary.render(plan, records, metrics))
        _claims_held(rows, metrics)
        for point, seed, reason in summary.failures(plan, rows):
            _out.print(f"failed: {_point_label(point)} seed={seed}: {reason}", markup=False,
                       highlight=False, soft_wrap=True)
        if export is not None:
            with placed(option("--export")):
                n = summary.export(plan, rows, export)
            _err.print(f"wrote {n} runs to {export}", highlight=False, soft_wrap=True)
        if plot:
            target = out or store.with_name(f"{store.stem}-{plot.replace('.', '_')}.png")
            with placed(option("--plot")):
                what = summary.plot(plan, records, plot, target, x=x, y=y)
            _err.print(f"wrote {target}: {what}", highlight=False, soft_wrap=True)
        if report:
            from hpct.atomic import write_text
            from hpct.viz.report import sweep_page

            page = store.with_name(f"{store.stem}-report.html")
            write_text(page, sweep_page(store, plan, rows, metrics))
            _err.print(f"wrote {page}", highlight=False, soft_wrap=True)
    except SweepError as exc:
        raise _bad(exc, whole_file(store)) from None
    raise typer.Exit(OK)


def _check_metrics(rows: Any, metrics: list[str], given: list[str], plot: str | None,
                   store: Path) -> None:
    """:func:`summary.check_metrics`, each problem placed at the option that named it."""
    from hpct.sweep import summary

    for m in metrics:
        where = option("--metric", given.index(m) + 1) if m in given else \
            option("--plot") if m == plot else whole_file(store)
        with placed(where):
            summary.check_metrics(rows, [m])
