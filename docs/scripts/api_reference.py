"""Write docs/api.md, the Python API reference, from the docstrings.

Run: python docs/scripts/api_reference.py          (writes docs/api.md)
     python docs/scripts/api_reference.py --check  (exit 1 if docs/api.md is stale)

tests/test_docs_python.py runs the check, so the reference is current on every commit.
"""

from __future__ import annotations

import importlib
import inspect
import sys
import types
import typing
from pathlib import Path
from typing import Any

from pydantic import BaseModel

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "api.md"

# (module, public names in the order shown); a name may be "public=module.attr"
SECTIONS: list[tuple[str, str, list[str]]] = [
    ("Loading and running", "hpct.experiment", ["load", "Experiment", "Result"]),
    ("Stepping a run", "hpct.simulation", ["Simulation", "SimulationEnded"]),
    ("", "hpct.tick", ["Tick", "Values", "References"]),
    ("Gymnasium environments", "hpct.gym", ["make", "register_envs"]),
    ("", "hpct.gym.env", ["HpctEnv"]),
    ("", "hpct.gym.reward", ["Reward", "Term"]),
    ("A hierarchy as a policy", "hpct.gym.policy", ["Policy"]),
    ("Linear analysis", "hpct.analysis",
     ["analyse", "state_space", "state_space_matrices", "StateSpace", "Analysis",
      "root_locus", "analyse_grid", "AnalysisError"]),
    ("Config models", "hpct.config.models",
     ["Config=ExperimentConfig", "Plant=PlantConfig", "Timing", "Level=LevelConfig",
      "Controller", "Gains=GainsConfig", "Linkage", "Noise=NoiseConfig", "Drive=DriveConfig",
      "Gait", "Steps", "Waypoints", "SineRef", "Sine", "MoveRef", "Move",
      "Disturbance=DisturbanceConfig", "RandomKicks", "Claim=Expectation",
      "Metrics=MetricsConfig"]),
    ("Config errors", "hpct.config.build", ["CodeConfigError"]),
]

HEAD = """# Python API reference

Generated from the docstrings by `python docs/scripts/api_reference.py` (a test checks
that it is current); the guide is `docs/python.md`. Names under `hpct.` are imported on
first use: `hpct.Config` is `hpct.config.models.ExperimentConfig`, `hpct.Simulation` is
`hpct.simulation.Simulation`, and so on (the config models' public names are given
first below).
"""


def _doc(obj: Any) -> str:
    return inspect.cleandoc(obj.__doc__ or "").strip()


def _signature(obj: Any) -> str:
    try:
        return str(inspect.signature(obj))
    except (TypeError, ValueError):
        return "(...)"


def _type(a: Any) -> str:
    """A field's type as written in code, without validation metadata."""
    origin, args = typing.get_origin(a), typing.get_args(a)
    if origin is typing.Annotated:
        return _type(args[0])
    if origin in (typing.Union, types.UnionType):
        return " | ".join(_type(x) for x in args)
    if origin is typing.Literal:
        return " | ".join(repr(x) for x in args)
    if origin is not None:
        return f"{getattr(origin, '__name__', str(origin))}[{', '.join(map(_type, args))}]"
    if a is type(None):
        return "None"
    return a.__name__ if isinstance(a, type) else str(a).replace("typing.", "")


def _model(model: type[BaseModel]) -> list[str]:
    lines = [_doc(model), "", "| field | type | default | |", "|---|---|---|---|"]
    for field, info in model.model_fields.items():
        shown = info.alias or field
        default = "required" if info.is_required() else (
            "(empty)" if info.default_factory is not None else f"`{info.default!r}`")
        what = (info.description or "").replace("|", "\\|").replace("\n", " ")
        shown_type = _type(info.annotation).replace("|", "\\|")
        lines.append(f"| `{shown}` | `{shown_type}` | {default} | {what} |")
    return lines


def _members(cls: type) -> list[str]:
    lines = []
    for attr, value in vars(cls).items():
        if attr.startswith("_") or not (_doc(value) or isinstance(value, property)):
            continue
        if isinstance(value, property):
            lines.append(f"- `{attr}` (property): {_doc(value)}".rstrip(": "))
        elif callable(value):
            doc = " ".join(_doc(value).split())
            lines.append(f"- `{attr}{_signature(value)}`: {doc}")
    return lines


def _entry(module: Any, spec: str) -> list[str]:
    public, _, attr = spec.partition("=")
    attr = attr or public
    obj = getattr(module, attr)
    title = public if public == attr else f"{public} ({module.__name__}.{attr})"
    if isinstance(obj, type) and issubclass(obj, BaseModel):
        return [f"### `{title}`", "", *_model(obj), ""]
    if isinstance(obj, type):
        init = "" if issubclass(obj, BaseException) else _signature(obj)
        out = [f"### `{title}{init}`", "", _doc(obj), ""]
        members = _members(obj)
        return out + ([*members, ""] if members else [])
    return [f"### `{title}{_signature(obj)}`", "", _doc(obj), ""]


def render() -> str:
    lines = [HEAD]
    for section, module_name, names in SECTIONS:
        module = importlib.import_module(module_name)
        if section:
            lines += [f"## {section}", ""]
        lines += [f"Module `{module_name}`. {_first(module)}", ""]
        for spec in names:
            lines += _entry(module, spec)
    text = "\n".join(lines)
    while "\n\n\n" in text:
        text = text.replace("\n\n\n", "\n\n")
    return text.rstrip() + "\n"


def _first(module: Any) -> str:
    doc = _doc(module)
    return doc.split("\n\n")[0].replace("\n", " ") if doc else ""


def main(argv: list[str]) -> int:
    text = render()
    if "--check" in argv:
        if not OUT.exists() or OUT.read_text() != text:
            print(f"{OUT.relative_to(ROOT)} is stale: run python docs/scripts/api_reference.py")
            return 1
        return 0
    OUT.write_text(text)
    print(f"wrote {OUT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
