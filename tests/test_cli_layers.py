"""The command layer on top: sweep and tune import neither viz nor the CLI, viz imports
neither sweep, tune nor the CLI, and only entry points import the CLI (read from the
imports of every module, so a new import that breaks the layering fails here)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import hpct

ROOT = Path(hpct.__file__).parent
ENTRY_POINTS = {"hpct/__main__.py", "hpct/sweep/__main__.py"}


def _imports(path: Path) -> set[str]:
    """Every ``hpct...`` module a file imports, at the top or inside a function."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found |= {f"{node.module}.{a.name}" for a in node.names}
    return {m for m in found if m == "hpct" or m.startswith("hpct.")}


def _modules(package: str) -> list[Path]:
    return sorted((ROOT / package).rglob("*.py"))


def _under(module: str, packages: tuple[str, ...]) -> bool:
    return any(module == p or module.startswith(p + ".") for p in packages)


@pytest.mark.parametrize(("package", "forbidden"), [
    ("sweep", ("hpct.viz", "hpct.cli", "hpct.tune")),
    ("tune", ("hpct.viz", "hpct.cli")),
    ("viz", ("hpct.sweep", "hpct.tune", "hpct.cli")),
])
def test_lower_layers_do_not_import_higher_ones(package: str, forbidden: tuple[str, ...]
                                                ) -> None:
    bad = [f"{p.relative_to(ROOT.parent)}: {m}" for p in _modules(package)
           if str(p.relative_to(ROOT.parent)) not in ENTRY_POINTS
           for m in sorted(_imports(p)) if _under(m, forbidden)]
    assert bad == []


def test_only_entry_points_import_the_cli() -> None:
    bad = [f"{p.relative_to(ROOT.parent)}: {m}" for p in sorted(ROOT.rglob("*.py"))
           if not p.is_relative_to(ROOT / "cli")
           and str(p.relative_to(ROOT.parent)) not in ENTRY_POINTS
           for m in sorted(_imports(p)) if _under(m, ("hpct.cli",))]
    assert bad == []


def test_the_sweep_layer_used_by_tune_is_public() -> None:
    """tune reaches sweep through public names only (no ``from hpct.sweep.x import _y``)."""
    private = []
    for p in _modules("tune"):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("hpct.sweep"):
                private += [f"{p.name}: {node.module}.{a.name}" for a in node.names
                            if a.name.startswith("_")]
    assert private == []


def test_no_import_cycle_through_the_cli_sweep_tune_or_viz() -> None:
    """Following every import (of a module, or of a name from its package), no module of
    these packages leads back to itself."""
    names = {".".join(p.relative_to(ROOT.parent).with_suffix("").parts).removesuffix(
        ".__init__"): p for p in ROOT.rglob("*.py")}
    graph = {m: {i for i in _imports(p) if i in names} - {m} for m, p in names.items()}

    def reaches(start: str) -> set[str]:
        seen: set[str] = set()
        todo = [start]
        while todo:
            for nxt in graph[todo.pop()] - seen:
                seen.add(nxt)
                todo.append(nxt)
        return seen

    mine = [m for m in names if _under(m, ("hpct.cli", "hpct.sweep", "hpct.tune", "hpct.viz"))]
    assert [m for m in mine if m in reaches(m)] == []
