"""``hpct run``: one experiment (:mod:`hpct.experiment`), its summary, and the files --out,
--plot (:mod:`hpct.viz.outputs`), --video (:mod:`hpct.viz.video`) and --report
(:mod:`hpct.viz.report`) write."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from hpct.atomic import json_default
from hpct.backends.base import PlantError
from hpct.cli.common import (
    CONFIG_HELP,
    FAILED,
    INTERRUPTED,
    OK,
    SetOpt,
    bad_input,
    check_target,
    err,
    fmt,
    out,
    report,
    resolve,
)
from hpct.config.errors import ConfigError
from hpct.console import escape

ConfigArg = Annotated[Path, typer.Argument(help=CONFIG_HELP)]
SeedOpt = Annotated[int | None, typer.Option(help="override the config's seed")]
OutOpt = Annotated[
    Path | None, typer.Option("--out", help="write metrics.json, trace.csv, plot.png here")
]
JsonOpt = Annotated[bool, typer.Option("--json", help="print only the metrics JSON")]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="no progress on stderr")]
PlotOpt = Annotated[bool, typer.Option("--plot", help="write the plot (to --out or cwd)")]
GuiOpt = Annotated[bool, typer.Option("--gui", help="open the engine's window if it has one")]
VideoOpt = Annotated[
    Path | None, typer.Option("--video", help="write a video of the run: FILE.gif, or "
                              "FILE.mp4 (H.264, needs `pip install 'hpct[video]'`)")
]
FpsOpt = Annotated[float, typer.Option(help="frames per second of --video", min=1)]
VideoSizeOpt = Annotated[
    str, typer.Option("--video-size", help="WIDTHxHEIGHT of --video's frames")
]
VideoSpeedOpt = Annotated[
    float, typer.Option("--video-speed", help="sim seconds per video second (1: real "
                        "time)", min=0.01, max=100.0)
]
ReportOpt = Annotated[
    Path | None, typer.Option("--report", help="write DIR/report.html (one self-contained "
                              "page: diagram, metrics, claims, traces, video) and the "
                              "files it is made from")
]
ReportVideoOpt = Annotated[
    bool, typer.Option("--report-video/--no-report-video",
                       help="record a video for --report (when the plant can render)")
]


def run(
    config: ConfigArg,
    set_: SetOpt = None,
    seed: SeedOpt = None,
    out_dir: OutOpt = None,
    as_json: JsonOpt = False,
    plot: PlotOpt = False,
    gui: GuiOpt = False,
    video: VideoOpt = None,
    fps: FpsOpt = 20.0,
    video_size: VideoSizeOpt = "640x480",
    video_speed: VideoSpeedOpt = 1.0,
    report_dir: ReportOpt = None,
    report_video: ReportVideoOpt = True,
    quiet: QuietOpt = False,
) -> None:
    """Run one experiment; exit 1 if it diverged or an `expect:` claim failed."""
    overrides = set_ or []
    path, text, experiment = _load(config, overrides, seed, gui)
    stagings: dict[Path, Any] = {}
    try:
        out_stage = _prepare_outputs(out_dir, plot, stagings) if out_dir is not None or plot \
            else None  # before the run: an unusable --out would lose it
        size = _video_size(video_size)
        session = None
        if report_dir is not None:
            from hpct.viz.outputs import clears
            from hpct.viz.report import ReportSession

            session = ReportSession.prepare(
                report_dir, experiment, text, overrides, video=video, record=report_video,
                error=bad_input, given=str(config),
                staging=_staging(stagings, report_dir, clears(report_dir), "--report"))
            if video is None and session.video is not None:
                video = session.video
        recorder = None if video is None else _recorder(video, experiment, fps, size,
                                                        video_speed)
        from hpct.cli.interrupts import one_press_in

        with one_press_in():
            result = _computed(experiment, path, overrides, as_json or quiet, recorder)
            problem = _write_all(result, out_dir, plot, out_stage, session, stagings,
                                 as_json, _video_failure(recorder, session))
    finally:
        for staging in stagings.values():
            staging.abandon()  # what was not put in place (a run refused or cut short)
    if as_json:
        sys.stdout.write(json.dumps(result.metrics, default=json_default) + "\n")
    else:
        _print_summary(result)
    if problem is not None:  # an output that could not be written: after the summary
        raise bad_input(problem)
    if result.status == "interrupted":
        raise typer.Exit(INTERRUPTED)
    raise typer.Exit(OK if result.passed else FAILED)


def _load(config: Path, overrides: list[str], seed: int | None, gui: bool
          ) -> tuple[Path, str, Any]:
    """The config's path, its text (read once: what runs is what a report records) and the
    experiment built from it."""
    from hpct.config.yaml_doc import read_text
    from hpct.experiment import load

    try:
        path = resolve(config)
        text = read_text(path)
        experiment = load(path, overrides=overrides, seed=seed, gui=gui, text=text)
    except ConfigError as exc:
        raise report(exc) from None
    if gui:
        why = _no_window(experiment)
        if why is not None:
            err.print(f"--gui:1:1: {why}; the run goes on without it", markup=False,
                      highlight=False, soft_wrap=True)
            experiment.gui = False
    return path, text, experiment


def _no_window(experiment: Any) -> str | None:
    """Why ``--gui`` cannot open a window for this run (no window, no display), or None."""
    import os

    from hpct.backends.registry import plant_class

    spec = experiment.resolved.spec
    if not plant_class(spec).has_window:
        return f"the {spec.key} plant has no window (--video records one)"
    if not sys.platform.startswith("linux"):
        return None
    display = os.environ.get("DISPLAY", "")
    if not display and not os.environ.get("WAYLAND_DISPLAY"):
        return "no display to open a window on (DISPLAY is not set)"
    import re

    local = re.fullmatch(r"(?:unix)?:(\d+)(?:\.\d+)?", display)
    if local and not Path(f"/tmp/.X11-unix/X{local.group(1)}").exists():
        # the engine would end the process at once (exit 1) on a display it cannot open
        return f"no X server on display {display} (no /tmp/.X11-unix/X{local.group(1)})"
    return None


def _video_size(text: str) -> tuple[int, int]:
    from hpct.viz.video import parse_size

    try:
        return parse_size(text)
    except ValueError as exc:
        raise bad_input(f"--video-size:1:1: {exc}") from None


def _recorder(video: Path, experiment: Any, fps: float, size: tuple[int, int],
              speed: float) -> Any:
    """A recorder for --video, once the target, the plant and the format are known good."""
    check_target("--video", video)
    from hpct.viz.video import VideoError, VideoRecorder, can_render, check_format, markers_of

    if not can_render(experiment.resolved.spec):
        raise bad_input(f"--video:1:1: {experiment.resolved.spec.key} cannot render")
    try:
        check_format(video)
    except VideoError as exc:
        raise bad_input(f"--video:1:1: {exc}") from None
    return VideoRecorder(video, fps, experiment.resolved.control_dt, size=size, speed=speed,
                         markers=markers_of(experiment.resolved))


def _execute(experiment: Any, path: Path, overrides: list[str], quiet: bool,
             recorder: Any) -> Any:
    """The run; a plant that cannot be built is placed where it says (its ``loc``:
    ``plant.params`` unless the plant names another place)."""
    try:
        return _run_with_progress(experiment, quiet=quiet, video=recorder)
    except PlantError as exc:
        from hpct.config.loader import read_document

        where = read_document(path, overrides).problem(exc.loc, str(exc))
        raise bad_input(str(where)) from None


def _run_with_progress(experiment: Any, quiet: bool, video: Any = None) -> Any:
    """The run, its progress in simulated seconds on stderr (:mod:`hpct.progress`)."""
    from hpct.progress import Progress

    duration = experiment.model.timing.duration
    with Progress(err, experiment.name, duration, "s sim", quiet=quiet, digits=1,
                  transient=True) as bar:
        return experiment.run(None if quiet else lambda t, _: bar.update(t), video=video)


def _staging(stagings: dict[Path, Any], directory: Path, clears: tuple[str, ...],
             option: str) -> Any:
    """The one :class:`hpct.atomic.Staging` of ``directory`` (``--out`` and ``--report``
    may name the same folder)."""
    from hpct.atomic import Staging

    key = directory.resolve()
    if key not in stagings:
        stagings[key] = Staging(directory, clears, option)
    else:
        stagings[key].clears = tuple(dict.fromkeys((*stagings[key].clears, *clears)))
    return stagings[key]


def _prepare_outputs(out_dir: Path | None, plot: bool, stagings: dict[Path, Any]) -> Any:
    """Refuse an --out that cannot be written (a file in its place, no permission); its
    staging (nothing in the folder is removed until this run's files are written)."""
    from hpct.viz.outputs import clears, prepare

    problem = prepare(out_dir)
    if problem is not None:
        raise bad_input(f"{'--plot' if out_dir is None else '--out'}:1:1: {problem}")
    return _staging(stagings, out_dir or Path("."), clears(out_dir),
                    "--plot" if out_dir is None else "--out")


def _computed(experiment: Any, path: Path, overrides: list[str], quiet: bool,
              recorder: Any) -> Any:
    """The run's result; a Ctrl-C past the grace while its metrics are computed ends the
    command (130) with nothing written."""
    try:
        return _execute(experiment, path, overrides, quiet, recorder)
    except KeyboardInterrupt:
        err.print("interrupted before the results were made: nothing written",
                  markup=False)
        raise typer.Exit(INTERRUPTED) from None


def _video_failure(recorder: Any, session: Any) -> list[tuple[str, Path, str]]:
    """The video that could not be written (a full disk), as :func:`_write_all` lists it."""
    if recorder is None or recorder.error is None:
        return []
    if session is not None and recorder.path == session.video:
        return [("--report", session.shown, recorder.error)]
    return [("--video", recorder.path, recorder.error)]


def _write_all(result: Any, out_dir: Path | None, plot: bool, out_stage: Any,
               session: Any, stagings: dict[Path, Any], quiet: bool,
               failed: list[tuple[str, Path, str]]) -> str | None:
    """Write every output into its folder's staging, then put them in place; the line
    naming the files that could not be written (a full disk; ``failed`` has those already
    known), if any: the others are still written and kept. A Ctrl-C past the grace keeps
    the files written so far (exit 130)."""
    from hpct.viz.outputs import writers

    jobs: list[tuple[str, Any, str, Any]] = []  # option, staging, file name, writer
    try:
        if out_stage is not None:
            jobs += [("--plot" if out_dir is None else "--out", out_stage, name, write)
                     for name, write in writers(result, trace=out_dir is not None,
                                                plot=plot or out_dir is not None)]
        if session is not None:  # (this waits for the diagram)
            jobs += [("--report", session.staging, name, write)
                     for name, write in session.writers(result)]
        for option, staging, name, write in jobs:
            try:
                write(staging.path(name))
            except OSError as exc:  # the disk is full, the folder went away, ...
                why = exc.strerror or str(exc) or type(exc).__name__
                failed.append((option, staging.target(name), why))
    except KeyboardInterrupt:
        _commit(stagings)
        err.print("interrupted while writing the outputs: the files written are "
                  "complete, the others were not written", markup=False)
        raise typer.Exit(INTERRUPTED) from None
    written = _commit(stagings)
    if failed:
        return _not_written(failed, written, bool(stagings))
    if session is not None and not quiet:
        err.print(f"wrote {session.staging.target('report.html')}", markup=False,
                  highlight=False, soft_wrap=True)
    return None


def _commit(stagings: dict[Path, Any]) -> list[Path]:
    """Put every staging's files in place; the paths they now have. A folder that went away
    or turned read-only meanwhile is one line (exit 2)."""
    written: list[Path] = []
    for staging in stagings.values():
        try:
            written += [staging.target(name) for name in staging.commit()]
        except OSError as exc:
            raise bad_input(f"{staging.label or '--out'}:1:1: cannot put the files in place in "
                            f"{staging.directory}: {exc.strerror or exc}") from None
    return written


def _not_written(failed: list[tuple[str, Path, str]], written: list[Path],
                 folders: bool) -> str:
    """One line: the files that could not be written, why, and what was."""
    option, _, why = failed[0]
    names = ", ".join(str(target) for _, target, _ in failed)
    kept = f" (written: {', '.join(str(p) for p in written)})" if written else \
        " (nothing written; the folder keeps the files it had)" if folders else ""
    return f"{option}:1:1: cannot write {names}: {why}{kept}"


def _print_plant(plant: dict[str, Any]) -> None:
    """The plant's metrics as an aligned table: name and value, in as many column pairs
    as the terminal holds."""
    from rich.table import Table

    pairs = [(str(k), fmt(v)) for k, v in plant.items()]
    width = max(len(k) + len(v) for k, v in pairs) + 7
    columns = max(1, min(3, (out.width or 80) // width, len(pairs)))
    rows = -(-len(pairs) // columns)
    table = Table(title="plant", title_justify="left", show_header=False, box=None,
                  padding=(0, 2, 0, 0))
    for _ in range(columns):
        table.add_column(style="bold")
        table.add_column(justify="right")
    for r in range(rows):
        cells: list[str] = []
        for c in range(columns):
            i = c * rows + r
            cells += list(pairs[i]) if i < len(pairs) else ["", ""]
        table.add_row(*cells)
    out.print(table)


def _print_summary(result: Any) -> None:
    m = result.metrics
    head = f"[bold]{m['name']}[/]: {m['status']}"
    if m["status"] != "ok":
        head += f" at t = {m[m['status'] + '_at']:.3f} s ({escape(str(m['reason']))})"
    out.print(f"{head}  sim {m['sim_time']:.2f} s, {m['steps']} steps, "
              f"wall {m['wall_time']:.2f} s")
    from rich.table import Table

    table = Table("controller", "rms error", "max |error|", "final error", "settling s")
    shown = list(m["controllers"].items())
    for name, c in shown[:24]:
        table.add_row(name, fmt(c["rms_error"]), fmt(c["max_abs_error"]),
                      fmt(c["final_error"]), fmt(c["settling_time"]))
    if len(shown) > 24:
        table.add_row(f"... {len(shown) - 24} more", "", "", "", "")
    out.print(table)
    if m["plant"]:
        _print_plant(m["plant"])
    for e in m["expectations"]:
        if e.get("evaluated") is False:  # its window lies after the run's end
            out.print(f"  [yellow]n/a[/]   {escape(e['claim'])}  (not evaluated: the run "
                      f"ends at {round(m['sim_time'], 3)} s)")
            continue
        mark = "[green]pass[/]" if e["passed"] else "[red]FAIL[/]"
        out.print(f"  {mark}  {escape(e['claim'])}  (value {escape(fmt(e['value']))})")


