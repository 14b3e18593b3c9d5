"""The ``hpct`` command line. Exit codes: 0 ok; 1 an expectation failed, a run diverged or
failed mid-run (``status: error``);
2 bad input (one line per problem as ``FILE:LINE:COL: path: message``, no traceback);
130 interrupted (Ctrl-C: what was simulated is still summarised and written)."""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any

import typer
import typer.core

from hpct import __version__
from hpct.atomic import json_default
from hpct.backends.base import PlantError
from hpct.config.errors import ConfigError
from hpct.console import LazyConsole, escape


class _OneLineUsageErrors(typer.core.TyperGroup):
    """Command-line mistakes (an unknown option, a bad or missing value) as one located line,
    ``--option:1:1: message``, exit 2, like every other refusal; help is still help."""

    def main(self, args: Sequence[str] | None = None, prog_name: str | None = None,
             complete_var: str | None = None, standalone_mode: bool = True,
             windows_expand_args: bool = True, **kwargs: Any) -> Any:
        kwargs["windows_expand_args"] = windows_expand_args
        errors: Any = getattr(getattr(typer.core, "_click", None), "exceptions", None)
        if errors is None:  # pragma: no cover - a typer without its own click: click's
            import importlib

            errors = importlib.import_module("click.exceptions")
        if not standalone_mode:
            return super().main(args=args, prog_name=prog_name, complete_var=complete_var,
                                standalone_mode=False, **kwargs)
        try:
            code = super().main(args=args, prog_name=prog_name, complete_var=complete_var,
                                standalone_mode=False, **kwargs)
        except errors.NoArgsIsHelpError as exc:
            exc.show()
            sys.exit(exc.exit_code)
        except errors.UsageError as exc:
            err.print(_usage_line(exc), markup=False, highlight=False, soft_wrap=True)
            sys.exit(BAD_INPUT)
        except errors.ClickException as exc:
            exc.show()
            sys.exit(exc.exit_code)
        except typer.Abort:
            sys.exit(INTERRUPTED)
        sys.exit(code if isinstance(code, int) else OK)


def _usage_line(exc: Any) -> str:
    """``WHERE:1:1: message (see hpct CMD --help)``, WHERE the option or argument at fault."""
    param = getattr(exc, "param", None)
    where = getattr(exc, "option_name", None)
    if where is None and param is not None:
        opts = getattr(param, "opts", None) or []
        where = opts[0] if opts and opts[0].startswith("-") else str(param.name or "").upper()
    command = exc.ctx.command_path if exc.ctx is not None else "hpct"
    message = exc.format_message().replace("\n", " ")
    return f"{where or command}:1:1: {message} (see {command} --help)"


app = typer.Typer(
    cls=_OneLineUsageErrors,
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Hierarchical Perceptual Control Theory experiments: run, validate, analyse.",
)
out = LazyConsole(emoji=False)
err = LazyConsole(stderr=True, emoji=False)

OK, FAILED, BAD_INPUT, INTERRUPTED = 0, 1, 2, 130

CONFIG_HELP = "experiment YAML file, or a packaged config's name (`hpct list --configs`)"
SetOpt = Annotated[
    list[str] | None,
    typer.Option("--set", "-s", help="override PATH=VALUE (VALUE is YAML); repeatable"),
]


def resolve(config: Path) -> Path:
    """A file path as given, or the packaged config it names (ConfigError if neither)."""
    from hpct.packaged import resolve as resolve_packaged

    return resolve_packaged(config)


def bad_input(message: str) -> typer.Exit:
    err.print(message, markup=False, highlight=False, soft_wrap=True)
    return typer.Exit(BAD_INPUT)


def report(exc: ConfigError) -> typer.Exit:
    for problem in exc.problems:
        err.print(str(problem), markup=False, highlight=False, soft_wrap=True)
    return typer.Exit(BAD_INPUT)


def _version(value: bool) -> None:
    if value:
        out.print(f"hpct {__version__}")
        raise typer.Exit(OK)


@app.callback()
def main(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="show version")
    ] = False,
) -> None:
    """hpct: perceptual control hierarchies declared in YAML, on real physics engines."""


# ----------------------------------------------------------------------------- run


