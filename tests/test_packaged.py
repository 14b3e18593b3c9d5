"""The shipped configs and sweeps are package data, found by name (issue 10, point 1).

configs/, sweeps/ and schema/ at the top of the checkout are the single source;
hpct/configs, hpct/sweeps and hpct/schema link to them and pyproject.toml ships them as
package data. The wheel test builds the real wheel (slow); the rest needs no build.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

import hpct
from hpct import packaged
from hpct.cli import app
from hpct.config.errors import ConfigError
from hpct.sweep import plan
from hpct.sweep.errors import SweepError
from tests.conftest import ROOT

runner = CliRunner()
SHIPPED = {kind: sorted(p.name for p in (ROOT / kind).glob("*.yaml"))
           for kind in ("configs", "sweeps", "tunes")}


@pytest.mark.parametrize("kind", ["configs", "sweeps", "tunes"])
def test_every_shipped_file_resolves_by_name(kind: packaged.Kind) -> None:
    assert SHIPPED[kind], kind
    assert packaged.names(kind) == [n.removesuffix(".yaml") for n in SHIPPED[kind]]
    for name in SHIPPED[kind]:
        stem = name.removesuffix(".yaml")
        for text in (stem, f"hpct:{stem}", name):
            found = packaged.resolve(text, [kind])
            assert found.samefile(ROOT / kind / name), text


def test_package_data_covers_every_shipped_file() -> None:
    """The links point at the top-level folders and pyproject's globs take every file."""
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = data["tool"]["setuptools"]["package-data"]["hpct"]
    shipped = {p.resolve() for pattern in patterns for p in (ROOT / "hpct").glob(pattern)}
    for kind in ("configs", "sweeps", "tunes", "schema"):
        link = ROOT / "hpct" / kind
        assert link.is_symlink() and link.resolve() == (ROOT / kind).resolve(), kind
        files = {p.resolve() for p in (ROOT / kind).iterdir() if p.is_file()}
        assert files and files <= shipped, sorted(str(f) for f in files - shipped)


def test_the_schema_line_resolves_inside_the_package() -> None:
    """Configs say `$schema=../schema/hpct.schema.json`: true in the wheel's layout too."""
    schema = packaged.folder("configs").parent / "schema" / "hpct.schema.json"
    assert (ROOT / "hpct" / "configs" / ".." / "schema" / "hpct.schema.json").is_file()
    assert schema.is_file()


def test_config_and_sweep_names_do_not_collide() -> None:
    """`hpct sweep NAME` looks in sweeps, then configs: a name must not be in both."""
    assert not set(packaged.names("configs")) & set(packaged.names("sweeps"))


def test_a_file_wins_over_a_packaged_name(tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    own = tmp_path / "quadruped"
    own.write_text((ROOT / "configs" / "two_level.yaml").read_text())
    assert packaged.resolve("quadruped") == Path("quadruped")
    assert packaged.resolve("hpct:quadruped").samefile(ROOT / "configs" / "quadruped.yaml")
    assert hpct.load("quadruped").name == "two_level"
    assert hpct.load("hpct:quadruped").name == "quadruped"


def test_unknown_names_are_one_line_with_a_suggestion() -> None:
    with pytest.raises(ConfigError) as info:
        packaged.resolve("quadrupd")
    assert str(info.value) == ("quadrupd:1:1: no such file, and no packaged config of that "
                               "name (did you mean 'quadruped'?); `hpct list --configs` "
                               "lists them")
    with pytest.raises(ConfigError, match="a packaged file has this name: hpct:pendulum"):
        packaged.resolve("elsewhere/pendulum.yaml")
    assert packaged.resolve("elsewhere/nothing.yaml") == Path("elsewhere/nothing.yaml")


@pytest.mark.parametrize("command", [["run", "pendulm"], ["validate", "pendulm"],
                                     ["analyze", "two_levl"], ["sweep", "rhoo"],
                                     ["run", "hpct:pendulm"]])
def test_cli_unknown_name_exits_2_with_did_you_mean(command: list[str]) -> None:
    result = runner.invoke(app, command)
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and "did you mean" in lines[0], lines


def test_cli_takes_names(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # nothing here: the names are the packaged files
    run = runner.invoke(app, ["run", "two_level", "--json"])
    assert run.exit_code == 0 and json.loads(run.stdout)["name"] == "two_level"
    analysis = runner.invoke(app, ["analyze", "hpct:two_level", "--json"])
    assert analysis.exit_code == 0 and json.loads(analysis.stdout)["stable"]
    everything = runner.invoke(app, ["validate", "hpct:*"])
    assert everything.exit_code == 0
    assert everything.stdout.count(": ok") == len(SHIPPED["configs"])
    some = runner.invoke(app, ["validate", "backhoe*", "-q"])
    assert some.exit_code == 0 and some.stdout == ""
    none = runner.invoke(app, ["validate", "hpct:zzz*"])
    assert none.exit_code == 2


def test_list_configs_names_and_describes_them() -> None:
    data = json.loads(runner.invoke(app, ["list", "--configs", "--json"]).stdout)
    for kind in ("configs", "sweeps", "tunes"):
        assert [e["name"] for e in data[kind]] == packaged.names(kind)
        assert all(e["description"].endswith(".") and "\n" not in e["description"]
                   for e in data[kind]), data[kind]
    quadruped = next(e for e in data["configs"] if e["name"] == "quadruped")
    assert quadruped["description"].startswith("The paper's legged robot on pybullet")
    text = runner.invoke(app, ["list", "--configs"]).stdout
    assert all(f"  {name} " in text for name in packaged.names("configs"))


def test_sweeps_resolve_by_name_and_name_their_config(tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    sweep = plan.build(sweep_file="rho", validate=False)
    assert sweep.config.samefile(ROOT / "configs" / "two_level.yaml")
    assert len(sweep.runs) == 47
    by_name = tmp_path / "mine.yaml"
    by_name.write_text("config: two_leg\naxes:\n  timing.duration: [1, 2]\n")
    assert plan.build(sweep_file=by_name, validate=False).config.samefile(
        ROOT / "configs" / "two_leg.yaml")
    by_name.write_text("config: two_lge\naxes:\n  timing.duration: [1, 2]\n")
    with pytest.raises(SweepError, match="did you mean 'two_leg'"):
        plan.build(sweep_file=by_name, validate=False)
    dry = runner.invoke(app, ["sweep", "alpha", "--dry-run"])
    assert dry.exit_code == 0, dry.output
    assert "alpha" in dry.output and "todo" in dry.stdout


@pytest.mark.slow
def test_the_wheel_carries_the_configs_sweeps_tunes_and_schema(tmp_path: Path) -> None:
    """Build the wheel (from a copy of the sources, so the checkout stays clean)."""
    source = tmp_path / "src"
    source.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, source / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in ("hpct", "configs", "sweeps", "tunes", "schema"):
        shutil.copytree(ROOT / name, source / name, symlinks=True, ignore=ignore)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                    str(tmp_path / "dist"), str(source)], check=True, capture_output=True,
                   timeout=600)
    (wheel,) = (tmp_path / "dist").glob("hpct-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for kind, files in SHIPPED.items():
        assert {f"hpct/{kind}/{f}" for f in files} <= names, kind
    assert "hpct/schema/hpct.schema.json" in names and "hpct/py.typed" in names
    assert not any(n.startswith(("configs/", "sweeps/", "tunes/", "schema/")) for n in names)
