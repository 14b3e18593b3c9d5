"""What a study's store holds (its definition and plan row), reading it without writing to
it, and what a damaged one raises.

``hpct results`` opens a study's SQLite file read-only (immutable when no writer has a
-wal file beside it): no -wal or -shm file appears, and a file that is not a study store
(a foreign database with tables of the same names) is refused before Optuna could create
its tables in it.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from hpct import __version__
from hpct.sweep.errors import SweepError, whole_file
from hpct.tune.spec import Tune

ATTR_DEFINITION = "hpct_definition"  # the study attribute holding what it was made from


def import_optuna() -> Any:
    try:
        import optuna
    except ImportError:
        raise SweepError("hpct tune needs Optuna: install the extra, pip install 'hpct[tune]'",
                         "hpct tune:1:1") from None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def definition(tune: Tune) -> dict[str, Any]:
    """What ``hpct results`` shows of a study (stored with it)."""
    return {
        "name": tune.name, "config": str(tune.config), "source":
        None if tune.source is None else str(tune.source), "hpct_version": __version__,
        "identity": tune.identity(), "over": list(tune.over_text),
        "params": [[p.path, p.spec()] for p in tune.params],
        "objective": {"direction": tune.objective.direction, "metric": tune.objective.text,
                      "aggregate": tune.objective.aggregate_text},
        "variants": len(tune.variants), "seeds": list(tune.seeds), "sampler": tune.sampler,
        "sampler_seed": tune.sampler_seed, "claims": tune.claims,
    }


def plan(tune: Tune) -> dict[str, Any]:
    """The sweep-store plan row of a study (``kind: tune``)."""
    return {
        "kind": "tune", "name": tune.name, "config": str(tune.config),
        "config_hash": tune.config_hash, "config_text": tune.config_text,
        "hpct_version": __version__, "set": list(tune.fixed),
        "metrics": list(tune.objective.metrics), "runs": [], "axes": [],
        "study": tune.name,
    }


def storage_errors() -> tuple[type[BaseException], ...]:
    """What a damaged, read-only or full store raises from Optuna's storage or SQLite."""
    import sqlite3

    import sqlalchemy.exc

    optuna = import_optuna()
    return (sqlite3.Error, sqlalchemy.exc.SQLAlchemyError,
            optuna.exceptions.StorageInternalError, optuna.exceptions.UpdateFinishedTrialError,
            RuntimeError)  # Optuna's "table schema" check of a damaged alembic_version


@contextlib.contextmanager
def store_errors(store_path: Path) -> Iterator[None]:
    """A store Optuna or SQLite cannot use (damaged, read-only, full) as a SweepError."""
    try:
        yield
    except storage_errors() as exc:
        raise SweepError(f"cannot use the store: {one_line(exc)}", whole_file(store_path)) \
            from None
    except (ValueError, LookupError, TypeError, AttributeError) as exc:  # damaged rows
        if isinstance(exc, SweepError):
            raise
        raise SweepError(f"damaged store: {one_line(exc)}", whole_file(store_path)) from None


def one_line(exc: BaseException) -> str:
    text = " ".join(str(getattr(exc, "orig", None) or exc).split())
    return text if len(text) < 300 else text[:297] + "..."


DEFINITION_KEYS = ("name", "config", "identity", "over", "params", "objective", "variants",
                   "seeds", "sampler", "sampler_seed")


def load_study(store_path: Path, name: str | None = None) -> tuple[Any, dict[str, Any]]:
    """A study (the named one, or the store's latest) and its definition, read without
    writing anything in or beside the store; a store that is not a study, or a damaged
    one, is a located SweepError."""
    from hpct.sweep.errors import option
    from hpct.sweep.store import read_only_uri, store_kind

    where = whole_file(store_path)
    if store_kind(store_path) != "tune":
        raise SweepError("not a study store (hpct tune)", where)
    optuna = import_optuna()
    try:
        uri = read_only_uri(store_path).removeprefix("file://")  # /abs/path?mode=ro...
        storage = optuna.storages.RDBStorage(f"sqlite:///file:{uri}&uri=true")
        summaries = optuna.get_all_study_summaries(storage, include_best_trial=False)
        if not summaries:
            raise SweepError("no study recorded", where)
        chosen = next((x for x in summaries if x.study_name == name), None) if name else \
            summaries[-1]
        if chosen is None:
            raise SweepError(f"no study {name!r} (studies: "
                             f"{', '.join(x.study_name for x in summaries)})",
                             option("--sweep"))
        found = optuna.load_study(study_name=chosen.study_name, storage=storage)
        definition = found.user_attrs.get(ATTR_DEFINITION)
        found.get_trials(deepcopy=False)
    except storage_errors() as exc:
        raise SweepError(f"damaged or unreadable store: {one_line(exc)}", where) from None
    except (ValueError, LookupError, TypeError, AttributeError) as exc:
        if isinstance(exc, SweepError):
            raise
        raise SweepError(f"damaged store: {one_line(exc)}", where) from None
    if not isinstance(definition, dict) or any(k not in definition for k in DEFINITION_KEYS):
        raise SweepError(f"study {chosen.study_name!r} was not made by hpct tune (or its "
                         "definition is damaged)", where)
    return found, definition