@app.command()
def run(
    config: Annotated[Path, typer.Argument(help=CONFIG_HELP)],
    set_: SetOpt = None,
    seed: Annotated[int | None, typer.Option(help="override the config's seed")] = None,
    out_dir: Annotated[
        Path | None, typer.Option("--out", help="write metrics.json, trace.csv, plot.png here")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print only the metrics JSON")] = False,
    plot: Annotated[bool, typer.Option("--plot", help="write the plot (to --out or cwd)")] = False,
    gui: Annotated[bool, typer.Option("--gui", help="open the engine's window if it has one")]
    = False,
    video: Annotated[
        Path | None, typer.Option("--video", help="write a video of the run: FILE.gif, or "
                                  "FILE.mp4 (H.264, needs `pip install 'hpct[video]'`)")
    ] = None,
    fps: Annotated[float, typer.Option(help="frames per second of --video", min=1)] = 20.0,
    video_size: Annotated[
        str, typer.Option("--video-size", help="WIDTHxHEIGHT of --video's frames")
    ] = "640x480",
    video_speed: Annotated[
        float, typer.Option("--video-speed", help="sim seconds per video second (1: real "
                            "time)", min=0.01, max=100.0)
    ] = 1.0,
    report_dir: Annotated[
        Path | None, typer.Option("--report", help="write DIR/report.html (one self-contained "
                                  "page: diagram, metrics, claims, traces, video) and the "
                                  "files it is made from")
    ] = None,
    report_video: Annotated[
        bool, typer.Option("--report-video/--no-report-video",
                           help="record a video for --report (when the plant can render)")
    ] = True,
) -> None:
    """Run one experiment; exit 1 if it diverged or an `expect:` claim failed."""
    from hpct.config.loader import read_text
    from hpct.experiment import load

    given = str(config)
    try:
        config = resolve(config)
        text = read_text(config)  # read once: what runs is what a report records
        experiment = load(config, overrides=set_ or [], seed=seed, gui=gui, text=text)
    except ConfigError as exc:
        raise report(exc) from None
    if out_dir is not None or plot:  # before the run: an unusable --out would lose it
        _prepare_outputs(out_dir, plot)
    size = _video_size(video_size)
    session = None
    if report_dir is not None:
        from hpct.viz.report import ReportSession

        session = ReportSession.prepare(report_dir, experiment, text, set_ or [],
                                        video=video, record=report_video, error=bad_input,
                                        given=given)
        if video is None and session.video is not None:
            video = session.video
    if video is not None:
        _check_target("--video", video)
        from hpct.viz.video import VideoError, can_render, check_format

        if not can_render(experiment.resolved.spec):
            raise bad_input(f"--video:1:1: {experiment.resolved.spec.key} cannot render")
        try:
            check_format(video)
        except VideoError as exc:
            raise bad_input(f"--video:1:1: {exc}") from None
    recorder = None
    if video is not None:
        from hpct.viz.video import VideoRecorder, markers_of

        recorder = VideoRecorder(video, fps, experiment.resolved.control_dt, size=size,
                                 speed=video_speed, markers=markers_of(experiment.resolved))
    try:
        result = _run_with_progress(experiment, quiet=as_json, video=recorder)
    except PlantError as exc:  # the plant could not be built: placed at plant.params
        from hpct.config.loader import read_document

        where = read_document(config, set_ or []).problem(("plant", "params"), str(exc))
        raise bad_input(str(where)) from None
    if out_dir is not None or plot:
        try:
            _write_outputs(result, out_dir or Path("."), trace=out_dir is not None,
                           plot=plot or out_dir is not None)
        except KeyboardInterrupt:  # a second Ctrl-C: what is written is whole, the rest not
            err.print("interrupted while writing the outputs: the files written are "
                      "complete, the others were not written", markup=False)
            raise typer.Exit(INTERRUPTED) from None
        except OSError as exc:
            raise bad_input(f"--out:1:1: cannot write {exc.filename}: {exc.strerror}") \
                from None
    if session is not None:
        try:
            page = session.write(result)
        except OSError as exc:
            raise bad_input(f"--report:1:1: cannot write {exc.filename}: {exc.strerror}") \
                from None
        if not as_json:
            err.print(f"wrote {page}", markup=False, highlight=False, soft_wrap=True)
    if as_json:
        sys.stdout.write(json.dumps(result.metrics, default=json_default) + "\n")
    else:
        _print_summary(result)
    if result.status == "interrupted":
        raise typer.Exit(INTERRUPTED)
    raise typer.Exit(OK if result.passed else FAILED)


def _video_size(text: str) -> tuple[int, int]:
    from hpct.viz.video import parse_size

    try:
        return parse_size(text)
    except ValueError as exc:
        raise bad_input(f"--video-size:1:1: {exc}") from None


def _run_with_progress(experiment: Any, quiet: bool, video: Any = None) -> Any:
    if quiet or not err.is_terminal:
        return experiment.run(video=video)
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(TextColumn(f"[bold]{experiment.name}"), BarColumn(),
                  TextColumn("{task.completed:.1f}/{task.total:.1f} s sim"),
                  TimeRemainingColumn(), console=err.console, transient=True) as bar:
        task = bar.add_task("run", total=experiment.model.timing.duration)
        return experiment.run(lambda t, _: bar.update(task, completed=t), video=video)


OUTPUTS = ("metrics.json", "trace.csv", "plot.png")  # what `run --out DIR` writes


def _prepare_outputs(out_dir: Path | None, plot: bool) -> None:
    """Refuse an --out that cannot be written (a file in its place, no permission), and
    remove the files this run will write from a reused one, so none is left from before."""
    from hpct.atomic import check_writable, clear_outputs

    if out_dir is None:
        problem = check_writable(Path("."))
        if problem is not None:
            raise bad_input(f"--plot:1:1: {problem}")
        return
    problem = clear_outputs(out_dir, OUTPUTS, "run")
    if problem is not None:
        raise bad_input(f"--out:1:1: {problem}")


def _check_target(option: str, target: Path) -> None:
    from hpct.atomic import check_writable

    if target.is_dir():
        raise bad_input(f"{option}:1:1: {target} is a directory")
    problem = check_writable(target.parent)
    if problem is not None:
        raise bad_input(f"{option}:1:1: {problem}")


def _write_outputs(result: Any, directory: Path, trace: bool, plot: bool) -> None:
    from hpct.atomic import write_text

    directory.mkdir(parents=True, exist_ok=True)
    if trace:
        write_text(directory / "metrics.json",
                   json.dumps(result.metrics, indent=2, default=json_default) + "\n")
        result.rollout.to_csv(directory / "trace.csv")
    if plot:
        from hpct.viz.plots import plot_rollout

        plot_rollout(result.rollout, directory / "plot.png", title=result.metrics["name"])


def _fmt(value: Any) -> str:
    from hpct.viz import cell

    return cell(value, digits=4)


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
        table.add_row(name, _fmt(c["rms_error"]), _fmt(c["max_abs_error"]),
                      _fmt(c["final_error"]), _fmt(c["settling_time"]))
    if len(shown) > 24:
        table.add_row(f"... {len(shown) - 24} more", "", "", "", "")
    out.print(table)
    if m["plant"]:
        out.print("plant: " + ", ".join(f"{k} = {_fmt(v)}" for k, v in m["plant"].items()),
                  markup=False)
    for e in m["expectations"]:
        mark = "[green]pass[/]" if e["passed"] else "[red]FAIL[/]"
        out.print(f"  {mark}  {escape(e['claim'])}  (value {escape(_fmt(e['value']))})")


# ----------------------------------------------------------------------------- validate


@app.command()
def validate(
    configs: Annotated[
        list[Path],
        typer.Argument(help="experiment YAML files or packaged configs' names ('hpct:*': all)"),
    ],
    set_: SetOpt = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="print problems only")] = False,
    show: Annotated[
        bool, typer.Option("--show", help="print each hierarchy: perceptions, linkages, outputs")
    ] = False,
) -> None:
    """Check configs against the schema and the plants' interfaces (no engine imported)."""
    from hpct.config.loader import load_config
    from hpct.packaged import resolve_all

    try:
        paths = resolve_all(configs)
    except ConfigError as exc:
        raise report(exc) from None
    failed = False
    for path in paths:
        try:
            _, resolved = load_config(path, set_ or [])
        except ConfigError as exc:
            failed = True
            for problem in exc.problems:
                err.print(str(problem), markup=False, highlight=False, soft_wrap=True)
            continue
        if not quiet:
            n = sum(len(lv.controllers) for lv in resolved.levels)
            out.print(f"{path}: ok ({resolved.spec.key}, {len(resolved.levels)} levels, "
                      f"{n} controllers)", markup=False, highlight=False, soft_wrap=True)
        if show:
            from hpct.config.lint import warnings
            from hpct.viz.hierarchy import show as show_hierarchy

            show_hierarchy(resolved, out.console)
            for line in warnings(path, resolved, set_ or []):
                err.print(line, markup=False, highlight=False, soft_wrap=True)
    raise typer.Exit(BAD_INPUT if failed else OK)


