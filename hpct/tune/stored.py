"""A study read back from its store (``hpct results STORE``, ``hpct tune --write-best``):
which file is a study's store, the study and its definition, and the config with the best
trial's values written in, under a header saying where they came from."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from hpct.sweep.errors import option, placed


def is_tune_store(path: Path) -> bool:
    """A study's store: Optuna's tables next to the run store's (read only to tell)."""
    from hpct.sweep.store import store_kind

    return store_kind(path) == "tune"


def load_study(store_path: Path, name: str | None) -> tuple[Any, dict[str, Any]]:
    """The study (the named one, or the store's only/latest) and its definition, read
    without writing to the store (:func:`hpct.tune.storage.load_study`)."""
    from hpct.tune.storage import load_study as load

    return load(store_path, name)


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

    with Store(store_path, create=False, kind="tune") as st:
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
