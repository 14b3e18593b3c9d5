"""Property-based fuzzing of the config loader (issue 14): random YAML text, random YAML
documents and random mutations of every shipped config never raise anything but the
project's own ConfigError, and every problem names the file and a line in it.

2,200 examples in all (fixed by ``derandomize``, so CI runs the same ones each time; set
``HPCT_FUZZ_RANDOM=1`` to draw new ones locally).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hpct.config.errors import ConfigError
from hpct.config.loader import load_config

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted((ROOT / "configs").glob("*.yaml"))
TEXTS = [p.read_text() for p in SHIPPED]
FILE = "fuzz.yaml"

SETTINGS = settings(deadline=None, derandomize=not os.environ.get("HPCT_FUZZ_RANDOM"),
                    database=None, suppress_health_check=[HealthCheck.too_slow])


def loads_or_refuses(text: str, overrides: list[str] | None = None) -> None:
    """Valid, or a ConfigError whose every problem names the file (or --set, or a base it
    extends) and a line in it."""
    try:
        load_config(FILE, overrides, text=text)
    except ConfigError as exc:
        assert exc.problems
        for p in exc.problems:
            assert p.file in (FILE, "--set", "--seed") or Path(p.file).is_file(), p
            assert p.line >= 1 and p.col >= 1, p
            if p.file != FILE and Path(p.file).is_file():
                text = Path(p.file).read_text(errors="replace")
            if p.file not in ("--set", "--seed"):
                assert p.line <= text.count("\n") + 2, p
            assert "\n" not in str(p), p


SCALARS = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.sampled_from(["linear", "point_mass", "identity", "jacobian", "steps", "kp", "mass.x",
                     "pybullet", "legged", "pymunk", "pendulum", "remove_leg", "leg0",
                     "two_level", "hpct:backhoe", "backhoe4.yaml", "configs/pendulum.yaml"]),
)
KEYS = st.sampled_from(["name", "seed", "plant", "backend", "model", "params", "timing",
                        "duration", "physics_dt", "control_dt", "levels", "controllers",
                        "perceive", "kp", "ki", "kd", "limit", "linkage", "references",
                        "steps", "disturbances", "kind", "target", "at", "value", "expect",
                        "metric", "gait", "period", "duty", "pattern", "mass", "extends",
                        "remove"]) | st.text(
                            max_size=6)
DOCS = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=4)
                    | st.dictionaries(KEYS, inner, max_size=5), max_leaves=25)


@settings(SETTINGS, max_examples=300)
@given(st.text(max_size=200))
def test_random_text(text: str) -> None:
    loads_or_refuses(text)


@settings(SETTINGS, max_examples=200)
@given(st.dictionaries(KEYS, DOCS, max_size=8))
def test_random_documents(data: dict[str, Any]) -> None:
    loads_or_refuses(yaml.safe_dump(data, allow_unicode=True))


TOKENS = st.sampled_from([
    ".nan", ".inf", "-.inf", "1e9", "1e-300", "-1", "0", "9" * 30, "null", "[]", "{}", "[[",
    "}", ": ", "\n", "\t", "- ", "&a", "*a", "!!python/none", "'", '"', "#", "\x00", "\x07",
    "leg9", "remove_leg", "999999999", "-0.0", "true", "~", "<<: *a", "?", "|", ">",
])


@settings(SETTINGS, max_examples=1400)
@given(st.integers(0, len(TEXTS) - 1), st.data())
def test_mutated_shipped_configs(index: int, data: st.DataObject) -> None:
    text = TEXTS[index]
    for _ in range(data.draw(st.integers(1, 3), label="edits")):
        at = data.draw(st.integers(0, len(text)), label="at")
        kind = data.draw(st.sampled_from(["insert", "delete", "replace"]), label="kind")
        token = data.draw(TOKENS | st.text(max_size=4), label="token")
        span = data.draw(st.integers(0, 12), label="span")
        if kind == "insert":
            text = text[:at] + token + text[at:]
        elif kind == "delete":
            text = text[:at] + text[at + span:]
        else:
            text = text[:at] + token + text[at + max(1, len(token)):]
    loads_or_refuses(text)


@settings(SETTINGS, max_examples=300)
@given(st.integers(0, len(TEXTS) - 1), st.lists(st.tuples(
    st.sampled_from(["seed", "timing.duration", "timing.physics_dt", "timing.control_dt",
                     "plant.params", "levels", "references", "disturbances", "expect",
                     "levels.0.controllers", "levels.0.name", "metrics.plant_window",
                     "nothere.x"]),
    TOKENS | st.text(max_size=8)), min_size=1, max_size=3))
def test_random_set_values(index: int, sets: list[tuple[str, str]]) -> None:
    loads_or_refuses(TEXTS[index], [f"{path}={value}" for path, value in sets])