# ----------------------------------------------------------------------------- schema, list


@app.command()
def schema(
    output: Annotated[Path | None, typer.Option("-o", "--output", help="write to FILE")] = None,
) -> None:
    """Print (or write) the JSON Schema of experiment files."""
    from hpct.config.schema import schema_text

    if output is None:
        sys.stdout.write(schema_text())
        return
    from hpct.atomic import write_text

    _check_target("-o", output)
    try:
        write_text(output, schema_text())
    except OSError as exc:
        raise bad_input(f"{output}:1:1: cannot write: {exc.strerror}") from None
    out.print(f"wrote {output}")


@app.command(name="list")
def list_(
    plant: Annotated[
        str | None, typer.Argument(help="only this plant, as BACKEND:MODEL or MODEL")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="machine-readable")] = False,
    configs: Annotated[
        bool, typer.Option("--configs", help="the packaged configs, sweeps and tune files instead")
    ] = False,
) -> None:
    """Plants with their parameters, signals, actuators and kinematics; linkage patterns."""
    if configs:
        _list_packaged(as_json)
        return
    from hpct.catalog import catalog

    data = catalog()
    if plant is not None:
        keys = {f"{p['backend']}:{p['model']}": p for p in data["plants"]}
        chosen = [p for k, p in keys.items() if plant in (k, k.split(":")[1])]
        if not chosen:
            from hpct.backends.registry import did_you_mean

            names = [*keys, *(k.split(":")[1] for k in keys)]
            raise bad_input(f"PLANT:1:1: unknown plant {plant!r}{did_you_mean(plant, names)}; "
                            f"known: {', '.join(keys)}")
        data = {"plants": chosen, "patterns": data["patterns"]}
    if as_json:
        sys.stdout.write(json.dumps(data, indent=2, default=str) + "\n")
        return
    for entry in data["plants"]:
        out.print(f"[bold]{entry['backend']}:{entry['model']}[/] - {entry['summary']}")
        params = ", ".join(f"{k}={v['default']}" for k, v in entry["params"].items())
        out.print(f"  params: {params}", markup=False)
        for key in ("signals", "actuators", "kinematics", "metrics", "task_metrics"):
            if entry[key]:
                label = key.replace("_", " ")
                out.print(f"  {label}: {', '.join(entry[key])}", markup=False)
        if entry["disturbances"]:
            kinds = "; ".join(f"{k}: {', '.join(v)}" for k, v in entry["disturbances"].items())
            out.print(f"  disturbances: {kinds}", markup=False)
    out.print("[bold]linkage patterns[/]")
    for name, summary in data["patterns"].items():
        out.print(f"  {name}: {summary}", markup=False)


