"""``hpct sweep`` and ``hpct results``: options parsed here, the sweep made ready by
:mod:`hpct.sweep.launch`, run by :mod:`hpct.sweep.runner`, summarised by
:mod:`hpct.sweep.summary`; a study's store is shown by :mod:`hpct.cli.tune`.

Exit codes of ``hpct sweep``: 0 every run of the sweep finished ok; 1 some run failed
(diverged, raised, its worker died or timed out) or ``--fail-fast`` stopped the sweep;
2 bad input (one-line message); 130 interrupted (finished runs stay stored).
``hpct results`` exits 0 when it could show the sweep, 2 on bad input.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from hpct.cli.common import (
    FAILED,
    INTERRUPTED,
    OK,
    AddressOpt,
    ExecutorOpt,
    FixedSetOpt,
    bad_sweep,
    print_table,
    sweep_err,
    sweep_out,
)
from hpct.sweep.errors import SweepError, option, placed, whole_file


def _point_label(point: dict[str, Any]) -> str:
    from hpct.sweep.axes import format_value

    return ", ".join(f"{k}={format_value(v)}" for k, v in point.items())


TargetArg = Annotated[
    Path | None,
    typer.Argument(help="experiment config, or a sweep file (config + axes + seeds); "
                   "either may be a packaged name (`hpct list --configs`)"),
]

FileOpt = Annotated[
    Path | None, typer.Option("--file", "-f", help="sweep file (YAML: config, axes, ...)")
]

GridOpt = Annotated[
    list[str] | None,
    typer.Option("--grid", "-g", help="axis PATH=1,2,3 | range(a,b,step) | "
                 "linspace(a,b,n); repeatable (cross product)"),
]

RandomOpt = Annotated[
    list[str] | None,
    typer.Option("--random", "-r", help="axis PATH=uniform(a,b) | loguniform(a,b) | "
                 "normal(m,s) | randint(a,b); needs --samples"),
]

SamplesOpt = Annotated[
    int | None, typer.Option(help="points drawn for the random axes")
]

SeedsOpt = Annotated[
    int | None, typer.Option(help="repeat each point with K seeds: config seed, +1, ...")
]

MetricOpt = Annotated[
    list[str] | None,
    typer.Option("--metric", "-m", help="metric to summarise (dotted); repeatable"),
]

StoreOpt = Annotated[
    Path | None, typer.Option(help="SQLite store (default runs/sweeps/NAME.sqlite)")
]

WorkersOpt = Annotated[
    int | None, typer.Option(help="parallel runs (default: CPU count)")
]

AnalysisOpt = Annotated[
    bool | None,
    typer.Option("--analysis/--no-analysis",
                 help="also linearise each run (analysis.dominant_time_constant, ...)"),
]

FailFastOpt = Annotated[
    bool, typer.Option("--fail-fast", help="stop at the first failed run")
]

TimeoutOpt = Annotated[
    float | None, typer.Option(help="fail a run that takes longer (seconds)")
]

DryRunOpt = Annotated[
    bool, typer.Option("--dry-run", help="list the runs and what is already done; run none")
]

QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="no progress (failed runs "
                                        "are still listed)")]

ResultsStoreArg = Annotated[Path, typer.Argument(help="sweep store (.sqlite)")]

ResultsExportOpt = Annotated[
    Path | None, typer.Option(help="write every run to FILE.csv or FILE.parquet")
]

ResultsPlotOpt = Annotated[
    str | None, typer.Option(help="draw METRIC against the sweep's axis (or two: heatmap)")
]

ResultsOutOpt = Annotated[
    Path | None, typer.Option(help="plot file (default STORE-METRIC.png)")
]

ResultsXOpt = Annotated[str | None, typer.Option("--x", help="plot: axis on x")]

ResultsYOpt = Annotated[str | None, typer.Option("--y", help="plot: axis on y (heatmap)")]

ResultsSweepIdOpt = Annotated[
    str | None, typer.Option("--sweep", help="which sweep of the store (default: latest)")
]

ResultsReportOpt = Annotated[
    bool, typer.Option("--report", help="write STORE-report.html: the table, a plot per "
                       "metric, the best and worst runs (one self-contained page)")
]


def sweep(
    target: TargetArg = None,
    file: FileOpt = None,
    grid: GridOpt = None,
    random: RandomOpt = None,
    samples: SamplesOpt = None,
    seeds: SeedsOpt = None,
    set_: FixedSetOpt = None,
    metric: MetricOpt = None,
    store: StoreOpt = None,
    executor: ExecutorOpt = "local",
    workers: WorkersOpt = None,
    address: AddressOpt = None,
    analysis: AnalysisOpt = None,
    fail_fast: FailFastOpt = False,
    timeout: TimeoutOpt = None,
    dry_run: DryRunOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Run a parameter sweep; resumable (finished runs are kept and skipped)."""
    from hpct.sweep.launch import prepare

    try:
        go = prepare(target, file=file, executor=executor, workers=workers, address=address,
                     timeout=timeout, store=store, dry_run=dry_run, grid=grid, random=random,
                     samples=samples, seeds=seeds, sets=set_, metrics=metric,
                     analysis=analysis)
    except SweepError as exc:
        raise bad_sweep(exc, whole_file(target if target is not None else file)) from None
    sw, store_path, todo = go.sweep, go.store, go.todo
    n_seeds = len(sw.seeds)
    sweep_err.print(
        f"sweep [bold]{sw.name}[/]: {len(sw.points)} points × {n_seeds} seed"
        f"{'s' if n_seeds != 1 else ''} = {len(sw.runs)} runs; "
        f"{len(sw.runs) - len(todo)} already done, {len(todo)} to run; store {store_path}",
        highlight=False, soft_wrap=True,
    )
    if dry_run:
        _print_plan(sw, todo)
        raise typer.Exit(OK)
    try:
        report = _run_with_bar(sw, store_path, go.executor, fail_fast, quiet, len(todo))
    except SweepError as exc:
        raise bad_sweep(exc, whole_file(store_path)) from None
    except KeyboardInterrupt:
        sweep_err.print("interrupted: finished runs are stored; run the same command to resume")
        raise typer.Exit(INTERRUPTED) from None
    try:
        code = _show(store_path, sw.sweep_id, list(sw.metrics))
    except SweepError as exc:
        raise bad_sweep(exc, whole_file(store_path)) from None
    if report.stopped:
        sweep_err.print("stopped by --fail-fast; run again to resume", highlight=False,
                        soft_wrap=True)
    sweep_err.print(f"ran {report.ran} ({report.ok} ok, {report.failed} failed), skipped "
                    f"{report.skipped}; hpct results {store_path}", highlight=False,
                    soft_wrap=True)
    raise typer.Exit(FAILED if report.stopped or code else OK)


