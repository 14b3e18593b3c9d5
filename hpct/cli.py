"""The ``hpct`` command line. Exit codes: 0 ok; 1 an expectation failed, a run diverged or
failed mid-run (``status: error``);
2 bad input (one line per problem as ``FILE:LINE:COL: path: message``, no traceback);
130 interrupted (Ctrl-C: what was simulated is still summarised and written)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from hpct import __version__
from hpct.backends.base import PlantError
from hpct.config.errors import ConfigError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Hierarchical Perceptual Control Theory experiments: run, validate, analyse.",
)
out = Console(emoji=False)
err = Console(stderr=True, emoji=False)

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
        Path | None, typer.Option("--video", help="write an animated GIF of the run")
    ] = None,
    fps: Annotated[float, typer.Option(help="frames per second of --video", min=1)] = 20.0,
) -> None:
    """Run one experiment; exit 1 if it diverged or an `expect:` claim failed."""
    from hpct.experiment import load

    try:
        config = resolve(config)
        experiment = load(config, overrides=set_ or [], seed=seed, gui=gui)
    except ConfigError as exc:
        raise report(exc) from None
    if out_dir is not None or plot:  # before the run: an unusable --out would lose it
        _prepare_outputs(out_dir, plot)
    if video is not None:
        _check_target("--video", video)
        from hpct.backends.base import Plant
        from hpct.backends.registry import plant_class

        if plant_class(experiment.resolved.spec).render is Plant.render:
            raise bad_input(f"--video:1:1: {experiment.resolved.spec.key} cannot render")
    recorder = None
    if video is not None:
        from hpct.viz.video import GifRecorder

        recorder = GifRecorder(video, fps, experiment.resolved.control_dt)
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
    if as_json:
        sys.stdout.write(json.dumps(result.metrics, default=_json_default) + "\n")
    else:
        _print_summary(result)
    if result.status == "interrupted":
        raise typer.Exit(INTERRUPTED)
    raise typer.Exit(OK if result.passed else FAILED)


def _run_with_progress(experiment: Any, quiet: bool, video: Any = None) -> Any:
    if quiet or not err.is_terminal:
        return experiment.run(video=video)
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(TextColumn(f"[bold]{experiment.name}"), BarColumn(),
                  TextColumn("{task.completed:.1f}/{task.total:.1f} s sim"),
                  TimeRemainingColumn(), console=err, transient=True) as bar:
        task = bar.add_task("run", total=experiment.model.timing.duration)
        return experiment.run(lambda t, _: bar.update(task, completed=t), video=video)


OUTPUTS = ("metrics.json", "trace.csv", "plot.png")  # what `run --out DIR` writes


def _prepare_outputs(out_dir: Path | None, plot: bool) -> None:
    """Refuse an --out that cannot be written (a file in its place, no permission), and
    remove the files this run will write from a reused one, so none is left from before."""
    from hpct.atomic import check_writable

    directory = out_dir or Path(".")
    problem = check_writable(directory)
    if problem is not None:
        raise bad_input(f"{'--out' if out_dir is not None else '--plot'}:1:1: {problem}")
    if out_dir is None:
        return
    for name in OUTPUTS:
        target = out_dir / name
        if target.is_dir():
            raise bad_input(f"--out:1:1: {target} is a directory; the run writes a file there")
        target.unlink(missing_ok=True)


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
                   json.dumps(result.metrics, indent=2, default=_json_default) + "\n")
        result.rollout.to_csv(directory / "trace.csv")
    if plot:
        from hpct.viz.plots import plot_rollout

        plot_rollout(result.rollout, directory / "plot.png", title=result.metrics["name"])


def _json_default(value: Any) -> Any:
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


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

            show_hierarchy(resolved, out)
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
        bool, typer.Option("--configs", help="the packaged configs and sweeps instead")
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
            raise bad_input(f"unknown plant {plant!r}{did_you_mean(plant, names)}; "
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

    kinds: tuple[packaged.Kind, ...] = ("configs", "sweeps")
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
) -> None:
    """Closed-loop eigenvalues, damping ratios and dominant time constant (linear plants)."""
    from hpct.analysis import AnalysisError, analyse, root_locus

    try:
        config = resolve(config)
        if locus is None:
            result = analyse(config, set_ or [])
            if as_json:
                sys.stdout.write(json.dumps(result.as_dict()) + "\n")
            else:
                _print_analysis(result)
            return
        path, _, span = locus.partition("=")
        try:
            a, b, n = span.split(":")
            values = _linspace(float(a), float(b), int(n))
        except ValueError:
            raise bad_input(f"--locus:1:1: expected PATH=A:B:N (A, B finite, N whole in 2 .. "
                            f"{MAX_LOCUS_POINTS:,}), got {locus!r}") from None
        loci = root_locus(config, set_ or [], path, values)
        if plot is not None:
            from hpct.viz.plots import plot_root_locus

            plot_root_locus(loci, plot, parameter=path)
        if as_json:
            sys.stdout.write(json.dumps([x.as_dict() for x in loci]) + "\n")
        else:
            for x in loci:
                out.print(f"{path} = {x.value:.4g}: " + ", ".join(_fmt_complex(z)
                                                                  for z in x.eigenvalues))
            if plot is not None:
                out.print(f"wrote {plot}")
    except ConfigError as exc:
        raise report(exc) from None
    except AnalysisError as exc:
        raise bad_input(f"{config}: {exc}") from None


MAX_LOCUS_POINTS = 10_000


def _linspace(a: float, b: float, n: int) -> list[float]:
    import math

    if n < 2 or n > MAX_LOCUS_POINTS or not (math.isfinite(a) and math.isfinite(b)):
        raise ValueError
    return [a + (b - a) * i / (n - 1) for i in range(n)]


def _fmt_complex(z: complex) -> str:
    if abs(z.imag) < 1e-12:
        return f"{z.real:.6g}"
    return f"{z.real:.6g}{z.imag:+.6g}j"


def _print_analysis(result: Any) -> None:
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

        raise bad_input(f"unknown comparison {topic!r}{did_you_mean(topic, topics)}; "
                        f"available: {', '.join(topics) or 'none'}")
    module = load_topic(topic)
    rows = module.compare(quick=quick)
    if as_json:
        sys.stdout.write(json.dumps(rows, default=_json_default) + "\n")
        return
    if markdown:
        sys.stdout.write(markdown_table(rows) + "\n")
        return
    table = Table(title=module.TITLE)
    keys = list(rows[0]) if rows else []
    for key in keys:
        table.add_column(key)
    for row in rows:
        table.add_row(*(_fmt(row[k]) for k in keys))
    Console(emoji=False, width=max(out.width, 160)).print(table)  # wide tables stay legible


def _register_plugins() -> None:
    """Commands that live with their subsystem (``hpct sweep``, ``hpct results``)."""
    import importlib.util

    if importlib.util.find_spec("hpct.sweep.commands") is not None:
        from hpct.sweep.commands import register

        register(app)


_register_plugins()