def _list_packaged(as_json: bool) -> None:
    from hpct import packaged

    kinds: tuple[packaged.Kind, ...] = ("configs", "sweeps", "tunes")
    data = {kind: [{"name": name, "description": packaged.summary(path), "path": str(path)}
                   for name in packaged.names(kind) if (path := packaged.find(name, kind))]
            for kind in kinds}
    if as_json:
        sys.stdout.write(json.dumps(data, indent=2) + "\n")
        return
    for kind in kinds:
        entries = data[kind]
        out.print(f"[bold]{kind}[/] (in {packaged.folder(kind)})", highlight=False,
                  soft_wrap=True)
        width = max((len(e["name"]) for e in entries), default=0)
        for e in entries:
            out.print(f"  {e['name']:<{width}}  {e['description']}", markup=False,
                      highlight=False, soft_wrap=True)


# ----------------------------------------------------------------------------- analyze


@app.command()
def analyze(
    config: Annotated[
        Path, typer.Argument(help="experiment YAML on a linear plant, or a packaged config")
    ],
    set_: SetOpt = None,
    as_json: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
    locus: Annotated[
        str | None, typer.Option(help="root locus: PATH=A:B:N varies PATH over N values")
    ] = None,
    plot: Annotated[Path | None, typer.Option(help="write the root-locus plot to FILE")] = None,
    grid: Annotated[
        list[str] | None,
        typer.Option(help="PATH=A:B:N, repeatable: eigenvalues over the grid (cross product) "
                     "in one batched call; prints how many points are stable and the fastest"),
    ] = None,
    csv: Annotated[
        Path | None, typer.Option(help="--grid: write every point's eigenvalues to FILE.csv")
    ] = None,
) -> None:
    """Closed-loop eigenvalues, damping ratios and dominant time constant (linear plants)."""
    from hpct.analysis import AnalysisError, analyse, root_locus

    try:
        config = resolve(config)
        if grid:
            if locus is not None:
                raise bad_input("--grid:1:1: give --grid or --locus, not both")
            _analyse_grid(config, set_ or [], grid, csv, as_json)
            return
        if csv is not None:
            raise bad_input("--csv:1:1: --csv goes with --grid")
        if locus is None:
            result = analyse(config, set_ or [])
            if as_json:
                sys.stdout.write(json.dumps(result.as_dict()) + "\n")
            else:
                _print_analysis(result)
            return
        path, values = _span_arg(locus, "--locus:1:1", least=2, most=MAX_LOCUS_POINTS)
        loci = root_locus(config, set_ or [], path, values)
        if plot is not None:
            from hpct.viz.plots import plot_root_locus

            plot_root_locus(loci, plot, parameter=path)
        if as_json:
            sys.stdout.write(json.dumps([x.as_dict() for x in loci]) + "\n")
        else:
            sys.stdout.write("".join(  # plain lines: a thousand print in milliseconds
                f"{path} = {x.value:.4g}: " + ", ".join(_fmt_complex(z) for z in x.eigenvalues)
                + "\n" for x in loci))
            sys.stdout.flush()
            if plot is not None:
                out.print(f"wrote {plot}")
    except ConfigError as exc:
        # the varied paths are applied after the --set overrides: place them at their option
        axes = [("--grid", i) for i in range(1, len(grid or []) + 1)] or [("--locus", 1)]
        raise report(_placed_after_sets(exc, len(set_ or []), axes)) from None
    except AnalysisError as exc:
        raise bad_input(f"{config}:1:1: {exc}") from None