def _print_plan(sw: Any, todo: list[Any]) -> None:
    """``--dry-run``: every run, whether it is done, its seed and point."""
    todo_ids = {r.run_id for r in todo}
    write = sys.stdout.write  # plain lines: a million of them print in seconds
    for r in sw.runs:
        state = "todo" if r.run_id in todo_ids else "done"
        write(f"{r.run_id}  {state}  seed={r.seed}  {_point_label(r.point)}\n")
    sys.stdout.flush()


def _run_with_bar(sw: Any, store_path: Path, ex: Any, fail_fast: bool, quiet: bool,
                  todo: int) -> Any:
    """The sweep's runs, their progress (:mod:`hpct.progress`) and each failure on a line."""
    from hpct.progress import Progress
    from hpct.sweep.runner import run_sweep

    failed = 0
    with Progress(sweep_err, sw.name, todo, "runs", quiet=quiet) as bar:
        def listener(event: str, spec: Any, outcome: dict[str, Any] | None) -> None:
            nonlocal failed
            if event != "done" or outcome is None:
                return
            if outcome["status"] != "ok":
                failed += 1
                bar.say(f"failed: {_point_label(spec.point)} seed={spec.seed}: "
                        f"{outcome.get('error')}")
            bar.advance(1, note=f"{failed} failed" if failed else "")

        return run_sweep(sw, store_path, ex, fail_fast=fail_fast, listener=listener)


def _show(store_path: Path, sweep_id: str | None, metrics: list[str]) -> int:
    """Print the summary table and failures; returns 1 if the sweep has failed runs."""
    from hpct.sweep import summary
    from hpct.sweep.launch import chosen_metrics, load

    plan, rows = load(store_path, sweep_id)
    metrics = chosen_metrics(plan, rows, metrics)
    summary.check_metrics(rows, metrics)
    records = summary.summarise(plan, rows, metrics)
    print_table(summary.render(plan, records, metrics))
    _claims_held(rows, metrics)
    return FAILED if _print_failures(plan, rows) else OK


def _print_failures(plan: dict[str, Any], rows: list[Any]) -> int:
    from hpct.sweep import summary

    fails = summary.failures(plan, rows)
    for point, seed, reason in fails:
        sweep_out.print(f"failed: {_point_label(point)} seed={seed}: {reason}", markup=False,
                        highlight=False, soft_wrap=True)
    return len(fails)


def _claims_held(rows: list[Any], metrics: list[str]) -> None:
    """With the metric ``passed`` (the config's own claims as the outcome): on how many
    finished runs every claim held."""
    if "passed" in metrics:
        done = [r.metrics for r in rows if r.status == "ok" and r.metrics]
        held = sum(bool(m.get("passed")) for m in done)
        sweep_out.print(f"claims held on {held} of {len(done)} finished runs", markup=False,
                        highlight=False, soft_wrap=True)


