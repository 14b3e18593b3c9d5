"""What ``hpct run --out DIR`` (and ``--plot``) writes: ``metrics.json``, ``trace.csv``
and ``plot.png``, each written whole (see :mod:`hpct.atomic`), into a
:class:`hpct.atomic.Staging` of the folder: a reused folder keeps its previous run's files
until this run's are written."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

OUTPUTS = ("metrics.json", "trace.csv", "plot.png")  # what `run --out DIR` writes

Writer = Callable[[Path], None]  # writes one file at the path given


def clears(out_dir: Path | None) -> tuple[str, ...]:
    """The files a run's outputs replace: in an ``--out`` folder every file a run or a
    report writes (a folder holds one run's files), in the working directory (``--plot``
    alone) the plot only."""
    if out_dir is None:
        return ("plot.png",)
    from hpct.viz.report import REPORT_FILES, VIDEO_NAMES

    return (*OUTPUTS, *REPORT_FILES, *VIDEO_NAMES)


def prepare(out_dir: Path | None) -> str | None:
    """The problem with writing to ``out_dir`` (or, without one, the working directory),
    if any. Nothing is removed yet."""
    from hpct.atomic import check_outputs

    return check_outputs(out_dir or Path("."), clears(out_dir), "run")


def writers(result: Any, trace: bool, plot: bool) -> list[tuple[str, Writer]]:
    """The metrics and trace (``trace``) and the plot (``plot``) of a run's ``result``:
    each file's name and the function that writes it."""
    from hpct.atomic import json_default, write_text

    files: list[tuple[str, Writer]] = []
    if trace:
        text = json.dumps(result.metrics, indent=2, default=json_default) + "\n"
        files.append(("metrics.json", lambda path: write_text(path, text)))
        files.append(("trace.csv", result.rollout.to_csv))
    if plot:
        def draw(path: Path) -> None:
            from hpct.viz.plots import plot_rollout

            plot_rollout(result.rollout, path, title=result.metrics["name"])

        files.append(("plot.png", draw))
    return files