def _placed_after_sets(exc: ConfigError, sets: int, axes: list[tuple[str, int]]
                       ) -> ConfigError:
    """Problems of overrides appended after the ``sets`` --set ones, placed at the option
    (``axes[k]``: its name and use) that made the k-th of them."""
    import dataclasses

    problems = []
    for p in exc.problems:
        k = p.line - sets - 1
        if p.file == "--set" and 0 <= k < len(axes):
            name, use = axes[k]
            message = p.message.split(" (from --set ")[0]
            p = dataclasses.replace(p, file=name, line=use, message=message)
        problems.append(p)
    return ConfigError(problems)


MAX_LOCUS_POINTS = 10_000


MAX_GRID_POINTS = 10_000_000


def _analyse_grid(config: Path, overrides: list[str], specs: list[str], csv: Path | None,
                  as_json: bool) -> None:
    from hpct.analysis import analyse_grid

    axes: list[tuple[str, list[float]]] = []
    for i, spec in enumerate(specs, 1):
        path, values = _span_arg(spec, f"--grid:{i}:1", least=1, most=MAX_GRID_POINTS)
        axes.append((path.strip(), values))
    count = 1
    for _, values in axes:
        count *= len(values)
    if count > MAX_GRID_POINTS:
        raise bad_input(f"--grid:1:1: the grid has {count:,} points; at most "
                        f"{MAX_GRID_POINTS:,}")
    if csv is not None:
        _check_target("--csv", csv)
    result = analyse_grid(config, overrides, axes)
    summary = result.summary()
    if csv is not None:
        result.write_csv(csv)
    if as_json:
        sys.stdout.write(json.dumps(summary) + "\n")
        return
    how = "from the grid's corners (multi-affine)" if summary["multilinear"] \
        else "point by point"
    out.print(f"{summary['points']:,} points over {len(axes)} axes, built {how}; stable: "
              f"{summary['stable']:,}", highlight=False, soft_wrap=True)
    for key in ("fastest", "slowest_stable"):
        if key in summary:
            at = ", ".join(f"{p}={v:.6g}" for p, v in summary[key]["point"].items())
            out.print(f"{key.replace('_', ' ')}: dominant time constant "
                      f"{summary[key]['dominant_time_constant']:.6g} s at {at}",
                      highlight=False, soft_wrap=True)
    if csv is not None:
        out.print(f"wrote {csv}", highlight=False)