def results(
    store: ResultsStoreArg,
    metric: MetricOpt = None,
    export: ResultsExportOpt = None,
    plot: ResultsPlotOpt = None,
    out: ResultsOutOpt = None,
    x: ResultsXOpt = None,
    y: ResultsYOpt = None,
    sweep_id: ResultsSweepIdOpt = None,
    report: ResultsReportOpt = False,
) -> None:
    """Show a stored sweep's summary again; export its runs; plot a metric. For a study
    (`hpct tune`): its best trials; --plot history | importance | all."""
    from hpct.cli.tune import results as study_results
    from hpct.tune.stored import is_tune_store

    if is_tune_store(store):
        given = [f for f, v in (("--metric", metric), ("--export", export), ("--x", x),
                                ("--y", y), ("--sweep", sweep_id)) if v] + \
            (["--report"] if report else [])
        if given:
            raise bad_sweep(SweepError("not for a study (hpct tune): use --plot history | "
                                  "importance | all", option(given[0])), "")
        study_results(store, plot, out)
    try:
        _results(store, list(metric or []), export, plot, out, x, y, sweep_id, report)
    except SweepError as exc:
        raise bad_sweep(exc, whole_file(store)) from None
    except OSError as exc:  # the place went away or filled up while writing
        raise bad_sweep(SweepError(f"cannot write {exc.filename}: {exc.strerror or exc}",
                                   whole_file(store)), "") from None
    raise typer.Exit(OK)


def _results(store: Path, given: list[str], export: Path | None, plot: str | None,
             out: Path | None, x: str | None, y: str | None, sweep_id: str | None,
             report: bool) -> None:
    from hpct.sweep import summary
    from hpct.sweep.launch import chosen_metrics, load

    if export is not None:
        with placed(option("--export")):
            summary.check_export(export)
    _check_places(store, export, plot, out, report)
    if not plot and (out is not None or x is not None or y is not None):
        flag = "--out" if out is not None else "--x" if x is not None else "--y"
        raise SweepError("--out, --x and --y go with --plot METRIC", option(flag))
    plan, rows = load(store, sweep_id)
    metrics = chosen_metrics(plan, rows, given)
    if plot and plot not in metrics:
        metrics.append(plot)
    _check_metrics(rows, metrics, given, plot, store)
    if plot:
        with placed(option("--x" if x is not None else "--plot")):
            summary.plot_axes(plan, x, y)
    records = summary.summarise(plan, rows, metrics)
    print_table(summary.render(plan, records, metrics))
    _claims_held(rows, metrics)
    _print_failures(plan, rows)
    if export is not None:
        with placed(option("--export")):
            n = summary.export(plan, rows, export)
        sweep_err.print(f"wrote {n} runs to {export}", highlight=False, soft_wrap=True)
    if plot:
        target = out or store.with_name(f"{store.stem}-{plot.replace('.', '_')}.png")
        with placed(option("--plot")):
            what = summary.plot(plan, records, plot, target, x=x, y=y)
        sweep_err.print(f"wrote {target}: {what}", highlight=False, soft_wrap=True)
    if report:
        from hpct.atomic import write_text
        from hpct.sweep.page import sweep_page

        page = store.with_name(f"{store.stem}-report.html")
        write_text(page, sweep_page(store, plan, rows, metrics))
        sweep_err.print(f"wrote {page}", highlight=False, soft_wrap=True)


def _check_places(store: Path, export: Path | None, plot: str | None, out: Path | None,
                  report: bool) -> None:
    """The files results would write, checked before the store is read."""
    from hpct.atomic import check_writable

    places = [("--export", export)] if export is not None else []
    if plot:
        places.append(("--plot" if out is None else "--out",
                       out or store.with_name(f"{store.stem}-{plot.replace('.', '_')}.png")))
    if report:
        places.append(("--report", store.with_name(f"{store.stem}-report.html")))
    for flag, target in places:
        problem = f"{target} is a directory" if target.is_dir() else \
            check_writable(target.parent)
        if problem is not None:
            raise SweepError(problem, option(flag))


def _check_metrics(rows: Any, metrics: list[str], given: list[str], plot: str | None,
                   store: Path) -> None:
    """:func:`summary.check_metrics`, each problem placed at the option that named it."""
    from hpct.sweep import summary

    for m in metrics:
        where = option("--metric", given.index(m) + 1) if m in given else \
            option("--plot") if m == plot else whole_file(store)
        with placed(where):
            summary.check_metrics(rows, [m])
