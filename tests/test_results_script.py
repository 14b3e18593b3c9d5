"""docs/scripts/results.py, which reruns the results pages' commands, cannot rot silently:
every command it lists loads its config with its overrides, and a cell it writes is
written as the page writes it."""

from __future__ import annotations

import importlib.util
import shlex
import sys
from typing import Any

from tests.conftest import ROOT


def _script() -> Any:
    spec = importlib.util.spec_from_file_location("results", ROOT / "docs/scripts/results.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["results"] = module  # a dataclass looks its module up
    spec.loader.exec_module(module)
    return module


def test_every_listed_command_loads_its_config() -> None:
    from hpct.config.loader import load_config

    script = _script()
    commands = [c for t in script.tables(sorted(script.PAGES.glob("*.md")))
                for c in t.commands().values()]
    assert commands, "no marked results tables"
    for command in commands:
        argv = shlex.split(command)
        assert argv[:2] == ["hpct", "run"] and "--json" in argv, command
        sets = [argv[i + 1] for i, a in enumerate(argv) if a == "--set"]
        load_config(ROOT / argv[2], overrides=sets)


def test_a_rewritten_table_is_the_page_when_the_numbers_are_the_same() -> None:
    """The first marked row's cells, rewritten from the numbers the page shows, come
    back as written (the formats reproduce the page's own)."""
    script = _script()
    page = ROOT / "docs" / "results" / "walking.md"
    table = script.tables([page])[0]
    metrics = {"plant": {"fell": False, "mean_vx": 0.1071, "max_rel_tilt_deg": 0.952,
                         "steps": 336, "cost_of_transport": 0.931,
                         "touchdown_error": 0.00349}}
    text = page.read_text()
    assert script.rewrite(text, table, {"hexapod_walk": metrics}) == text
    changed = script.rewrite(text, table, {"hexapod_walk": {
        "plant": {**metrics["plant"], "fell": True, "steps": 300}}})
    assert "| `hexapod_walk` | tripod, 0.8 s, duty 0.5 | yes | 0.107 |" in changed
    assert "| 300 |" in changed