def _span_arg(text: str, where: str, least: int, most: int) -> tuple[str, list[float]]:
    """``PATH=A:B:N`` as (PATH, N values from A to B); a located bad_input otherwise."""
    path, _, span = text.partition("=")
    try:
        a, b, n = span.split(":")
        return path, _linspace(float(a), float(b), int(n), most, least)
    except ValueError:
        raise bad_input(f"{where}: expected PATH=A:B:N (A, B finite, N whole in {least} .. "
                        f"{most:,}), got {text!r}") from None


def _linspace(a: float, b: float, n: int, most: int = MAX_LOCUS_POINTS,
              least: int = 2) -> list[float]:
    import math

    if n < least or n > most or not (math.isfinite(a) and math.isfinite(b)):
        raise ValueError
    if n == 1:
        return [a]
    return [a + (b - a) * i / (n - 1) for i in range(n)]


def _fmt_complex(z: complex) -> str:
    if abs(z.imag) < 1e-12:
        return f"{z.real:.6g}"
    return f"{z.real:.6g}{z.imag:+.6g}j"


def _print_analysis(result: Any) -> None:
    from rich.table import Table

    table = Table("eigenvalue", "damping ratio", "time constant s")
    for z, zeta, tau in zip(result.eigenvalues, result.damping, result.time_constants,
                            strict=True):
        table.add_row(_fmt_complex(z), _fmt(zeta), _fmt(tau))
    out.print(table)
    out.print(f"stable: {result.stable}; dominant time constant: "
              f"{_fmt(result.dominant_time_constant)} s")


# ----------------------------------------------------------------------------- compare


@app.command()
def compare(
    topic: Annotated[str, typer.Argument(help="which comparison (see `hpct compare --help`)")],
    as_json: Annotated[bool, typer.Option("--json", help="print JSON rows")] = False,
    quick: Annotated[bool, typer.Option("--quick", help="fewer scenarios or a coarser search")]
    = False,
    markdown: Annotated[bool, typer.Option("--markdown", help="print a markdown table")]
    = False,
) -> None:
    """Side-by-side table of HPCT and a conventional baseline on the same plant."""
    from hpct.baselines import available, load_topic, markdown_table

    topics = available()
    if topic not in topics:
        from hpct.backends.registry import did_you_mean

        raise bad_input(f"TOPIC:1:1: unknown comparison {topic!r}{did_you_mean(topic, topics)}; "
                        f"available: {', '.join(topics) or 'none'}")
    module = load_topic(topic)
    rows = module.compare(quick=quick)
    if as_json:
        sys.stdout.write(json.dumps(rows, default=json_default) + "\n")
        return
    if markdown:
        sys.stdout.write(markdown_table(rows) + "\n")
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=module.TITLE)
    keys = list(rows[0]) if rows else []
    for key in keys:
        table.add_column(key)
    for row in rows:
        table.add_row(*(_fmt(row[k]) for k in keys))
    Console(emoji=False, width=max(out.width, 160)).print(table)  # wide tables stay legible


# ----------------------------------------------------------------------------- report, plot


@app.command(name="report")
def report_cmd(
    directory: Annotated[Path, typer.Argument(help="a folder written by run --report or --out")],
    config: Annotated[
        Path | None, typer.Option(help="the run's config (needed for an --out folder)")
    ] = None,
    set_: SetOpt = None,
    seed: Annotated[int | None, typer.Option(help="the run's seed (default: metrics.json's)")]
    = None,
) -> None:
    """Make DIR/report.html again from DIR's metrics.json, trace and run.json."""
    from hpct.viz.folder import LocatedError
    from hpct.viz.report import remake

    try:
        page = remake(directory, config, set_ or [], seed)
    except ConfigError as exc:
        raise report(exc) from None
    except LocatedError as exc:
        raise bad_input(str(exc)) from None
    except FileNotFoundError as exc:
        raise bad_input(f"{directory}:1:1: no {exc.filename} (a folder written by run --out "
                        "or --report has it)" if exc.filename
                        else f"{directory}:1:1: {exc}") from None
    except (OSError, ValueError, KeyError) as exc:
        raise bad_input(f"{directory}:1:1: cannot make the report: {exc}") from None
    out.print(f"wrote {page}", markup=False, highlight=False, soft_wrap=True)


PLOT_SUFFIXES = (".png", ".svg", ".pdf")


