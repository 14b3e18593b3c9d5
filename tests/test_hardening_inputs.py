"""Hostile inputs, round two (issue 29, items 2, 5 and 12): ``dot`` has a time limit, huge
inputs are refused before the long work, and a plant parameter's number is bounded so the
engines' arithmetic cannot overflow into a traceback.
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

import hpct
from hpct.cli import app
from tests.conftest import CONFIGS

runner = CliRunner()
LOCATED = re.compile(r"^\S.*:\d+:\d+: \S")


def invoke(args: list[str]) -> tuple[int, str, str]:
    result = runner.invoke(app, args)
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        result.exception)
    return result.exit_code, result.stdout, result.stderr


# ----------------------------------------------------------------------------- item 2

FAKE_DOTS = {
    "sleeps": "#!/bin/sh\nsleep 600\n",
    "sleeps_without_reading": "#!/bin/sh\nexec 0<&-\nsleep 600\n",
    "child_keeps_the_output_open": "#!/bin/sh\n(sleep 600) &\necho '<svg/>'\nwait\n",
    "writes_for_ever": "#!/bin/sh\nyes\n",
}


@pytest.fixture(params=list(FAKE_DOTS))
def bad_dot(request: pytest.FixtureRequest, tmp_path: Path,
            monkeypatch: pytest.MonkeyPatch) -> str:
    from hpct.viz import diagram

    folder = tmp_path / "bin"
    folder.mkdir()
    (folder / "dot").write_text(FAKE_DOTS[request.param])
    (folder / "dot").chmod(0o755)
    monkeypatch.setenv("PATH", f"{folder}{os.pathsep}{os.environ['PATH']}")
    monkeypatch.setattr(diagram, "DOT_TIMEOUT", 0.5)
    monkeypatch.setattr(diagram, "DOT_OUTPUT_LIMIT", 1 << 20)
    return request.param


def test_dot_has_a_time_limit(bad_dot: str, tmp_path: Path) -> None:
    """`hpct diagram`, `run --report` and `report` end within seconds whatever `dot` does;
    the page says why it has no diagram."""
    start = time.monotonic()
    code, _, err = invoke(["diagram", "two_level", "-o", str(tmp_path / "d.svg")])
    assert code == 1 and "dot" in err and "Traceback" not in err, (code, err)
    d = tmp_path / "r"
    code, _, err = invoke(["run", "two_level", "--set", "timing.duration=0.2", "--report",
                           str(d), "--json"])
    assert code in (0, 1), err
    assert "No diagram: dot " in (d / "report.html").read_text()
    code, _, err = invoke(["report", str(d)])
    assert code == 0, err
    assert time.monotonic() - start < 30


# ----------------------------------------------------------------------------- item 5


def _plain_list(n: int) -> str:
    return (CONFIGS / "two_level.yaml").read_text() + "extra:\n" + "  - 1\n" * n


def _flow_list(n: int) -> str:
    return (CONFIGS / "two_level.yaml").read_text() + "extra: [" + "1," * n + "1]\n"


def _nested_mappings(n: int) -> str:
    return (CONFIGS / "two_level.yaml").read_text() + "extra:\n" + "".join(
        f"  k{i}: {{a: 1}}\n" for i in range(n // 2))


@pytest.mark.parametrize("make", [_plain_list, _flow_list, _nested_mappings])
def test_a_huge_document_is_refused_before_it_is_built(make: object, tmp_path: Path) -> None:
    """300k values: refused at the value past the limit (20,000 written values), not blamed
    on aliases, and in far less time than building them (31 s before)."""
    from hpct.config.errors import ConfigError
    from hpct.config.loader import load_config

    assert callable(make)
    path = tmp_path / "huge.yaml"
    path.write_text(make(300_000))
    start = time.monotonic()
    with pytest.raises(ConfigError) as info:
        load_config(path)
    took = time.monotonic() - start
    (problem,) = info.value.problems
    assert "more than 20000 values" in problem.message and "alias" not in problem.message
    assert problem.line > 1 and took < 15, (problem, took)


def test_a_config_file_has_a_size_limit(tmp_path: Path) -> None:
    code, _, err = invoke(["validate", "/dev/zero"])
    assert code == 2 and err.startswith("/dev/zero:1:1: more than"), err
    big = tmp_path / "big.yaml"
    big.write_bytes(b"# " + b"x" * (17 << 20) + b"\n")
    code, _, err = invoke(["validate", str(big)])
    assert code == 2 and "bytes" in err, err


@pytest.mark.parametrize("path", [
    ".".join(["a"] * 50_000),  # 50,000 segments
    "levels." + ".".join(["0"] * 20_000),
    "plant.params." + "x" * 200_000,  # one huge segment
    ".".join(["levels", "velocity", *["controllers"] * 150]),
])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_huge_set_path_is_refused_quickly_in_one_short_line(path: str, command: str) -> None:
    start = time.monotonic()
    code, _, err = invoke([command, "two_level", "--set", f"{path}=1"])
    took = time.monotonic() - start
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and LOCATED.match(lines[0]), err[:500]
    assert lines[0].startswith("--set:1:1: ") and len(lines[0]) < 2000, lines[0][:500]
    assert took < 5, took


# ----------------------------------------------------------------------------- item 12

PYMUNK = ["pendulum", "backhoe", "biped2d"]


def _float_params(name: str) -> list[tuple[str, str, int]]:
    """(config, key, length of the list or 0) of every float parameter."""
    params = hpct.load(CONFIGS / f"{name}.yaml").resolved.params
    out = []
    for key in type(params).model_fields:
        value = getattr(params, key)
        if isinstance(value, float):
            out.append((name, key, 0))
        elif isinstance(value, tuple | list) and value and isinstance(value[0], float):
            out.append((name, key, len(value)))
    return out


FLOATS = [case for name in [*PYMUNK, "quadruped"] for case in _float_params(name)]


@pytest.mark.parametrize(("config", "key", "n"), FLOATS, ids=[f"{c}-{k}" for c, k, _ in FLOATS])
def test_a_huge_plant_parameter_is_refused_at_its_token(config: str, key: str, n: int) -> None:
    """Refused by `hpct validate` (no engine imported), placed at the parameter: the bound
    or the parameter's own range."""
    for value in ("1e300", "-1e300"):
        text = value if not n else "[" + ", ".join([value] * n) + "]"
        code, _, err = invoke(["validate", config, "--set", f"plant.params.{key}={text}"])
        assert code == 2 and "Traceback" not in err, err
        assert err.startswith(f"--set:1:1: plant.params.{key}: "), err
        assert re.search(r"beyond the 1e\+100|less than|greater than", err), err


@pytest.mark.parametrize(("config", "key"), [
    ("pendulum", "rod_length"), ("pendulum", "bob_radius"), ("pendulum", "rod_mass"),
    ("backhoe", "lengths.0"), ("biped2d", "leg_length"), ("biped2d", "body_height")])
def test_a_plant_parameter_at_the_bound_is_a_result_not_a_traceback(config: str,
                                                                    key: str) -> None:
    code, _out, err = invoke(["run", config, "--set", "timing.duration=0.05", "--set",
                             "disturbances=[]", "--set", f"plant.params.{key}=1e100",
                             "--json"])
    assert "Traceback" not in err and code in (0, 1, 2), (code, err)
    if code == 2:  # the plant refused to be built: placed at plant.params
        assert LOCATED.match(err.strip()) and "plant.params" in err, err
