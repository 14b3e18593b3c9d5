"""A study read back from its store (``hpct results STORE``, ``hpct tune --write-best``):
which file is a study's store, the study and its definition, and the config with the best
trial's values written in, under a header saying where they came from."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from hpct.sweep.errors import SweepError, option, placed, whole_file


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


def load_study(store_path: Path, name: str | None) -> tuple[Any, dict[str, Any]]:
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


def relative(path: Path) -> str:
    """``path`` relative to the working directory when it is under it."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def best_config(store_path: Path, definition: dict[str, Any], best: Any) -> str:
    """The study's config with the best trial's values in place, under a header."""
    from hpct import __version__
    from hpct.sweep.axes import format_value
    from hpct.sweep.store import Store
    from hpct.tune import output

    with Store(store_path, create=False) as st:
        _, plan = st.plan(f"tune-{_study_hash(definition)}")
    obj = definition["objective"]
    ident = definition["identity"]
    header = [
        f"Tuned by `hpct tune` (hpct {__version__}): trial {best.number} of study "
        f"{definition['name']!r},",
        f"store {relative(store_path)}, sampler {definition['sampler']} (seed "
        f"{definition['sampler_seed']}).",
        f"{obj['direction']} {obj['aggregate']} of {obj['metric']} over "
        f"{definition['variants']} variant(s) x seeds {definition['seeds']}: "
        f"{best.value:.6g}",
        f"(over: {', '.join(definition['over']) or 'the config as it is'}"
        + (f"; fixed --set {' '.join(ident['set'])}" if ident["set"] else "") + ").",
        f"From {relative(Path(definition['config']))}; changed: "
        + ", ".join(f"{k} = {format_value(v)}" for k, v in best.params.items()) + ".",
        "",
    ]
    with placed(option("--write-best")):
        return output.write_best(plan["config_text"], best.params, header)


def _study_hash(definition: dict[str, Any]) -> str:
    text = json.dumps(definition["identity"], sort_keys=True, separators=(",", ":"),
                      default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]