@app.command()
def plot(
    directory: Annotated[Path, typer.Argument(help="a folder written by run --out or --report")],
    output: Annotated[Path | None, typer.Option("-o", "--output", help="FILE.png, .svg or "
                                                ".pdf (default DIR/plot.png)")] = None,
    controllers: Annotated[
        str | None, typer.Option(help="comma-separated controllers or levels (default all)")
    ] = None,
    signals: Annotated[
        str, typer.Option(help="comma-separated: perception, reference, output")
    ] = "perception,reference",
    start: Annotated[float | None, typer.Option("--from", help="start time (s)")] = None,
    stop: Annotated[float | None, typer.Option("--to", help="end time (s)")] = None,
) -> None:
    """Draw the traces of an existing run folder again, without re-running it."""
    from hpct.viz.plots import SIGNALS, plot_folder

    chosen = [s.strip() for s in signals.split(",") if s.strip()]
    unknown = [s for s in chosen if s not in SIGNALS]
    if unknown or not chosen:
        raise bad_input(f"--signals:1:1: unknown signal(s) {', '.join(unknown) or '(none)'}; "
                        f"choose from {', '.join(SIGNALS)}")
    for option, value in (("--from", start), ("--to", stop)):
        if value is not None and not math.isfinite(value):
            raise bad_input(f"{option}:1:1: must be a finite time in seconds, got {value}")
    if start is not None and stop is not None and stop <= start:
        raise bad_input(f"--to:1:1: the end ({stop:g} s) must come after the start ({start:g} s)")
    target = output or directory / "plot.png"
    if target.suffix.lower() not in PLOT_SUFFIXES:
        raise bad_input(f"-o:1:1: unknown plot format {target.suffix or '(none)'!r}; use "
                        + ", ".join(PLOT_SUFFIXES))
    from hpct.viz.folder import LocatedError, trace_path

    if trace_path(directory) is None:
        raise bad_input(f"{directory}:1:1: no trace.csv or trace.npz here (write one with "
                        "run --out DIR or --report DIR)")
    _check_target("-o", target)
    names = None if controllers is None else [c.strip() for c in controllers.split(",")
                                              if c.strip()]
    try:
        plot_folder(directory, target, names, chosen, (start, stop))
    except ConfigError as exc:
        raise report(exc) from None
    except LocatedError as exc:
        raise bad_input(str(exc)) from None
    except OSError as exc:
        raise bad_input(f"-o:1:1: cannot write {target}: {exc.strerror}") from None
    out.print(f"wrote {target}", markup=False, highlight=False, soft_wrap=True)


# ----------------------------------------------------------------------------- diagram


@app.command()
def diagram(
    config: Annotated[Path, typer.Argument(help=CONFIG_HELP)],
    output: Annotated[
        Path, typer.Option("-o", "--output", help="FILE.svg, .png or .pdf (graphviz's dot); "
                           ".dot or .gv: the DOT source (no dot needed)")
    ],
    set_: SetOpt = None,
) -> None:
    """Draw the hierarchy: controllers per level, linkages, drives, actuators."""
    from hpct.config.loader import load_config
    from hpct.viz import diagram as dg

    suffix = output.suffix.lower()
    if suffix not in (*dg.FORMATS, *dg.SOURCE_SUFFIXES):
        raise bad_input(f"-o:1:1: unknown diagram format {suffix or '(none)'!r}; use "
                        + ", ".join((*dg.FORMATS, *dg.SOURCE_SUFFIXES)))
    try:
        _, resolved = load_config(resolve(config), set_ or [])
    except ConfigError as exc:
        raise report(exc) from None
    _check_target("-o", output)
    try:
        dg.write(resolved, output)
    except dg.DiagramError as exc:
        err.print(f"hpct diagram: {exc}", markup=False, highlight=False, soft_wrap=True)
        raise typer.Exit(FAILED) from None
    except OSError as exc:
        raise bad_input(f"-o:1:1: cannot write {output}: {exc.strerror}") from None
    out.print(f"wrote {output}", markup=False, highlight=False)


def _register_plugins() -> None:
    """Commands that live with their subsystem (``hpct sweep``, ``hpct results``,
    ``hpct tune``)."""
    import importlib.util

    if importlib.util.find_spec("hpct.sweep.commands") is not None:
        from hpct.sweep.commands import register

        register(app)
    if importlib.util.find_spec("hpct.tune.commands") is not None:
        from hpct.tune.commands import register as register_tune

        register_tune(app)


_register_plugins()
