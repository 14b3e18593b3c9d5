"""Regenerate the measured numbers of the results pages by running their commands.

Run: python docs/scripts/results.py --list        (the commands it would run, nothing run)
     python docs/scripts/results.py [PAGE ...]    (run them, rewrite the marked cells)

A results page (docs/results/*.md) marks a table it can regenerate with a comment on the
line before it:

    <!-- results {"command": "hpct run configs/{row}.yaml --set timing.duration=60 --json",
                  "rows": ["hexapod_walk"], "columns": {"mean_vx": "plant.mean_vx|#.3g"}} -->

``{row}`` is the table's first cell without its backquotes; each column named in
``columns`` is rewritten from the metric at that dotted path of the command's ``--json``
output, formatted by the spec after ``|`` (a format spec; ``*1000`` before it scales,
text after a space is appended: ``plant.touchdown_error*1000|.1f mm``; ``yesno`` for a
flag). Columns not named and rows not listed keep their text. The runs are full length
(minutes each), so this is not run in CI; tests/test_results_script.py checks that every
command it lists loads its config, so a renamed config or key cannot rot here silently.
"""

from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
PAGES = ROOT / "docs" / "results"
MARK = re.compile(r"^<!-- results (\{.*?\}) -->$", re.S | re.M)


@dataclass(frozen=True)
class Table:
    page: Path
    start: int  # offset of the table's first line in the page
    command: str
    rows: tuple[str, ...]
    columns: dict[str, str]

    def commands(self) -> dict[str, str]:
        return {row: self.command.format(row=row) for row in self.rows}


def tables(pages: list[Path]) -> list[Table]:
    found = []
    for page in pages:
        text = page.read_text()
        for m in MARK.finditer(text):
            spec = json.loads(m.group(1))
            found.append(Table(page, m.end() + 1, spec["command"], tuple(spec["rows"]),
                               dict(spec["columns"])))
    return found


def cell(metrics: dict[str, Any], spec: str) -> str:
    """One cell from a metric: ``path[*scale]|format[ suffix]``."""
    path, _, fmt = spec.partition("|")
    path, _, scale = path.partition("*")
    value: Any = metrics
    for part in path.split("."):
        value = value[part]
    if fmt == "yesno":
        return "yes" if value else "no"
    fmt, _, suffix = fmt.partition(" ")
    if scale:
        value = value * float(scale)
    return format(value, fmt) + (f" {suffix}" if suffix else "")


def rewrite(text: str, table: Table, results: dict[str, dict[str, Any]]) -> str:
    """The page with the table's listed cells replaced from ``results`` (row -> metrics)."""
    end = text.find("\n\n", table.start)
    end = len(text) if end < 0 else end
    lines = text[table.start:end].split("\n")
    head = [c.strip() for c in lines[0].strip("|").split("|")]
    for i, line in enumerate(lines[2:], start=2):
        cells = [c.strip() for c in line.strip("|").split("|")]
        row = cells[0].strip("`")
        if row not in results:
            continue
        for name, spec in table.columns.items():
            cells[head.index(name)] = cell(results[row], spec)
        lines[i] = "| " + " | ".join(cells) + " |"
    return text[:table.start] + "\n".join(lines) + text[end:]


def run(command: str) -> dict[str, Any]:
    argv = shlex.split(command)
    proc = subprocess.run([sys.executable, "-m", "hpct", *argv[1:]], capture_output=True,
                          text=True, cwd=ROOT, check=False)
    if proc.returncode not in (0, 1):  # 1: a claim failed, the numbers still stand
        raise RuntimeError(f"{command}: exit {proc.returncode}\n{proc.stderr}")
    result: dict[str, Any] = json.loads(proc.stdout)
    return result


def main(argv: list[str]) -> int:
    names = [a for a in argv if not a.startswith("-")]
    pages = sorted(PAGES.glob("*.md")) if not names else [PAGES / f"{n}.md" for n in names]
    if "--list" in argv or "--dry-run" in argv:
        for table in tables(pages):
            for command in table.commands().values():
                print(f"{table.page.relative_to(ROOT)}: {command}")
        return 0
    for page in pages:
        for k in range(len(tables([page]))):
            table = tables([page])[k]  # found again: an earlier rewrite moves the offsets
            results = {row: run(cmd) for row, cmd in table.commands().items()}
            page.write_text(rewrite(page.read_text(), table, results))
            print(f"{page.relative_to(ROOT)}: {len(results)} rows rewritten")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
