"""``hpct tune`` and the study side of ``hpct results``: options parsed here, the study made
by :mod:`hpct.tune.launch`, run by :mod:`hpct.tune.study`, read back by
:mod:`hpct.tune.stored`, drawn by :mod:`hpct.viz.study`.

Exit codes of ``hpct tune``: 0 the study has a feasible best trial; 1 it has none (every
trial infeasible); 2 bad input (one located line, before the first trial); 130
interrupted (finished runs and trials stay stored; the same command resumes).
"""

from __future__ import annotations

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

TargetArg = Annotated[
    Path | None,
    typer.Argument(help="tune file (YAML: config, params, minimize, over, ...) or a "
                   "config file; either may be a packaged name (`hpct list --configs`)"),
]

ParamOpt = Annotated[
    list[str] | None,
    typer.Option("--param", "-p", help="searched parameter PATH=LOW:HIGH[:log][:int] "
                 "(a --set path); repeatable"),
]

MinimizeOpt = Annotated[
    str | None, typer.Option(help="objective per run: METRIC or max(A, B, ...) / min(...)")
]

MaximizeOpt = Annotated[str | None, typer.Option(help="as --minimize, maximised")]

AggregateOpt = Annotated[
    str | None,
    typer.Option(help="over variants x seeds: worst (default) | mean | quantile(Q)"),
]

OverOpt = Annotated[
    list[str] | None,
    typer.Option("--over", "-o", help="variant every trial runs on: 'PATH=V[;PATH=V]' or "
                 "a sweep file (its grid's points); repeatable; replaces the file's"),
]

TrialsOpt = Annotated[
    int | None, typer.Option(help="finished trials the study aims at, counting those "
                             "already in the store (default: the file's, else 100)")
]

SeedsOpt = Annotated[
    int | None, typer.Option(help="run each variant with K seeds: config seed, +1, ...")
]

WorkersOpt = Annotated[int | None, typer.Option(help="parallel runs (default 1)")]

StoreOpt = Annotated[
    Path | None, typer.Option(help="SQLite file of the study and its runs (default "
                              "runs/tunes/NAME.sqlite); re-running continues it")
]

TimeoutOpt = Annotated[
    float | None, typer.Option(help="stop asking for trials after this many seconds "
                               "(the open ones finish)")
]

RunTimeoutOpt = Annotated[
    float | None, typer.Option(help="fail a run that takes longer (seconds): infeasible")
]

SamplerOpt = Annotated[
    str | None, typer.Option(help="tpe (default) | cmaes | random")
]

SamplerSeedOpt = Annotated[
    int | None, typer.Option(help="the sampler's seed (with one worker: the study is "
                             "reproducible trial for trial)")
]

ClaimsOpt = Annotated[
    bool | None, typer.Option("--claims/--no-claims",
                              help="a run failing a claim of the config's expect: is "
                              "infeasible (default yes); falls and failures always are")
]

EarlyStopOpt = Annotated[
    bool | None, typer.Option("--early-stop/--no-early-stop",
                              help="stop a trial at its first infeasible run, or (worst "
                              "case) once it cannot beat the best (default yes)")
]

BaselineOpt = Annotated[
    bool | None, typer.Option("--baseline/--no-baseline",
                              help="first trial: the config's own values (default: "
                              "yes when the config writes each parameter within its range)")
]

WriteBestOpt = Annotated[
    Path | None, typer.Option(help="write the config with the best values in place")
]

TopOpt = Annotated[int, typer.Option(help="rows of the best-trials table")]

QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="no progress, no line per "
                                        "trial")]


def _say(text: str) -> None:
    sweep_err.print(text, markup=False, highlight=False, soft_wrap=True)


