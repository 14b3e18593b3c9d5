"""What ``hpct run --out DIR`` (and ``--plot``) writes: ``metrics.json``, ``trace.csv``
and ``plot.png``, each written whole (see :mod:`hpct.atomic`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

OUTPUTS = ("metrics.json", "trace.csv", "plot.png")  # what `run --out DIR` writes


def prepare(out_dir: Path | None) -> str | None:
    """The problem with writing to ``out_dir`` (or, without one, the working directory),
    if any; a reused ``out_dir`` loses the files a run writes, so none is left from before."""
    from hpct.atomic import check_writable, clear_outputs

    if out_dir is None:
        return check_writable(Path("."))
    return clear_outputs(out_dir, OUTPUTS, "run")


def write(result: Any, directory: Path, trace: bool, plot: bool) -> None:
    """The metrics and trace (``trace``) and the plot (``plot``) of a run's ``result``."""
    from hpct.atomic import json_default, write_text

    directory.mkdir(parents=True, exist_ok=True)
    if trace:
        write_text(directory / "metrics.json",
                   json.dumps(result.metrics, indent=2, default=json_default) + "\n")
        result.rollout.to_csv(directory / "trace.csv")
    if plot:
        from hpct.viz.plots import plot_rollout

        plot_rollout(result.rollout, directory / "plot.png", title=result.metrics["name"])
