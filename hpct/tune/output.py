"""What a study gives back: the best as a ``--set`` line and as a config, a table, plots."""

from __future__ import annotations

import math
import shlex
from typing import Any

from hpct.sweep.axes import format_value
from hpct.sweep.errors import SweepError, option


def set_line(config: str, params: dict[str, Any]) -> str:
    """``hpct run CONFIG --set PATH=VALUE ...`` (values exactly as the runs had them)."""
    parts = ["hpct", "run", config]
    for k, v in params.items():
        parts += ["--set", f"{k}={format_value(v)}"]
    return " ".join(shlex.quote(p) for p in parts)


def _num(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}" if math.isfinite(v) else str(v)
    return str(v)


def table(definition: dict[str, Any], trials: list[Any], top: int = 10) -> Any:
    """The best ``top`` finished trials: feasible and complete first, by objective."""
    from rich.table import Table

    direction = definition["objective"]["direction"]
    paths = [p for p, _ in definition["params"]]
    sign = 1.0 if direction == "minimize" else -1.0

    def key(t: Any) -> tuple[int, float, int]:
        a = t.user_attrs
        rank = 0 if a.get("feasible") and a.get("complete") else 1 if a.get("feasible") else 2
        v = a.get("value")
        return rank, sign * (v if v is not None else math.inf * sign), t.number

    done = sorted(trials, key=key)[:top]
    obj = definition["objective"]
    title = (f"study {definition['name']}: {len(trials)} trials, {obj['direction']} "
             f"{obj['aggregate']} of {obj['metric']} over {definition['variants']} variant"
             f"{'s' if definition['variants'] != 1 else ''} x {len(definition['seeds'])} seed"
             f"{'s' if len(definition['seeds']) != 1 else ''}")
    t = Table(title=title, title_justify="left")
    t.add_column("trial", justify="right")
    t.add_column(obj["aggregate"], justify="right")
    t.add_column("runs", justify="right")
    for p in paths:
        t.add_column(_short(p), justify="right")
    t.add_column("note")
    for tr in done:
        a = tr.user_attrs
        note = "" if a.get("feasible") and a.get("complete") else str(a.get("reason") or "")
        t.add_row(str(tr.number), _num(a.get("value")) if a.get("value") is not None else "—",
                  f"{a.get('runs_done')}/{a.get('runs_total')}",
                  *(_num(tr.params.get(p)) for p in paths), note)
    return t


def _short(path: str) -> str:
    """``levels.lean.controllers.lean.kp`` -> ``lean.kp`` (the column name)."""
    parts = path.split(".")
    return ".".join(parts[-2:]) if len(parts) > 2 else path


# --------------------------------------------------------------------------- write-best


def write_best(text: str, values: dict[str, Any], header: list[str]) -> str:
    """The config text with each ``values`` path's scalar replaced in place (comments,
    layout and every other value kept), a header comment on top (after a leading
    ``# yaml-language-server`` line). SweepError if a path is not written in the file."""
    import yaml

    from hpct.config.overrides import locate

    data = yaml.safe_load(text)
    root = yaml.compose(text)
    edits: list[tuple[int, int, str]] = []
    for path, value in values.items():
        try:
            parent_loc, _, key = locate(data, path.split("."))
        except KeyError as exc:
            raise SweepError(f"{path}: {exc.args[0]}", option("--write-best")) from None
        node = _node(root, [*parent_loc, key])
        if not isinstance(node, yaml.ScalarNode):
            raise SweepError(f"{path} is not written in the config as a value, so it cannot "
                             "be replaced in place; use the --set line", option("--write-best"))
        edits.append((node.start_mark.index, node.end_mark.index, format_value(value)))
    out = text
    for start, end, new in sorted(edits, reverse=True):
        out = out[:start] + new + out[end:]
    check = yaml.safe_load(out)  # the edit changed exactly the tuned values
    expected = yaml.safe_load(text)
    for path, value in values.items():
        parent_loc, _, key = locate(expected, path.split("."))
        _at(expected, parent_loc)[key] = value
    if check != expected:
        raise SweepError("the tuned values could not be written in place (the config uses "
                         "anchors or a layout this writer does not edit); use the --set line",
                         option("--write-best"))
    lines = out.split("\n")
    keep = 1 if lines and lines[0].startswith("# yaml-language-server") else 0
    head = [f"# {h}" if h else "#" for h in header]
    return "\n".join([*lines[:keep], *head, *lines[keep:]])


def _at(data: Any, loc: tuple[Any, ...]) -> Any:
    for k in loc:
        data = data[k]
    return data


def _node(root: Any, loc: list[Any]) -> Any:
    import yaml

    node = root
    for k in loc:
        if isinstance(node, yaml.MappingNode):
            for kn, vn in node.value:
                if isinstance(kn, yaml.ScalarNode) and kn.value == str(k):
                    node = vn
                    break
            else:
                return None
        elif isinstance(node, yaml.SequenceNode) and isinstance(k, int):
            node = node.value[k]
        else:
            return None
    return node


# --------------------------------------------------------------------------- importances


def importances(study: Any) -> tuple[dict[str, float], int]:
    """Parameter importances over the feasible, complete trials (Optuna's PED-ANOVA: how
    much each parameter's distribution in the best 10 % differs from all; no
    scikit-learn needed), by column name, and how many trials they are over."""
    import optuna

    feasible = [t for t in study.get_trials(deepcopy=False)
                if t.user_attrs.get("feasible") and t.user_attrs.get("complete")
                and t.state == optuna.trial.TrialState.COMPLETE]
    if len(feasible) < 2:
        raise SweepError(f"parameter importances need 2 or more feasible trials, the study has "
                         f"{len(feasible)}")
    evaluator = optuna.importance.PedAnovaImportanceEvaluator()
    sub = optuna.create_study(direction=study.direction)
    sub.add_trials(feasible)
    imp = optuna.importance.get_param_importances(sub, evaluator=evaluator, normalize=True)
    return {_short(n): v for n, v in imp.items()}, len(feasible)