def tune(
    target: TargetArg = None,
    param: ParamOpt = None,
    minimize: MinimizeOpt = None,
    maximize: MaximizeOpt = None,
    aggregate: AggregateOpt = None,
    over: OverOpt = None,
    set_: FixedSetOpt = None,
    trials: TrialsOpt = None,
    seeds: SeedsOpt = None,
    workers: WorkersOpt = None,
    executor: ExecutorOpt = "local",
    address: AddressOpt = None,
    store: StoreOpt = None,
    timeout: TimeoutOpt = None,
    run_timeout: RunTimeoutOpt = None,
    sampler: SamplerOpt = None,
    sampler_seed: SamplerSeedOpt = None,
    claims: ClaimsOpt = None,
    early_stop: EarlyStopOpt = None,
    baseline: BaselineOpt = None,
    write_best: WriteBestOpt = None,
    top: TopOpt = 10,
    quiet: QuietOpt = False,
) -> None:
    """Search a config's parameters (Optuna: TPE, CMA-ES) for the best worst case over
    variants and seeds; every run is a stored, reproducible run; resumable."""
    from hpct.tune.launch import prepare

    try:
        go = prepare(target, workers=workers, executor=executor, address=address, store=store,
                     run_timeout=run_timeout, top=top, write_best=write_best, params=param,
                     minimize=minimize, maximize=maximize, aggregate=aggregate, over=over,
                     sets=set_, seeds=seeds, trials=trials, sampler=sampler,
                     sampler_seed=sampler_seed, claims=claims, early_stop=early_stop,
                     baseline=baseline, timeout=timeout)
    except SweepError as exc:
        raise bad_sweep(exc, whole_file(target if target is not None else "CONFIG")) from None
    _say(_study_line(go.tune, go.store))
    try:
        report = _run_with_progress(go, quiet)
    except SweepError as exc:
        raise bad_sweep(exc, whole_file(go.store)) from None
    except KeyboardInterrupt:
        _say("interrupted: finished runs and trials are stored; run the same command to resume")
        raise typer.Exit(INTERRUPTED) from None
    _say(_report_line(report))
    try:
        code = _show(go.store, go.tune.name, top, write_best)
    except SweepError as exc:
        raise bad_sweep(exc, whole_file(go.store)) from None
    raise typer.Exit(code)


def _run_with_progress(go: Any, quiet: bool) -> Any:
    """The study, its progress in trials (:mod:`hpct.progress`) and, unless ``quiet``, a
    line per finished trial."""
    from hpct.progress import Progress
    from hpct.tune.study import run_study

    with Progress(sweep_err, f"study {go.tune.name}", go.tune.trials, "trials", quiet=quiet,
                  digits=1) as bar:
        def ticker(done: float, aim: float) -> None:
            bar.update(done, total=max(aim, 1.0))

        def trial(result: Any, best: Any) -> None:
            bar.say(_trial_text(result, best))

        return run_study(go.tune, go.store, go.executor, go.workers,
                         None if quiet else trial, ticker)


def _study_line(tn: Any, store_path: Path) -> str:
    first = "trial 0: the config's own values" if tn.baseline is not None else \
        f"trial 0 sampled ({tn.no_baseline})" if tn.no_baseline else "trial 0 sampled"
    return (f"study {tn.name}: {len(tn.params)} parameters, {len(tn.variants)} variant"
            f"{'s' if len(tn.variants) != 1 else ''} x {len(tn.seeds)} seed"
            f"{'s' if len(tn.seeds) != 1 else ''} = {tn.runs_per_trial} runs per trial, "
            f"{tn.trials} trials, sampler {tn.sampler}, {first}; store {store_path}")


def _trial_text(result: Any, best: Any) -> str:
    """One line per finished trial (not with --quiet)."""
    value = f"{result.value:.4g}" if abs(result.value) != float("inf") else "—"
    state = "ok" if result.feasible and result.complete else \
        "stopped" if result.feasible else "infeasible"
    note = f" ({result.reason})" if result.reason else ""
    best_text = f"best {best.value:.4g} (trial {best.number})" if best else "no best yet"
    return (f"trial {result.number}: {value} {state}, {result.runs_done}/"
            f"{result.runs_total} runs{note}; {best_text}")


