"""Drive a study: Optuna asks for parameters, hpct's executors run them, the store keeps them.

One SQLite file holds both halves of a study: Optuna's tables (studies, trials, params,
values; its RDB storage) and the sweep store's (``meta``, ``sweeps``, ``runs``: every run
of every trial, keyed by the run id, a hash of the config text, the fixed overrides, the
point and the seed). The table names do not overlap, so one file is one study: copy it
and you have the search and every run it made; ``hpct results FILE`` reads both.

A trial is its parameters on every variant (``over:``) with every seed. Its runs are fed
to one pool of workers that lives for the whole study; with N workers a new trial is asked
for as soon as fewer than N of the open trials' runs are left, so the pool stays busy. With
one worker, trials run one after another, ask, run, tell: the study is reproducible trial
for trial from a sampler seed.

A run is infeasible when it fails (diverges, raises, dies, times out), its plant falls, or
(``claims``) a claim of the config's ``expect:`` fails; a trial with an infeasible run is
infeasible. That is a constraint (TPE's ``constraints_func``: the number of infeasible
runs), not a penalty in the objective. CMA-ES has no constraints: there an infeasible
trial is told as failed, so it is resampled. With ``early_stop`` a trial stops at its
first infeasible run once some trial is feasible, and (worst-case objective) once one
run is already worse than the best feasible trial: either way it can no longer win. Before
any trial is feasible, every run of a trial runs, and the number of infeasible runs (the
constraint) tells the sampler how far from feasible it is. The variants that were worst in
earlier trials run first, so such trials stop after a run or two.

A study killed mid-trial leaves that trial RUNNING in the store; the next invocation marks
it failed and asks for the same parameters again, whose finished runs the store already
has. ``trials`` counts finished trials, so the count continues where it stopped.
"""

from __future__ import annotations

import math
import time
from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hpct import __version__
from hpct.sweep.axes import format_value
from hpct.sweep.errors import SweepError, whole_file
from hpct.sweep.executors import LocalExecutor, RayExecutor, Task
from hpct.sweep.plan import RunIds
from hpct.sweep.store import Store
from hpct.tune.spec import Point, Tune
from hpct.tune.storage import (
    ATTR_DEFINITION,
    DEFINITION_KEYS,
    definition,
    import_optuna,
    plan,
)

ATTR_STUDY = "hpct_study"  # the study's identity hash (a resumed store must match it)


def default_store(tune: Tune, root: str | Path = "runs") -> Path:
    return Path(root) / "tunes" / f"{tune.name}.sqlite"


def sweep_id(tune: Tune) -> str:
    return f"tune-{tune.study_id()}"


@dataclass
class RunPlan:
    run_id: str
    variant: int
    seed_index: int
    seed: int
    point: Point
    overrides: tuple[str, ...]


@dataclass
class Verdict:
    """One finished run of a trial as the objective sees it."""

    value: float | None
    reason: str | None  # why the run is infeasible (None: feasible)


@dataclass
class OpenTrial:
    trial: Any
    params: dict[str, Any]
    runs: list[RunPlan]
    queued: set[str] = field(default_factory=set)
    inflight: set[str] = field(default_factory=set)
    verdicts: dict[str, Verdict] = field(default_factory=dict)
    stopped: str | None = None


@dataclass
class TrialResult:
    number: int
    params: dict[str, Any]
    value: float
    feasible: bool
    complete: bool
    runs_done: int
    runs_total: int
    reason: str | None
    worst_variant: int | None


@dataclass
class StudyReport:
    previous: int  # finished trials before this invocation
    finished: list[TrialResult] = field(default_factory=list)
    runs: int = 0  # runs simulated (not found in the store)
    cached: int = 0  # runs found in the store
    recovered: int = 0  # trials a killed invocation left open
    elapsed: float = 0.0


Listener = Callable[[TrialResult, "Best | None"], None]
Ticker = Callable[[float, float], None]  # (trials done, counting open trials' share; aim)


@dataclass(frozen=True)
class Best:
    number: int
    value: float
    params: dict[str, Any]


