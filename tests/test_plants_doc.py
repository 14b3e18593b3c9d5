"""docs/plants.md's worked example, run from the page: a plant written from the doc alone
registers through an entry point, validates, runs through the CLI and keeps the contract."""

from __future__ import annotations

import importlib
import json
import os
import re
import subprocess
import sys
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from hpct.backends import registry
from hpct.backends.base import PlantSpec
from tests import test_plant_contract as contract
from tests.conftest import ROOT, console_script

DOC = ROOT / "docs" / "plants.md"


def _block(language: str, first_line: str | None = None, containing: str = "") -> str:
    """The one fenced block of ``language`` whose first line is ``first_line``."""
    blocks = re.findall(r"^ *```(\w+)\n(.*?)^ *```", DOC.read_text(), re.S | re.M)
    found = [body for lang, body in blocks if lang == language
             and (first_line is None or body.splitlines()[0] == first_line)
             and containing in body]
    assert len(found) == 1, f"docs/plants.md: {len(found)} {language} blocks {first_line}"
    lines = found[0].splitlines()
    indent = min(len(x) - len(x.lstrip()) for x in lines if x.strip())
    return "\n".join(x[indent:] for x in lines) + "\n"


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The doc's plant module and config in a directory, with the doc's entry point
    installed there as pip would (a ``.dist-info`` with ``entry_points.txt``)."""
    where = tmp_path_factory.mktemp("puck")
    (where / "puck_plant.py").write_text(_block("python", "# puck_plant.py"))
    (where / "puck.yaml").write_text(_block("yaml", "# puck.yaml"))
    toml = tomllib.loads(_block("toml", containing="hpct.plants"))
    points = toml["project"]["entry-points"][registry.ENTRY_POINT_GROUP]
    info = where / "puck_plant-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: puck-plant\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        f"[{registry.ENTRY_POINT_GROUP}]\n"
        + "".join(f"{name} = {value}\n" for name, value in points.items())
    )
    return where


def _hpct(where: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(where), str(ROOT), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep)}
    return subprocess.run([*console_script(), *args], capture_output=True, text=True,
                          timeout=120, cwd=where, env=env)


@pytest.mark.slow  # a real process or a full run: CI runs it, the quick set does not
def test_the_doc_plant_validates_and_runs_through_the_cli(installed: Path) -> None:
    listed = _hpct(installed, "list", "example:puck")
    assert listed.returncode == 0, listed.stderr
    assert "puck.distance" in listed.stdout
    valid = _hpct(installed, "validate", "puck.yaml")
    assert valid.returncode == 0, valid.stderr
    assert "puck.yaml: ok (example:puck, 2 levels, 4 controllers)" in valid.stdout
    run = _hpct(installed, "run", "puck.yaml", "--json")
    assert run.returncode == 0, run.stderr
    metrics = json.loads(run.stdout)
    assert metrics["status"] == "ok"
    claims = metrics["expectations"]
    assert len(claims) == 4 and all(c["passed"] for c in claims), claims
    assert set(metrics["plant"]) == {"max_distance", "max_speed"}


@pytest.fixture
def puck(installed: Path) -> Iterator[PlantSpec[Any]]:
    sys.path.insert(0, str(installed))
    try:
        spec = registry.register(importlib.import_module("puck_plant").SPEC)
        yield spec
    finally:
        registry.unregister("example", "puck")
        sys.path.remove(str(installed))
        sys.modules.pop("puck_plant", None)


@pytest.mark.parametrize("check", [
    contract.check_deterministic, contract.check_signals_finite, contract.check_actuators,
    contract.check_disturbances, contract.check_metrics, contract.check_jacobian,
], ids=lambda c: c.__name__)
def test_the_doc_plant_keeps_the_contract(puck: PlantSpec[Any], check: Any) -> None:
    check(puck)


def test_the_doc_plant_describes_without_an_engine(installed: Path) -> None:
    env_path = os.pathsep.join([str(installed), str(ROOT)])
    proc = subprocess.run(
        [sys.executable, "-c", contract.IMPORTS_SCRIPT, "example:puck"],
        capture_output=True, text=True, timeout=60, cwd=installed,
        env={**os.environ, "PYTHONPATH": env_path})
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout) == {"example:puck": []}