def _report_line(report: Any) -> str:
    minutes = report.elapsed / 60
    rate = f", {len(report.finished) / minutes:.2f} trials/min" if minutes > 0 and \
        report.finished else ""
    return (f"ran {len(report.finished)} trials ({report.runs} runs, {report.cached} found in "
            f"the store) in {report.elapsed:.1f} s{rate}; {report.previous} were already done"
            + (f"; {report.recovered} interrupted trial(s) asked again" if report.recovered
               else ""))


def _show(store_path: Path, name: str | None, top: int, write_best: Path | None) -> int:
    """:func:`_show_study`; a damaged store is a located SweepError."""
    from hpct.tune.storage import store_errors

    with store_errors(store_path):
        return _show_study(store_path, name, top, write_best)


def _show_study(store_path: Path, name: str | None, top: int, write_best: Path | None
                ) -> int:
    """The best-trials table, the best as a --set line (and a written config)."""
    from hpct.tune import output
    from hpct.tune.stored import best_config, load_study, relative
    from hpct.tune.study import best_trial, finished_trials

    study, definition = load_study(store_path, name)
    trials = finished_trials(study)
    print_table(output.table(definition, trials, top))
    best = best_trial(definition["objective"]["direction"], trials)
    if best is None:
        sweep_out.print(f"no feasible trial among {len(trials)}", highlight=False)
        if write_best is not None:  # the study ran: a result (exit 1), not bad input
            _say(f"{write_best} not written: no feasible trial")
        return FAILED
    obj = definition["objective"]
    sweep_out.print(f"best: trial {best.number}, {obj['aggregate']} {obj['metric']} = "
                    f"{best.value:.6g}", highlight=False, soft_wrap=True)
    sweep_out.print(output.set_line(relative(Path(definition["config"])), best.params),
                    markup=False, highlight=False, soft_wrap=True)
    if write_best is not None:
        from hpct.atomic import write_text

        text = best_config(store_path, definition, best)
        with placed(option("--write-best")):
            write_text(write_best, text)
        _say(f"wrote {write_best}: the config with trial {best.number}'s values")
    return OK


PLOTS = {"history": ["history"], "importance": ["importance"],
         "all": ["history", "importance"], "objective": ["history"]}


def results(store: Path, plot: str | None, out: Path | None, top: int = 10) -> None:
    """``hpct results STORE`` of a study: the table and best; ``--plot history |
    importance | all`` writes the plots."""
    try:
        code = _show(store, None, top, None)
        if plot is not None:
            if plot not in PLOTS:
                raise SweepError(f"a study's plots are history (objective against trial), "
                                 f"importance, or all; got {plot!r}", option("--plot"))
            for kind in PLOTS[plot]:
                target = out if out is not None and len(PLOTS[plot]) == 1 else \
                    store.with_name(f"{store.stem}-{kind}.png")
                with placed(option("--plot")):
                    what = _plot(store, kind, target)
                _say(f"wrote {target}: {what}")
    except SweepError as exc:
        raise bad_sweep(exc, whole_file(store)) from None
    raise typer.Exit(code)


def _plot(store: Path, kind: str, target: Path) -> str:
    from hpct.tune.storage import store_errors

    with store_errors(store):
        return _draw(store, kind, target)


def _draw(store: Path, kind: str, target: Path) -> str:
    from hpct.tune import output
    from hpct.tune.stored import load_study
    from hpct.tune.study import finished_trials
    from hpct.viz.study import plot_history, plot_importance

    study, definition = load_study(store, None)
    if kind == "history":
        return plot_history(definition, finished_trials(study), target)
    importance, n_feasible = output.importances(study)
    return plot_importance(definition["name"], importance, n_feasible, target)