def make_sampler(tune: Tune, optuna: Any, resumed: int = 0) -> Any:
    """The study's sampler; resumed after ``resumed`` trials, its seed is drawn from the
    sampler seed and that count: the study goes on with new parameters, not the first
    trials' again."""
    seed = tune.sampler_seed
    if seed is not None and resumed:
        import numpy as np

        seed = int(np.random.SeedSequence([seed, resumed]).generate_state(1)[0])
    if tune.sampler == "cmaes":
        try:
            import cmaes  # noqa: F401
        except ImportError:
            raise SweepError("the cmaes sampler needs the cmaes package: pip install "
                             "'hpct[tune]'", "--sampler:1:1") from None
        return optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False)
    if tune.sampler == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    import warnings

    with warnings.catch_warnings():  # multivariate TPE is "experimental" in Optuna's terms
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        if _has_set_constraint(optuna):  # Optuna 5: the sampler reads trial.constraints
            return optuna.samplers.TPESampler(seed=seed, multivariate=True)
        return optuna.samplers.TPESampler(seed=seed, multivariate=True,
                                          constraints_func=_constraints)


def _has_set_constraint(optuna: Any) -> bool:
    return hasattr(optuna.trial.Trial, "set_constraint")


def _constraints(trial: Any) -> list[float]:
    return [float(trial.user_attrs.get("constraint", 0.0))]


def distributions(tune: Tune, optuna: Any) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for p in tune.params:
        if p.integer:
            out[p.path] = optuna.distributions.IntDistribution(int(p.low), int(p.high), log=p.log)
        else:
            out[p.path] = optuna.distributions.FloatDistribution(p.low, p.high, log=p.log)
    return out


def open_study(tune: Tune, store_path: Path, *, create: bool = True) -> Any:
    """The Optuna study in ``store_path`` (made if missing); SweepError if the store holds a
    study of this name with other settings."""
    optuna = import_optuna()
    url = f"sqlite:///{store_path.resolve()}"
    storage = optuna.storages.RDBStorage(url, engine_kwargs={"connect_args": {"timeout": 30}})
    study = optuna.create_study(study_name=tune.name, storage=storage, load_if_exists=True,
                                direction=tune.objective.direction,
                                sampler=make_sampler(tune, optuna))
    if study.trials:
        study.sampler = make_sampler(tune, optuna, resumed=len(study.trials))
    stored = study.user_attrs.get(ATTR_STUDY)
    if stored is None:
        if study.trials:
            raise SweepError(f"study {tune.name!r} in this store was not made by hpct tune",
                             whole_file(store_path))
        study.set_user_attr(ATTR_STUDY, tune.study_id())
        study.set_user_attr(ATTR_DEFINITION, definition(tune))
    elif not isinstance(study.user_attrs.get(ATTR_DEFINITION), dict) or any(
            k not in study.user_attrs[ATTR_DEFINITION] for k in DEFINITION_KEYS):
        raise SweepError(f"this store's study {tune.name!r} is damaged (its definition)",
                         whole_file(store_path))
    elif stored != tune.study_id():
        old = study.user_attrs.get(ATTR_DEFINITION, {}).get("identity", {})
        new = tune.identity()
        changed = [k for k in new if old.get(k) != new[k]] or ["settings"]
        raise SweepError(f"this store's study {tune.name!r} was made with other "
                         f"{', '.join(changed)}: give a new --store (or remove this one) to "
                         "start a new study", whole_file(store_path))
    return study


def finished_trials(study: Any) -> list[Any]:
    """Trials this code finished (feasible or not), in trial order."""
    return [t for t in study.get_trials(deepcopy=False) if t.user_attrs.get("hpct_done")]


def best_trial(tune_direction: str, trials: list[Any]) -> Best | None:
    """The best feasible trial whose every run ran (lowest number among ties)."""
    best: Best | None = None
    for t in trials:
        if not (t.user_attrs.get("feasible") and t.user_attrs.get("complete")):
            continue
        value = float(t.user_attrs["value"])
        if best is None or (value < best.value if tune_direction == "minimize"
                            else value > best.value):
            best = Best(t.number, value, dict(t.params))
    return best


