"""``hpct tune`` and the study side of ``hpct results``.

Exit codes of ``hpct tune``: 0 the study has a feasible best trial; 1 it has none (every
trial infeasible); 2 bad input (one located line, before the first trial); 130
interrupted (finished runs and trials stay stored; the same command resumes).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from hpct.sweep.errors import SweepError, option, placed, whole_file

OK, FAILED, BAD_INPUT, INTERRUPTED = 0, 1, 2, 130

_out = Console()
_err = Console(stderr=True)


def _bad(exc: SweepError, where: str) -> typer.Exit:
    _err.print(str(exc.at(where)), markup=False, highlight=False, soft_wrap=True)
    return typer.Exit(BAD_INPUT)


def _say(text: str) -> None:
    _err.print(text, markup=False, highlight=False, soft_wrap=True)


def tune(
    target: Annotated[
        Path | None,
        typer.Argument(help="tune file (YAML: config, params, minimize, over, ...) or a "
                       "config file; either may be a packaged name (`hpct list --configs`)"),
    ] = None,
    param: Annotated[
        list[str] | None,
        typer.Option("--param", "-p", help="searched parameter PATH=LOW:HIGH[:log][:int] "
                     "(a --set path); repeatable"),
    ] = None,
    minimize: Annotated[
        str | None, typer.Option(help="objective per run: METRIC or max(A, B, ...) / min(...)")
    ] = None,
    maximize: Annotated[str | None, typer.Option(help="as --minimize, maximised")] = None,
    aggregate: Annotated[
        str | None,
        typer.Option(help="over variants x seeds: worst (default) | mean | quantile(Q)"),
    ] = None,
    over: Annotated[
        list[str] | None,
        typer.Option("--over", "-o", help="variant every trial runs on: 'PATH=V[;PATH=V]' or "
                     "a sweep file (its grid's points); repeatable; replaces the file's"),
    ] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", "-s", help="fixed override PATH=VALUE for every run"),
    ] = None,
    trials: Annotated[
        int | None, typer.Option(help="finished trials the study aims at, counting those "
                                 "already in the store (default: the file's, else 100)")
    ] = None,
    seeds: Annotated[
        int | None, typer.Option(help="run each variant with K seeds: config seed, +1, ...")
    ] = None,
    workers: Annotated[int | None, typer.Option(help="parallel runs (default 1)")] = None,
    executor: Annotated[str, typer.Option(help="local | ray")] = "local",
    address: Annotated[
        str | None, typer.Option(help="ray: address of an existing cluster (or 'auto')")
    ] = None,
    store: Annotated[
        Path | None, typer.Option(help="SQLite file of the study and its runs (default "
                                  "runs/tunes/NAME.sqlite); re-running continues it")
    ] = None,
    timeout: Annotated[
        float | None, typer.Option(help="stop asking for trials after this many seconds "
                                   "(the open ones finish)")
    ] = None,
    run_timeout: Annotated[
        float | None, typer.Option(help="fail a run that takes longer (seconds): infeasible")
    ] = None,
    sampler: Annotated[
        str | None, typer.Option(help="tpe (default) | cmaes | random")
    ] = None,
    sampler_seed: Annotated[
        int | None, typer.Option(help="the sampler's seed (with one worker: the study is "
                                 "reproducible trial for trial)")
    ] = None,
    claims: Annotated[
        bool | None, typer.Option("--claims/--no-claims",
                                  help="a run failing a claim of the config's expect: is "
                                  "infeasible (default yes); falls and failures always are")
    ] = None,
    early_stop: Annotated[
        bool | None, typer.Option("--early-stop/--no-early-stop",
                                  help="stop a trial at its first infeasible run, or (worst "
                                  "case) once it cannot beat the best (default yes)")
    ] = None,
    baseline: Annotated[
        bool | None, typer.Option("--baseline/--no-baseline",
                                  help="first trial: the config's own values")
    ] = None,
    write_best: Annotated[
        Path | None, typer.Option(help="write the config with the best values in place")
    ] = None,
    top: Annotated[int, typer.Option(help="rows of the best-trials table")] = 10,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no line per trial")] = False,
) -> None:
    """Search a config's parameters (Optuna: TPE, CMA-ES) for the best worst case over
    variants and seeds; every run is a stored, reproducible run; resumable."""
    from hpct.sweep import plan as plan_mod
    from hpct.sweep.executors import make_executor
    from hpct.tune import spec as spec_mod
    from hpct.tune import study as study_mod

    try:
        study_mod.import_optuna()
        if target is None:
            raise SweepError("give a tune file or CONFIG", "CONFIG:1:1")
        target = plan_mod.packaged_file(target, "tunes", "configs")
        config: Path | None = target
        tune_file: Path | None = None
        if spec_mod.is_tune_file(target):
            config, tune_file = None, target
        for flag, value in (("--timeout", timeout), ("--run-timeout", run_timeout)):
            if value is not None and not 0 < value < float("inf"):
                raise SweepError(f"must be a positive number of seconds, got {value}",
                                 option(flag))
        if workers is not None and workers < 1:
            raise SweepError(f"must be >= 1, got {workers}", option("--workers"))
        if top < 1:
            raise SweepError(f"must be >= 1, got {top}", option("--top"))
        if write_best is not None and write_best.suffix not in (".yaml", ".yml"):
            raise SweepError("a config file ends in .yaml", option("--write-best"))
        tn = spec_mod.build(config, tune_file=tune_file, params=param, minimize=minimize,
                            maximize=maximize, aggregate=aggregate, over=over, sets=set_,
                            seeds=seeds, trials=trials, sampler=sampler,
                            sampler_seed=sampler_seed, claims=claims, early_stop=early_stop,
                            baseline=baseline, timeout=timeout)
        store_path = store or study_mod.default_store(tn)
        n_workers = workers if workers is not None else 1
        with placed(option("--executor")):
            ex = make_executor(executor, n_workers, address=address, timeout=run_timeout)
    except SweepError as exc:
        raise _bad(exc, whole_file(target if target is not None else "CONFIG")) from None

    _say(f"study {tn.name}: {len(tn.params)} parameters, {len(tn.variants)} variant"
         f"{'s' if len(tn.variants) != 1 else ''} x {len(tn.seeds)} seed"
         f"{'s' if len(tn.seeds) != 1 else ''} = {tn.runs_per_trial} runs per trial, "
         f"{tn.trials} trials, sampler {tn.sampler}; store {store_path}")

    def listener(result: Any, best: Any) -> None:
        if quiet:
            return
        value = f"{result.value:.4g}" if abs(result.value) != float("inf") else "—"
        state = "ok" if result.feasible and result.complete else \
            "stopped" if result.feasible else "infeasible"
        note = f" ({result.reason})" if result.reason else ""
        best_text = f"best {best.value:.4g} (trial {best.number})" if best else "no best yet"
        _say(f"trial {result.number}: {value} {state}, {result.runs_done}/"
             f"{result.runs_total} runs{note}; {best_text}")

    try:
        report = study_mod.run_study(tn, store_path, ex, n_workers, listener)
    except SweepError as exc:
        raise _bad(exc, whole_file(store_path)) from None
    except KeyboardInterrupt:
        _say("interrupted: finished runs and trials are stored; run the same command to resume")
        raise typer.Exit(INTERRUPTED) from None
    minutes = report.elapsed / 60
    rate = f", {len(report.finished) / minutes:.2f} trials/min" if minutes > 0 and \
        report.finished else ""
    _say(f"ran {len(report.finished)} trials ({report.runs} runs, {report.cached} found in "
         f"the store) in {report.elapsed:.1f} s{rate}; {report.previous} were already done"
         + (f"; {report.recovered} interrupted trial(s) asked again" if report.recovered
            else ""))
    try:
        code = _show(store_path, tn.name, top, write_best, tn)
    except SweepError as exc:
        raise _bad(exc, whole_file(store_path)) from None
    raise typer.Exit(code)


def _load(store_path: Path, name: str | None) -> tuple[Any, dict[str, Any]]:
    """The study (the named one, or the store's only/latest) and its definition."""
    from hpct.tune.study import ATTR_DEFINITION, import_optuna

    optuna = import_optuna()
    if not store_path.is_file():
        raise SweepError("no study store here", whole_file(store_path))
    storage = optuna.storages.RDBStorage(f"sqlite:///{store_path.resolve()}")
    summaries = optuna.get_all_study_summaries(storage, include_best_trial=False)
    if not summaries:
        raise SweepError("no study recorded", whole_file(store_path))
    chosen = next((s for s in summaries if s.study_name == name), None) if name else \
        summaries[-1]
    if chosen is None:
        raise SweepError(f"no study {name!r} (studies: "
                         f"{', '.join(s.study_name for s in summaries)})", option("--sweep"))
    study = optuna.load_study(study_name=chosen.study_name, storage=storage)
    definition = study.user_attrs.get(ATTR_DEFINITION)
    if definition is None:
        raise SweepError(f"study {chosen.study_name!r} was not made by hpct tune",
                         whole_file(store_path))
    return study, definition


def _show(store_path: Path, name: str | None, top: int, write_best: Path | None,
          tn: Any = None) -> int:
    """The best-trials table, the best as a --set line (and a written config)."""
    from hpct.cli.sweep import _print_table
    from hpct.tune import output
    from hpct.tune.study import best_trial, finished_trials

    study, definition = _load(store_path, name)
    trials = finished_trials(study)
    _print_table(output.table(definition, trials, top))
    best = best_trial(definition["objective"]["direction"], trials)
    if best is None:
        _out.print(f"no feasible trial among {len(trials)}", highlight=False)
        if write_best is not None:
            raise SweepError("no feasible trial to write", option("--write-best"))
        return FAILED
    obj = definition["objective"]
    shown = _relative(Path(definition["config"]))
    _out.print(f"best: trial {best.number}, {obj['aggregate']} {obj['metric']} = "
               f"{best.value:.6g}", highlight=False, soft_wrap=True)
    _out.print(output.set_line(shown, best.params), markup=False, highlight=False,
               soft_wrap=True)
    if write_best is not None:
        _write_best(store_path, study, definition, best, write_best, tn)
    return OK


def _relative(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _write_best(store_path: Path, study: Any, definition: dict[str, Any], best: Any,
                target: Path, tn: Any) -> None:
    from hpct import __version__
    from hpct.atomic import write_text
    from hpct.sweep.axes import format_value
    from hpct.sweep.store import Store
    from hpct.tune import output

    with Store(store_path, create=False) as st:
        _, plan = st.plan(f"tune-{_study_hash(definition)}")
    text = plan["config_text"]
    obj = definition["objective"]
    ident = definition["identity"]
    header = [
        f"Tuned by `hpct tune` (hpct {__version__}): trial {best.number} of study "
        f"{definition['name']!r},",
        f"store {_relative(store_path)}, sampler {definition['sampler']} (seed "
        f"{definition['sampler_seed']}).",
        f"{obj['direction']} {obj['aggregate']} of {obj['metric']} over "
        f"{definition['variants']} variant(s) x seeds {definition['seeds']}: "
        f"{best.value:.6g}",
        f"(over: {', '.join(definition['over']) or 'the config as it is'}"
        + (f"; fixed --set {' '.join(ident['set'])}" if ident["set"] else "") + ").",
        f"From {_relative(Path(definition['config']))}; changed: "
        + ", ".join(f"{k} = {format_value(v)}" for k, v in best.params.items()) + ".",
        "",
    ]
    with placed(option("--write-best")):
        out = output.write_best(text, best.params, header)
        write_text(target, out)
    _say(f"wrote {target}: the config with trial {best.number}'s values")


def _study_hash(definition: dict[str, Any]) -> str:
    import hashlib
    import json

    text = json.dumps(definition["identity"], sort_keys=True, separators=(",", ":"),
                      default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def is_tune_store(path: Path) -> bool:
    """An SQLite file with Optuna's tables next to the run store's."""
    import sqlite3

    if not path.is_file():
        return False
    try:
        uri = f"{path.resolve().as_uri()}?mode=ro"
        db = sqlite3.connect(uri, uri=True)
        try:
            names = {r[0] for r in db.execute(
                "SELECT name FROM sqlite_master WHERE type='table'").fetchall()}
        finally:
            db.close()
    except sqlite3.Error:
        return False
    return {"studies", "trials", "runs"} <= names


def results(store: Path, plot: str | None, out: Path | None, top: int = 10) -> None:
    """``hpct results STORE`` of a study: the table and best; ``--plot history |
    importance | all`` writes the plots."""
    try:
        code = _show(store, None, top, None)
        if plot is not None:
            from hpct.tune import output

            kinds = {"history": ["history"], "importance": ["importance"],
                     "all": ["history", "importance"], "objective": ["history"]}
            if plot not in kinds:
                raise SweepError(f"a study's plots are history (objective against trial), "
                                 f"importance, or all; got {plot!r}", option("--plot"))
            study, definition = _load(store, None)
            from hpct.tune.study import finished_trials

            for kind in kinds[plot]:
                target = out if out is not None and len(kinds[plot]) == 1 else \
                    store.with_name(f"{store.stem}-{kind}.png")
                with placed(option("--plot")):
                    if kind == "history":
                        what = output.plot_history(definition, finished_trials(study), target)
                    else:
                        what = output.plot_importance(definition, study, target)
                _say(f"wrote {target}: {what}")
    except SweepError as exc:
        raise _bad(exc, whole_file(store)) from None
    raise typer.Exit(code)
