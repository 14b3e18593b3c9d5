"""The code's own limits, checked in CI: ruff clean (with McCabe complexity at most 15,
pyproject's [tool.ruff.lint]), and in hpct/ no module over 500 lines, no function over 60.

The files and functions over the limits when this test was written are listed below, each
with the helper cutting it; an entry that no longer exceeds its limit fails too, so the
lists only shrink (the lead deletes each line as its owner's work is merged).
"""

from __future__ import annotations

import ast
import subprocess
import sys
import tomllib

from tests.conftest import ROOT

LINTED = ("hpct", "tests", "benchmarks", "docs/scripts")
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 60

# known overruns, each owner cutting them (issue 25 emptied both): a stale entry fails
LONG_MODULES: set[str] = set()
LONG_FUNCTIONS: set[tuple[str, str]] = set()


def _sources() -> dict[str, str]:
    return {path.relative_to(ROOT).as_posix(): path.read_text()
            for path in sorted((ROOT / "hpct").rglob("*.py"))}


def _function_lengths(text: str) -> list[tuple[str, int]]:
    """(name, lines from its first decorator to its last line) of every function."""
    out = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
            out.append((node.name, (node.end_lineno or node.lineno) - first + 1))
    return out


def test_no_module_over_500_lines() -> None:
    sizes = {path: len(text.splitlines()) for path, text in _sources().items()}
    over = sorted(f"{path}: {n} lines" for path, n in sizes.items()
                  if n > MAX_MODULE_LINES and path not in LONG_MODULES)
    assert over == [], "split by concept:\n" + "\n".join(over)
    done = sorted(p for p in LONG_MODULES if sizes.get(p, 0) <= MAX_MODULE_LINES)
    assert done == [], f"within the limit now, remove from LONG_MODULES: {done}"


def test_no_function_over_60_lines() -> None:
    long = {(path, name): n for path, text in _sources().items()
            for name, n in _function_lengths(text) if n > MAX_FUNCTION_LINES}
    over = sorted(f"{path}: {name} is {n} lines" for (path, name), n in long.items()
                  if (path, name) not in LONG_FUNCTIONS)
    assert over == [], "cut into named steps:\n" + "\n".join(over)
    done = sorted(LONG_FUNCTIONS - set(long))
    assert done == [], f"within the limit now, remove from LONG_FUNCTIONS: {done}"


def test_the_length_check_counts_decorators_and_bodies() -> None:
    text = "@a\n@b\ndef f() -> None:\n" + "    x = 1\n" * 5 + "\n\ndef g() -> None:\n    pass\n"
    assert _function_lengths(text) == [("f", 8), ("g", 2)]


def test_ruff_is_clean_with_complexity_at_most_15() -> None:
    """`ruff check` over what CI lints; C901 (max-complexity 15) is in pyproject's select."""
    lint = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["ruff"]["lint"]
    assert "C901" in lint["select"] and lint["mccabe"]["max-complexity"] == 15
    proc = subprocess.run([sys.executable, "-m", "ruff", "check", *LINTED],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]
