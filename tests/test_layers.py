"""The package's layers, read from the imports of every module in hpct/ (ast; imports inside
functions count, those under ``if TYPE_CHECKING:`` only for the direction of layers).

    core (hpct/control, hpct/backends, the small shared modules)
      -> config -> experiment -> sweep / tune -> viz -> cli

A module imports only from its own layer or lower ones, no two modules import each other
(directly or round a loop), and within the core the control package (engine-free) and the
backends (the engines) do not import each other. A new module must be given a layer in
LAYERS. ALLOWED lists the violations that were known when this test was written, each
with who removes it; an entry that no longer occurs fails too, so the list only shrinks.
"""

from __future__ import annotations

import ast
from pathlib import Path

from tests.conftest import ROOT

ORDER = ("core", "config", "experiment", "sweep/tune", "viz", "cli")

# module or package prefix -> layer (the longest prefix decides)
LAYERS = {
    "hpct.control": "core",
    "hpct.backends": "core",
    "hpct.atomic": "core",
    "hpct.catalog": "core",
    "hpct.console": "core",
    "hpct.html": "core",
    "hpct.plain": "core",
    "hpct.plugins": "core",
    "hpct.progress": "core",
    "hpct.rollout": "core",
    "hpct.suggest": "core",
    "hpct.threads": "core",
    "hpct.timestep": "core",
    "hpct.display": "core",  # _repr_html_: names the viz module, imported when asked
    "hpct.config": "config",
    "hpct.metrics": "config",  # checks expect: claims (config.models.Expectation)
    "hpct.packaged": "config",
    "hpct.signals": "config",
    "hpct": "experiment",  # the package's own __init__: hpct.load, hpct.run
    "hpct.experiment": "experiment",
    "hpct.analysis": "experiment",
    "hpct.simulation": "experiment",  # a run held open; Experiment.run is built on it
    "hpct.tick": "experiment",  # a stepped tick's values, views into the simulation
    "hpct.gym": "sweep/tune",  # Gymnasium envs and policies over simulations
    "hpct.sweep": "sweep/tune",
    "hpct.tune": "sweep/tune",
    "hpct.viz": "viz",
    "hpct.baselines": "viz",  # comparisons with a table each (hpct.viz.cell)
    "hpct.cli": "cli",
    "hpct.__main__": "cli",
    "hpct.sweep.__main__": "cli",  # `python -m hpct.sweep`: an entry point, as hpct.__main__
}

# (importer, imported): known on 2026-12-23, to be deleted by whoever is named
ALLOWED: set[tuple[str, str]] = set()  # issue 25 emptied it: no known violation is left


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted((ROOT / "hpct").rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _target(name: str) -> str:
    """The hpct module an import of ``name`` loads (a package's __init__ for a name in it)."""
    while name not in MODULES:
        name = name.rpartition(".")[0]
    return name


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(module: str) -> tuple[set[str], set[str]]:
    """(imports that run, imports for type checking only) of ``module``."""
    tree = ast.parse(MODULES[module].read_text())
    typing_only: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            typing_only |= {id(n) for stmt in node.body for n in ast.walk(stmt)}
    package = module if MODULES[module].name == "__init__.py" else module.rpartition(".")[0]
    run: set[str] = set()
    typed: set[str] = set()
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            names = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base
                     for a in node.names]
        for name in names:
            if name == "hpct" or name.startswith("hpct."):
                target = _target(name)
                if target != module:
                    (typed if id(node) in typing_only else run).add(target)
    return run, typed


GRAPH = {m: _imports(m) for m in MODULES}


def _prefixes(module: str) -> list[str]:
    """The LAYERS keys that cover ``module`` ("hpct" covers only the package itself)."""
    return [p for p in LAYERS
            if module == p or (p != "hpct" and module.startswith(p + "."))]


def _layer(module: str) -> str:
    return LAYERS[max(_prefixes(module), key=len)]


def _edges() -> set[tuple[str, str]]:
    return {(m, t) for m, (run, typed) in GRAPH.items() for t in run | typed}


def test_every_module_has_a_layer() -> None:
    unplaced = [m for m in MODULES if not _prefixes(m)]
    assert unplaced == [], f"give these a layer in LAYERS: {unplaced}"


def test_no_import_from_a_lower_layer_to_a_higher_one() -> None:
    rank = {layer: i for i, layer in enumerate(ORDER)}
    bad = sorted(f"{m} ({_layer(m)}) imports {t} ({_layer(t)})" for m, t in _edges() - ALLOWED
                 if rank[_layer(t)] > rank[_layer(m)])
    assert bad == [], "\n".join(bad)


def test_control_and_backends_do_not_import_each_other() -> None:
    def inside(module: str, package: str) -> bool:
        return module == package or module.startswith(package + ".")

    bad = sorted(f"{m} imports {t}" for m, t in _edges() - ALLOWED
                 if (inside(m, "hpct.control") and inside(t, "hpct.backends"))
                 or (inside(m, "hpct.backends") and inside(t, "hpct.control")))
    assert bad == [], "\n".join(bad)


def _cycles(edges: set[tuple[str, str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    succ: dict[str, list[str]] = {m: [] for m in MODULES}
    for a, b in sorted(edges):
        succ[a].append(b)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in succ[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for m in MODULES:
        if m not in index:
            visit(m)
    return out


def test_no_import_cycles() -> None:
    runtime = {(m, t) for m, (run, _) in GRAPH.items() for t in run}
    assert _cycles(runtime - ALLOWED) == []


def test_the_cycle_check_sees_a_cycle() -> None:
    assert _cycles({("hpct.suggest", "hpct.plain"), ("hpct.plain", "hpct.suggest")}) == [
        ["hpct.plain", "hpct.suggest"]]


def test_allowed_violations_still_occur() -> None:
    """Delete an entry from ALLOWED once its import is gone."""
    stale = sorted(ALLOWED - _edges())
    assert stale == [], f"no longer imported, remove from ALLOWED: {stale}"