class Driver:
    """One invocation of a study (see the module docstring)."""

    def __init__(self, tune: Tune, store_path: Path, executor: LocalExecutor | RayExecutor,
                 workers: int, listener: Listener | None = None, ticker: Ticker | None = None
                 ) -> None:
        self.tune, self.ticker = tune, ticker
        self.store_path = store_path
        self.executor = executor
        self.workers = max(1, workers)
        self.listener = listener
        self.optuna = import_optuna()
        self.ids = RunIds(tune.config_hash, tune.fixed)
        self.sweep_id = sweep_id(tune)
        self.pending: deque[Task] = deque()
        self.open: dict[int, OpenTrial] = {}
        self.by_run: dict[str, list[int]] = {}  # run id -> open trials waiting for it
        self.worst_counts: Counter[int] = Counter()
        self.best: Best | None = None
        self.done = 0
        self.t0 = time.time()

    def run(self) -> StudyReport:
        with Store(self.store_path, kind="tune", exclusive=True) as store:
            self.store = store
            store.check_code_version(__version__)
            store.save_plan(self.sweep_id, plan(self.tune))
            self.study = open_study(self.tune, self.store_path)
            self.dists = distributions(self.tune, self.optuna)
            recovered = self._recover()
            previous = finished_trials(self.study)
            self.done = len(previous)
            self.best = best_trial(self.tune.objective.direction, previous)
            for t in previous:
                wv = t.user_attrs.get("worst_variant")
                if wv is not None:
                    self.worst_counts[int(wv)] += 1
            if self.tune.baseline is not None and not self.study.trials:
                self.study.enqueue_trial(dict(self.tune.baseline))
            self.report = StudyReport(previous=self.done, recovered=recovered)
            self._feed()
            if self.pending:
                self.executor.run(self.pending, self._on_start, self._on_done)
            self.report.elapsed = time.time() - self.t0
            return self.report

    # ----------------------------------------------------------------- trials

    def _recover(self) -> int:
        """Trials left RUNNING by a killed invocation: failed, and asked again."""
        n = 0
        for t in self.study.get_trials(deepcopy=False):
            if t.state == self.optuna.trial.TrialState.RUNNING:
                self.study.tell(t.number, state=self.optuna.trial.TrialState.FAIL)
                self.study.enqueue_trial(dict(t.params), skip_if_exists=False)
                n += 1
        return n

    def _budget_left(self) -> bool:
        if self.done + len(self.open) >= self.tune.trials:
            return False
        return not (self.tune.timeout and time.time() - self.t0 > self.tune.timeout)

    def _busy(self) -> int:
        return sum(len(o.inflight) for o in self.open.values())

    def _feed(self) -> None:
        """Ask for trials while the pool would otherwise idle."""
        while not self.pending and self._busy() < self.workers and self._budget_left():
            self._ask()

    def _order(self) -> list[int]:
        n = len(self.tune.variants)
        if not self.tune.early_stop:
            return list(range(n))
        return sorted(range(n), key=lambda i: (-self.worst_counts[i], i))

    def _ask(self) -> None:
        trial = self.study.ask(self.dists)
        params = {p.path: trial.params[p.path] for p in self.tune.params}
        runs: list[RunPlan] = []
        for vi in self._order():
            point = {**self.tune.variants[vi], **params}
            text = self.ids.point_text(point)
            overrides = (*self.tune.fixed,
                         *(f"{k}={format_value(v)}" for k, v in point.items()))
            for si, seed in enumerate(self.tune.seeds):
                runs.append(RunPlan(self.ids.of_seed(text, seed), vi, si, seed, point,
                                    overrides))
        ot = OpenTrial(trial, params, runs)
        self.open[trial.number] = ot
        stored = {r.run_id: r for r in self.store.runs([r.run_id for r in runs])
                  if r.status == "ok"}
        for r in runs:
            self.by_run.setdefault(r.run_id, []).append(trial.number)
        for r in runs:
            if ot.stopped:
                break
            row = stored.get(r.run_id)
            if row is not None:
                self.report.cached += 1
                self._land(r.run_id, {"status": "ok", "run_status": row.run_status,
                                      "metrics": row.metrics, "error": None})
                continue
            if any(r.run_id in o.queued or r.run_id in o.inflight
                   for n, o in self.open.items() if n != trial.number):
                ot.queued.add(r.run_id)  # another open trial runs it: wait for that
                continue
            ot.queued.add(r.run_id)
            self.pending.append({
                "run_id": r.run_id, "config": str(self.tune.config),
                "text": self.tune.config_text, "overrides": list(r.overrides),
                "seed": r.seed, "die": None, "analysis": False, "trial": trial.number,
                "variant": r.variant, "seed_index": r.seed_index,
            })
        self._maybe_finish(trial.number)

    def _on_start(self, task: Task) -> None:
        for n in self.by_run.get(task["run_id"], []):
            o = self.open.get(n)
            if o is not None and task["run_id"] in o.queued:
                o.queued.discard(task["run_id"])
                o.inflight.add(task["run_id"])

    def _on_done(self, task: Task, outcome: dict[str, Any]) -> bool:
        rp = next(r for r in self.open[task["trial"]].runs if r.run_id == task["run_id"]) \
            if task["trial"] in self.open else None
        self.store.record(
            run_id=task["run_id"], sweep_id=self.sweep_id, point_index=task["trial"],
            seed_index=task["seed_index"], point=rp.point if rp else {}, seed=task["seed"],
            status=outcome["status"], run_status=outcome.get("run_status"),
            metrics=outcome.get("metrics"), wall_time=outcome.get("wall_time"),
            error=outcome.get("error"), detail=outcome.get("detail"),
            worker=outcome.get("worker"), started=None,
        )
        self.report.runs += 1
        self._land(task["run_id"], outcome)
        self._feed()
        self._tick()
        return True

    def _tick(self) -> None:
        """Tell the ticker this invocation's trials done (open ones by their runs' share)."""
        if self.ticker is not None:
            share = sum(len(o.verdicts) / len(o.runs) for o in self.open.values() if o.runs)
            self.ticker(self.done - self.report.previous + share,
                        max(0, self.tune.trials - self.report.previous))

    def _land(self, run_id: str, outcome: dict[str, Any]) -> None:
        """A run's outcome reaches every open trial that waits for it."""
        verdict = self._verdict(outcome)
        for n in list(self.by_run.get(run_id, [])):
            o = self.open.get(n)
            if o is None:
                continue
            o.queued.discard(run_id)
            o.inflight.discard(run_id)
            if o.stopped is None or run_id not in o.verdicts:
                o.verdicts[run_id] = verdict
            if o.stopped is None and self.tune.early_stop:
                o.stopped = self._stop_reason(o)
                if o.stopped is not None:
                    self._drop_queued(o)
            self._maybe_finish(n)

    def _verdict(self, outcome: dict[str, Any]) -> Verdict:
        metrics = outcome.get("metrics") or {}
        if outcome["status"] != "ok":
            return Verdict(None, outcome.get("error") or str(outcome.get("run_status")))
        if (metrics.get("plant") or {}).get("fell") is True:
            return Verdict(None, "the plant fell")
        if self.tune.claims and metrics.get("passed") is False:
            first: dict[str, Any] = next((e for e in metrics.get("expectations") or []
                                          if e.get("passed") is False), {})
            how = "not evaluated" if first.get("evaluated") is False else "failed"
            return Verdict(None, f"claim {how}: {first.get('claim', '?')}")
        value = self.tune.objective.of_run(metrics)
        if value is None:
            return Verdict(None, f"no value of {self.tune.objective.text}")
        return Verdict(value, None)

    def _stop_reason(self, o: OpenTrial) -> str | None:
        """Why the trial can stop now: it cannot beat the best feasible trial (an
        infeasible trial never does; before any trial is feasible, every run of an
        infeasible trial runs, so the number that fail grades how far it is from
        feasible)."""
        if self.best is None:
            return None
        if any(v.reason is not None for v in o.verdicts.values()):
            return "infeasible"
        obj = self.tune.objective
        if obj.aggregate == "worst" and len(o.verdicts) < len(o.runs):
            partial = obj.of_trial([v.value for v in o.verdicts.values() if v.value is not None])
            if obj.better(self.best.value, partial):
                return "cannot beat the best"
        return None

    def _drop_queued(self, o: OpenTrial) -> None:
        """Take a stopped trial's runs that no other open trial waits for off the queue."""
        keep = {rid for n, other in self.open.items() if other is not o and other.stopped is None
                for rid in other.queued}
        drop = {rid for rid in o.queued if rid not in keep}
        if drop:
            left = [t for t in self.pending if t["run_id"] not in drop]
            self.pending.clear()
            self.pending.extend(left)
        o.queued -= drop

    def _maybe_finish(self, number: int) -> None:
        o = self.open.get(number)
        if o is None or o.queued or o.inflight:
            return
        if o.stopped is None and len(o.verdicts) < len(o.runs):
            return
        del self.open[number]
        obj = self.tune.objective
        verdicts = [o.verdicts[r.run_id] for r in o.runs if r.run_id in o.verdicts]
        values = [v.value for v in verdicts if v.value is not None]
        bad = [(r, o.verdicts[r.run_id].reason) for r in o.runs
               if r.run_id in o.verdicts and o.verdicts[r.run_id].reason is not None]
        value = obj.of_trial(values)
        feasible = not bad
        complete = len(verdicts) == len(o.runs)
        worst_variant = None
        if bad:
            worst_variant = bad[0][0].variant
        elif values:
            pick = max if obj.direction == "minimize" else min
            worst_run = pick((r for r in o.runs if r.run_id in o.verdicts),
                             key=lambda r: o.verdicts[r.run_id].value or 0.0)
            worst_variant = worst_run.variant
        reason = bad[0][1] if bad else o.stopped
        t = o.trial
        t.set_user_attr("hpct_done", True)
        t.set_user_attr("feasible", feasible)
        t.set_user_attr("complete", complete)
        t.set_user_attr("constraint", float(len(bad)))
        if _has_set_constraint(self.optuna):
            t.set_constraint("infeasible_runs", float(len(bad)))
        t.set_user_attr("value", value if math.isfinite(value) else None)
        t.set_user_attr("runs_done", len(verdicts))
        t.set_user_attr("runs_total", len(o.runs))
        t.set_user_attr("worst_variant", worst_variant)
        t.set_user_attr("reason", reason)
        if bad:
            r0 = bad[0][0]
            t.set_user_attr("infeasible_run", {"variant": r0.variant, "seed": r0.seed,
                                               "point": {k: v for k, v in r0.point.items()
                                                         if k not in o.params}})
        t.set_user_attr("run_ids", [r.run_id for r in o.runs if r.run_id in o.verdicts])
        if self.tune.sampler == "cmaes" and not feasible:
            self.study.tell(t, state=self.optuna.trial.TrialState.FAIL)
        else:
            self.study.tell(t, value)
        if worst_variant is not None:
            self.worst_counts[worst_variant] += 1
        self.done += 1
        if feasible and complete and (self.best is None or obj.better(value, self.best.value)):
            self.best = Best(t.number, value, dict(o.params))
        result = TrialResult(t.number, dict(o.params), value, feasible, complete,
                             len(verdicts), len(o.runs), reason, worst_variant)
        self.report.finished.append(result)
        if self.listener is not None:
            self.listener(result, self.best)


def run_study(tune: Tune, store_path: Path, executor: LocalExecutor | RayExecutor,
              workers: int, listener: Listener | None = None, ticker: Ticker | None = None
              ) -> StudyReport:
    """Run (or resume) the study (``listener``: each finished trial; ``ticker``: progress
    after each run); a store that cannot be used is a located SweepError."""
    from hpct.tune.storage import store_errors

    with store_errors(store_path):
        return Driver(tune, store_path, executor, workers, listener, ticker).run()
