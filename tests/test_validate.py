"""`hpct validate` on the shipped configs: all ok, engine-free; the schema file is current."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hpct.cli import app
from tests.conftest import CONFIGS, ROOT, console_script

SCHEMA_LINE = "# yaml-language-server: $schema=../schema/hpct.schema.json"


def _configs() -> list[Path]:
    found = sorted(CONFIGS.glob("*.yaml"))
    assert found, "configs/ has no YAML files"
    return found


@pytest.mark.slow  # a real process: CI runs it, the quick set does not
def test_validate_all_configs_as_a_user_runs_it() -> None:
    """The console script validates every shipped config, one `ok` line each, exit 0. How
    fast (issue 2: under 1 s wall) is measured by `benchmarks/bench_validate.py`: a wall
    time taken while the suite's other workers share the cores measures them, not this."""
    command = [*console_script(), "validate", *(str(p) for p in _configs())]
    proc = subprocess.run(command, capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.count(": ok (") == len(_configs()), proc.stdout


def test_validate_imports_no_physics_engine() -> None:
    """In a fresh interpreter, validating every config leaves pymunk and pybullet unimported."""
    script = (
        "import json, sys\n"
        "from hpct.cli import app\n"
        "try:\n"
        "    app(['validate', *sys.argv[1:]])\n"
        "except SystemExit as exc:\n"
        "    code = exc.code\n"
        "engines = sorted(m for m in sys.modules\n"
        "                 if m.split('.')[0] in ('pymunk', 'pybullet', 'pybullet_data',\n"
        "                                        'gymnasium', 'Box2D', 'mujoco', 'pygame'))\n"
        "print(json.dumps({'code': code, 'engines': engines}))\n"
    )
    proc = subprocess.run([sys.executable, "-c", script, *(str(p) for p in _configs())],
                          capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    assert report == {"code": 0, "engines": []}


def test_shipped_schema_matches_models() -> None:
    result = CliRunner().invoke(app, ["schema"])
    assert result.exit_code == 0
    shipped = (ROOT / "schema" / "hpct.schema.json").read_text()
    assert result.stdout == shipped, "schema/hpct.schema.json is stale: run " \
        "`hpct schema -o schema/hpct.schema.json`"
    assert json.loads(shipped)["title"] == "hpct experiment"


def test_every_config_names_the_schema() -> None:
    for path in _configs():
        first = path.read_text().splitlines()[0]
        assert first == SCHEMA_LINE, f"{path.name} starts with {first!r}"
    assert (CONFIGS / SCHEMA_LINE.rsplit("=", 1)[1]).resolve() == \
        (ROOT / "schema" / "hpct.schema.json").resolve()


# ----------------------------------------------------------------------------- issue 18


def test_dependent_rows_are_found() -> None:
    import numpy as np

    from hpct.control.linkage import dependent_rows

    eye = np.eye(3)
    assert dependent_rows(eye) == []
    assert dependent_rows(np.array([[1, 0, -1], [0, 1, 0], [-2, 0, 2]])) == [(0, 2)]
    assert dependent_rows(np.array([[1, 1, 0], [0, 1, 1], [1, 2, 1]])) == [(0, 1, 2)]
    assert dependent_rows(np.array([[1, 0], [0, 0], [0, 1]])) == []  # a zero row: no link
    assert dependent_rows(np.array([[1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1]])) \
        == [(0, 1, 2)]


def test_validate_show_warns_about_a_repeated_row() -> None:
    """The warning names the two rows and the file line of the linkage; the config still
    validates (exit 0)."""
    path = CONFIGS / "quadruped_repeated_row.yaml"
    line = next(i for i, text in enumerate(path.read_text().splitlines(), 1)
                if text.strip() == "linkage:")
    result = CliRunner().invoke(app, ["validate", "--show", str(path)])
    assert result.exit_code == 0
    warning = f"{path}:{line}:5: levels.joints.linkage: warning: rows roll and yaw of the " \
              "linkage (body -> joints) are linearly dependent"
    assert warning in result.stderr, result.stderr
    plain = CliRunner().invoke(app, ["validate", str(path)])
    assert plain.exit_code == 0 and "warning" not in plain.stderr


def test_no_other_shipped_linkage_has_dependent_rows() -> None:
    from hpct.config.lint import warnings
    from hpct.config.loader import load_config

    warned = [p.name for p in _configs() if warnings(p, load_config(p)[1])]
    assert warned == ["quadruped_repeated_row.yaml"]
