"""The README's quick start is what CI runs, and its examples use real paths."""

from __future__ import annotations

import re

from tests.conftest import ROOT


def _quick_start() -> list[str]:
    text = (ROOT / "README.md").read_text()
    section = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    return [line.strip() for line in section.splitlines() if line.startswith("    ")]


def test_ci_runs_the_readme_test_command() -> None:
    commands = _quick_start()
    assert len(commands) == 2
    ci = (ROOT / ".ci" / "run").read_text()
    assert commands[1] in ci


def test_readme_configs_exist() -> None:
    text = (ROOT / "README.md").read_text()
    for name in set(re.findall(r"configs/([a-z0-9_]+\.yaml)", text)):
        assert (ROOT / "configs" / name).exists(), name


def test_readme_walk_through_is_a_valid_config(tmp_path) -> None:
    from hpct.config.loader import load_config

    text = (ROOT / "README.md").read_text()
    block = text.split("## A config, line by line", 1)[1].split("```yaml", 1)[1]
    path = tmp_path / "walk_through.yaml"
    path.write_text(block.split("```", 1)[0])
    _, resolved = load_config(path)
    assert [lv.name for lv in resolved.levels] == ["body", "legs"]


def test_ci_then_runs_the_installed_hpct_outside_the_checkout() -> None:
    """After the tests, CI leaves the checkout and runs the installed command by name."""
    ci = (ROOT / ".ci" / "run").read_text()
    after = ci.split("python -m pytest", 1)[1]
    lines = [line.strip() for line in after.splitlines()]
    assert 'cd "$(mktemp -d)"' in lines
    outside = lines[lines.index('cd "$(mktemp -d)"'):]
    for command in ("hpct run quadruped", "hpct compare pendulum", "hpct compare backhoe",
                    "hpct validate 'hpct:*'"):
        assert command in outside, command


def test_the_readme_is_a_front_door() -> None:
    """At most 150 lines (issue 25); its command table names every command of the CLI, and
    every document it links to exists."""
    import typer.main

    from hpct.cli import app

    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 150
    table = text.split("## Commands", 1)[1].split("\n## ", 1)[0]
    listed = set(re.findall(r"^\| `hpct ([a-z]+)", table, re.M))
    assert listed >= set(typer.main.get_command(app).commands), listed  # type: ignore[attr-defined]
    for link in re.findall(r"\]\((docs/[^)#]+)", text):
        assert (ROOT / link).exists(), link
    assert "docs/architecture.md" in text


def test_the_walking_guide_is_short_and_its_numbers_have_a_page() -> None:
    """docs/walking.md is a guide of at most 300 lines; the measured numbers live in
    docs/results/walking.md, each table under the command that made it."""
    guide = (ROOT / "docs" / "walking.md").read_text()
    assert len(guide.splitlines()) <= 300
    assert "results/walking.md" in guide
    results = (ROOT / "docs" / "results" / "walking.md").read_text()
    assert results.count("hpct run") >= 10
