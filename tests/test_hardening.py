"""Hostile and mistaken inputs (issue 14): each is refused as one located line
(``FILE:LINE:COL: path: message``, exit 2) before anything is simulated or allocated, or
ends as a result; outputs are written atomically; sweep stores never mix results.

Each test here failed on the code before the hardening: the cases named in the issue.
"""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import pytest

from tests.conftest import CONFIGS, console_script
from tests.test_config_errors import (
    DISTURB,
    POINT_MASS,
    Case,
    _place,
    body,
    check_report,
    invoke,
    pm,
    pm_disturbed,
)

FINITE = r"must be a finite number, got (nan|inf|-inf)|finite number"

NON_FINITE = [
    Case("nan_gain", pm("kp: 1.0}", "^kp: .nan}"), body("kp"), FINITE),
    Case("inf_gain_in_defaults", pm("defaults: {kp: 4.0}", "defaults: {^kp: .inf}"),
         "levels.velocity.defaults.kp", FINITE),
    Case("nan_gain_as_string", pm("kp: 1.0}", '^kp: "nan"}'), body("kp"), FINITE),
    Case("inf_limit", pm("kp: 1.0}", "kp: 1.0, ^limit: .inf}"), body("limit"), FINITE),
    Case("inf_limit_in_a_pair", pm("kp: 1.0}", "kp: 1.0, limit: [-1.0, ^.inf]}"),
         body("limit.1"), FINITE),
    Case("nan_step_time", pm("{steps: [[1.0, 1.0]]}", "{steps: [[^.nan, 1.0]]}"),
         "references.x.steps.0.0", FINITE),
    Case("nan_step_value", pm("{steps: [[1.0, 1.0]]}", "{steps: [[1.0, ^.NaN]]}"),
         "references.x.steps.0.1", FINITE),
    Case("nan_disturbance_value", pm_disturbed("value: 1.0", "^value: .nan"),
         "disturbances.0.value", FINITE),
    Case("inf_disturbance_time", pm_disturbed("at: 1.0", "^at: .inf"),
         "disturbances.0.at", FINITE),
    Case("inf_plant_parameter", pm("{mass: 1.0}", "{^mass: .inf}"), "plant.params.mass",
         FINITE),
    Case("inf_plant_parameter_as_string", pm("{mass: 1.0}", '{^mass: "inf"}'),
         "plant.params.mass", FINITE),
    Case("nan_perception_weight", pm("perceive: mass.x,", "perceive: {^mass.x: .nan},"),
         body("perceive.mass.x"), FINITE),
    Case("inf_linkage_entry", pm("linkage: identity", "linkage: [[^.inf]]"),
         "levels.velocity.linkage.0.0", FINITE),
    Case("nan_number_reference", pm("x: {steps: [[1.0, 1.0]]}", "^x: .nan"), "references.x",
         FINITE),
    Case("inf_duration", pm("duration: 2.0", "^duration: .inf"), "timing.duration", FINITE),
    Case("nan_in_a_pattern_option", pm("linkage: identity",
                                       "linkage: {pattern: legged, options: {^gain: .nan}}"),
         "levels.velocity.linkage.options.gain", FINITE, lines=None),
    Case("inf_expectation_bound", pm("{metric: status, eq: ok}",
                                     "{metric: sim_time, ^lt: .inf}"),
         "expect.0.lt", FINITE),
]

SIZES = [
    Case("huge_duration", pm("duration: 2.0", "^duration: 1e9"), "timing.duration",
         r"1e\+09 s at control_dt 0\.001 s is 1e\+12 control ticks, a rollout of about "
         r"[\d.]+ TiB \(limits: .*\): shorten timing\.duration or raise timing\.control_dt",
         lines=2),  # and the physics steps
    Case("tiny_physics_dt", pm("physics_dt: 0.001, control_dt: 0.001",
                               "^physics_dt: 1e-300, control_dt: 0.001"),
         "timing.physics_dt", r"is 2e\+300 physics steps \(limit .*\): raise timing\."
         r"physics_dt", lines=None),
    Case("seed_beyond_int64", pm("seed: 0", "^seed: 9223372036854775808"), "seed",
         r"less than or equal to 9223372036854775807"),
    Case("kicks_every_nanosecond",
         POINT_MASS + "disturbances:\n  - kind: impulse\n    target: mass\n"
         "    random: {^every: 1.0e-9, magnitude: 1.0}\n",
         "disturbances.0.random.every", r"is 2e\+09 events \(limit .*\): raise random\.every"),
]


@pytest.mark.parametrize("case", NON_FINITE + SIZES, ids=[c.id for c in NON_FINITE + SIZES])
def test_refused_at_its_token(case: Case, tmp_path: Path) -> None:
    text, at = _place(case.text)
    assert at is not None
    file = tmp_path / "exp.yaml"
    file.write_text(text)
    for command in ("validate", "run"):  # run refuses before it allocates or simulates
        code, _, stderr = invoke([command, str(file)])
        assert code == 2, stderr
        check_report(stderr, str(file), at, case.path, case.message, case.lines)


@pytest.mark.parametrize(("value", "path"), [
    ("levels.position.controllers.x.kp=.nan", "levels.position.controllers.x.kp"),
    ("plant.params.mass=-.inf", "plant.params.mass"),
    ("references.x=[.nan]", "references.x.0"),
])
def test_non_finite_set_value_names_the_argument(value: str, path: str,
                                                 tmp_path: Path) -> None:
    file = tmp_path / "exp.yaml"
    file.write_text(POINT_MASS)
    code, _, stderr = invoke(["validate", str(file), "--set", "seed=1", "--set", value])
    assert code == 2
    check_report(stderr, "--set", (2, 1), path, FINITE)


@pytest.mark.parametrize("override,says", [
    ("levels.position.controllers.0.name=bad name", "must be letters, digits and _"),
    ("levels.position.controllers.x.name=", "must be letters, digits and _"),
    ("levels.velocity.controllers.vx.name=x", "duplicate controller name 'x'"),
    ("levels.position.controllers.x.name=vx", "duplicate controller name 'vx'"),
    ("levels.position.controllers.x={name: vx, perceive: mass.x, kp: 1}",
     "duplicate controller name 'vx'"),
    ("levels.0.name=velocity", "duplicate level name 'velocity'"),
    ("levels.1.name=position", "duplicate level name 'position'"),
], ids=["bad_name", "empty_name", "duplicate_later", "duplicate_earlier",
        "whole_controller", "level_earlier", "level_later"])
def test_a_name_given_with_set_is_placed_at_the_set(override: str, says: str) -> None:
    """Issue 29 item 16: a bad or repeated name given with --set was placed at the config
    file's line (of the controller, or of the other controller of that name)."""
    code, _, stderr = invoke(["validate", str(CONFIGS / "two_level.yaml"), "--set", "seed=1",
                              "--set", override])
    assert code == 2
    first = stderr.splitlines()[0]
    assert first.startswith("--set:2:1: ") and says in first, stderr
    assert f"(from --set {override})" in first


def test_a_bad_name_in_the_file_is_placed_at_its_value(tmp_path: Path) -> None:
    file = tmp_path / "exp.yaml"
    file.write_text((CONFIGS / "two_level.yaml").read_text().replace("{name: x,", "{name: 9x,"))
    code, _, stderr = invoke(["validate", str(file)])
    assert code == 2
    check_report(stderr, str(file), (15, 10), "levels.position.controllers.9x.name",
                 "must be letters, digits and _")


def test_infinite_bob_mass_does_not_abort_the_process() -> None:
    """pymunk aborted the whole process (SIGABRT) on an infinite mass."""
    proc = subprocess.run([*console_script(), "run", str(CONFIGS / "pendulum.yaml"),
                           "--set", "plant.params.bob_mass=.inf", "--json"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2, proc.stderr
    check_report(proc.stderr, "--set", (1, 1), "plant.params.bob_mass", FINITE)


@pytest.mark.parametrize("seed", ["9223372036854775808", "-1"])
def test_run_seed_option_out_of_range(seed: str, tmp_path: Path) -> None:
    file = tmp_path / "exp.yaml"
    file.write_text(POINT_MASS)
    code, _, stderr = invoke(["run", str(file), "--seed", seed])
    assert code == 2
    check_report(stderr, "--seed", (1, 1), "seed", r"0 \.\. 2\^63-1")


def test_removing_a_second_quadruped_leg_is_refused_by_validate() -> None:
    """The plant refused it mid-run (blamed on plant.params); validate passed it."""
    two = ("disturbances=[{kind: remove_leg, target: leg0, at: 3.0}, "
           "{kind: remove_leg, target: leg2, at: 4.0}]")
    code, _, stderr = invoke(["validate", str(CONFIGS / "quadruped_leg_loss.yaml"),
                              "--set", two])
    assert code == 2
    check_report(stderr, "--set", (1, 1), "disturbances.1.target",
                 r"removing leg2 leaves 2 of 4 legs \(removed: leg0, leg2\); at least 3")
    one_twice = ("disturbances=[{kind: remove_leg, target: leg0, at: 3.0}, "
                 "{kind: remove_leg, target: leg0, at: 4.0}]")
    code, _, stderr = invoke(["validate", str(CONFIGS / "quadruped_leg_loss.yaml"),
                              "--set", one_twice])
    assert code == 0, stderr


def test_the_base_configs_are_valid(tmp_path: Path) -> None:
    for i, text in enumerate((POINT_MASS, POINT_MASS + DISTURB)):
        file = tmp_path / f"ok{i}.yaml"
        file.write_text(text)
        code, _, stderr = invoke(["validate", str(file)])
        assert code == 0, stderr


# ---------------------------------------------------------------------------- outputs


def _config(tmp_path: Path, duration: float = 2.0) -> Path:
    file = tmp_path / "exp.yaml"
    file.write_text(POINT_MASS.replace("duration: 2.0", f"duration: {duration}"))
    return file


@pytest.mark.parametrize("where", ["file_in_place", "under_a_file"])
def test_unusable_out_is_refused_before_the_run(where: str, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    """The run was simulated, then lost when --out could not be written."""
    from hpct.experiment import Experiment

    def no_run(*args: object, **kwargs: object) -> None:
        raise AssertionError("the run started")

    monkeypatch.setattr(Experiment, "run", no_run)
    blocker = tmp_path / "taken"
    blocker.write_text("a file")
    out = blocker if where == "file_in_place" else blocker / "sub"
    code, stdout, stderr = invoke(["run", str(_config(tmp_path)), "--out", str(out)])
    assert code == 2 and stdout == ""
    message = "is a file, not a directory" if where == "file_in_place" else "cannot write in"
    check_report(stderr, "--out", (1, 1), "", message)


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_out_is_refused_before_the_run(tmp_path: Path) -> None:
    out = tmp_path / "ro"
    out.mkdir()
    out.chmod(0o555)
    code, _, stderr = invoke(["run", str(_config(tmp_path)), "--out", str(out)])
    assert code == 2
    check_report(stderr, "--out", (1, 1), "", "cannot write in")


def test_reused_out_keeps_no_stale_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A second Ctrl-C while plotting left the previous run's plot.png beside new metrics."""
    import json

    import hpct.viz.plots

    out = tmp_path / "out"
    out.mkdir()
    for name in ("metrics.json", "trace.csv", "plot.png"):
        (out / name).write_text("from the previous run")

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(hpct.viz.plots, "plot_rollout", interrupted)
    code, _, stderr = invoke(["run", str(_config(tmp_path)), "--out", str(out)])
    assert code == 130, stderr
    assert json.loads((out / "metrics.json").read_text())["status"] == "ok"
    assert (out / "trace.csv").read_text().startswith("t,")
    assert not (out / "plot.png").exists()
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json", "trace.csv"]


def test_second_ctrl_c_while_writing_leaves_no_truncated_trace(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import csv

    import hpct.rollout

    real = csv.writer

    class Interrupted:
        def __init__(self, fh: object) -> None:
            self.inner = real(fh)  # type: ignore[arg-type]

        def writerow(self, row: object) -> None:
            self.inner.writerow(row)  # type: ignore[arg-type]

        def writerows(self, rows: object) -> None:
            for i, row in enumerate(rows):  # type: ignore[attr-defined]
                if i == 100:
                    raise KeyboardInterrupt
                self.inner.writerow(row)

    monkeypatch.setattr(hpct.rollout.csv, "writer", Interrupted)
    out = tmp_path / "out"
    code, _, stderr = invoke(["run", str(_config(tmp_path)), "--out", str(out)])
    assert code == 130, stderr
    assert not (out / "trace.csv").exists()  # whole or absent, never truncated
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json"]


def test_outputs_are_whole_and_leave_no_temporary_files(tmp_path: Path) -> None:
    out = tmp_path / "out"
    code, _, stderr = invoke(["run", str(_config(tmp_path)), "--out", str(out)])
    assert code == 0, stderr
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json", "plot.png", "trace.csv"]
    assert (out / "plot.png").stat().st_mode & 0o044  # readable like a plainly written file


@pytest.mark.parametrize("where", ["a_directory", "under_a_file"])
def test_schema_output_that_cannot_be_written(where: str, tmp_path: Path) -> None:
    blocker = tmp_path / "taken"
    blocker.write_text("a file")
    target = tmp_path if where == "a_directory" else blocker / "schema.json"
    code, _, stderr = invoke(["schema", "-o", str(target)])
    assert code == 2
    check_report(stderr, "-o", (1, 1), "", "is a directory|is a file, not a directory")
    assert blocker.read_text() == "a file"


# ---------------------------------------------------------------------------- errors mid-run


def test_an_error_in_the_plant_mid_run_ends_as_a_result(tmp_path: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    """It was reported as a configuration error at plant.params (exit 2), the run lost."""
    import csv
    import json

    from hpct.backends.base import PlantError
    from hpct.backends.linear import LinearPlant

    real = LinearPlant.step
    steps = [0]

    def failing(self: LinearPlant) -> None:  # type: ignore[type-arg]
        steps[0] += 1
        if steps[0] > 1000:  # 1 s at physics_dt 0.001
            raise PlantError("the engine gave up")
        real(self)

    monkeypatch.setattr(LinearPlant, "step", failing)
    out = tmp_path / "out"
    code, stdout, stderr = invoke(["run", str(_config(tmp_path)), "--out", str(out)])
    assert code == 1, stderr
    assert "plant.params" not in stderr
    assert "error at t = 1.000 s (PlantError: the engine gave up)" in stdout
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "error" and metrics["error_at"] == pytest.approx(1.0)
    assert metrics["reason"] == "PlantError: the engine gave up"
    rows = list(csv.reader((out / "trace.csv").open()))
    assert len(rows) == 1 + 1000  # the header and every finished tick


# ---------------------------------------------------------------------------- the YAML reader

YAML_CASES = [
    ("deeply_nested_list", "name: a\nx: " + "[" * 5000 + "]" * 5000 + "\n", (1, 1),
     r"YAML: nested more than 100 levels deep"),
    ("deeply_nested_mapping", "name: a\nx: " + "{a: " * 3000 + "1" + "}" * 3000 + "\n",
     (1, 1), r"YAML: nested more than 100 levels deep"),
    ("control_character", "name: a\x01b\n", (1, 8), r"YAML: control character U\+0001"),
    ("nul_character", "seed: 0\nname: a\x00\n", (2, 8), r"YAML: control character U\+0000"),
    ("integer_of_5000_digits", "name: a\nseed: " + "9" * 5000 + "\n", (2, 7),
     r"unreadable value: Exceeds the limit"),
]


@pytest.mark.parametrize(("text", "at", "message"), [c[1:] for c in YAML_CASES],
                         ids=[c[0] for c in YAML_CASES])
def test_the_yaml_reader_locates_every_problem(text: str, at: tuple[int, int], message: str,
                                               tmp_path: Path) -> None:
    """Each raised RecursionError, ReaderError or ValueError: a traceback, exit 1."""
    file = tmp_path / "exp.yaml"
    file.write_text(text)
    proc = subprocess.run([*console_script(), "validate", str(file)], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 2, proc.stderr
    check_report(proc.stderr, str(file), at, "", message, lines=None)


@pytest.mark.parametrize(("value", "message"), [
    ("x=" + "[" * 3000, r"nested more than 100 levels deep"),
    ("seed=" + "9" * 5000, r"unreadable value"),
    ("description=&a [*a]", r"an alias refers to a node that contains it"),
    ("description=!!python/object/apply:os.system [x]", r"tag not allowed"),
])
def test_set_values_get_the_readers_guards(value: str, message: str, tmp_path: Path) -> None:
    file = tmp_path / "exp.yaml"
    file.write_text(POINT_MASS)
    code, _, stderr = invoke(["validate", str(file), "--set", value])
    assert code == 2
    check_report(stderr, "--set", (1, 1), value.split("=")[0], message)


def test_set_path_typo_gets_did_you_mean(tmp_path: Path) -> None:
    file = tmp_path / "exp.yaml"
    file.write_text(POINT_MASS)
    code, _, stderr = invoke(["validate", str(file), "--set", "timming.duration=3"])
    assert code == 2
    check_report(stderr, "--set", (1, 1), "timming.duration",
                 r"no key 'timming' under the top level \(did you mean 'timing'\?\)")


@pytest.mark.parametrize(("value", "message"), [
    ("plant.params.terrain.cell=1e-6", r"heightfield of 6\.4e\+13 cells \(limit 1,000,000\)"),
    ("plant.params.world.solver_iterations=1000000000", r"less than or equal to 10000"),
    ("plant.params.terrain={kind: stairs, count: 100000}", r"less than or equal to 1000"),
    ("plant.params.terrain={kind: slope, angle_deg: -30}",
     r"^--set:1:1: plant\.params\.terrain\.angle_deg: Input should be greater than -30"),
    ("plant.params.terrain={kind: slope, angle_deg: 0}", r"terrain: angle_deg 0 is flat"),
    ("plant.params.terrain={kind: slope, length: 1000}", r"less than or equal to 100"),
])
def test_terrain_and_solver_sizes_are_bounded(value: str, message: str) -> None:
    """Each was accepted and sized the engine's work without limit."""
    code, _, stderr = invoke(["validate", str(CONFIGS / "quadruped_rough.yaml"), "--set", value])
    assert code == 2
    assert len(stderr.splitlines()) == 1 and re.search(message, stderr), stderr


@pytest.mark.parametrize(("config", "key"), [("pendulum.yaml", "iterations"),
                                           ("backhoe.yaml", "iterations"),
                                           ("biped2d.yaml", "solver_iterations")])
def test_pymunk_solver_iterations_are_bounded(config: str, key: str) -> None:
    """10^9 solver iterations per step were accepted: the run hung (found by probing every
    plant parameter at 1e12, 1e-12 and 10^9)."""
    code, _, stderr = invoke(["validate", str(CONFIGS / config), "--set",
                              f"plant.params.{key}=1000000000"])
    assert code == 2 and len(stderr.splitlines()) == 1, stderr
    assert re.search(rf"plant\.params\.{key}: .*less than or equal to 10000", stderr), stderr


def test_json_output_stays_json_when_bullet_warns() -> None:
    """A degenerate body (found by the probe) makes Bullet's URDF importer print warnings
    from C to stdout, which broke `hpct run --json` for scripts reading it."""
    import json

    root = Path(__file__).resolve().parent.parent
    res = subprocess.run([*console_script(), "run", "configs/quadruped.yaml", "--json",
                          "--set", "timing.duration=0.05", "--set", "disturbances=[]",
                          "--set", "plant.params.body.length=1e-12"],
                         capture_output=True, text=True, cwd=root, timeout=120)
    assert "b3Warning" in res.stderr, res.stderr[-500:]
    assert json.loads(res.stdout)["name"] == "quadruped"


def test_a_cart_starting_off_its_track_is_refused() -> None:
    """cart_x0: 1e12 was accepted and the run 'diverged' (found by the same probe)."""
    code, _, stderr = invoke(["validate", str(CONFIGS / "pendulum.yaml"), "--set",
                              "plant.params.cart_x0=1e12"])
    assert code == 2 and len(stderr.splitlines()) == 1, stderr
    assert re.search(r"plant\.params\.cart_x0: the cart starts off the track", stderr), stderr


@pytest.mark.parametrize("locus", ["levels.velocity.defaults.kp=1:2:100000000",
                                   "levels.velocity.defaults.kp=.nan:2:10",
                                   "levels.velocity.defaults.kp=1:inf:10"])
def test_root_locus_size_and_bounds(locus: str) -> None:
    """10^8 analyses ran (a hang); a NaN bound was analysed as a value."""
    code, _, stderr = invoke(["analyze", str(CONFIGS / "two_level.yaml"), "--locus", locus])
    assert code == 2
    check_report(stderr, "--locus", (1, 1), "", r"expected PATH=A:B:N \(A, B finite")


LOCATED_LINE = re.compile(r"^(.+?):(\d+):(\d+): \S")

COMMAND_LINE_MISTAKES = [
    (["list", "--plant", "x"], "--plant:1:1: No such option"),
    (["run"], "CONFIG:1:1: Missing argument"),
    (["run", "configs/pendulum.yaml", "extra"], r"\S+ run:1:1: Got unexpected extra"),
    (["run", "configs/pendulum.yaml", "--seed", "x"], "--seed:1:1: Invalid value"),
    (["run", "configs/pendulum.yaml", "--sett", "x"], "--sett:1:1: No such option.*--set"),
    (["sweep", "configs/two_level.yaml", "--grid"], "--grid:1:1: Option '--grid' requires"),
    (["analyze", "configs/two_level.yaml", "--locus"], "--locus:1:1: "),
    (["results"], "STORE:1:1: Missing argument"),
    (["nosuchcommand"], r"\S+:1:1: No such command"),
    (["compare", "nosuchtopic"], "TOPIC:1:1: unknown comparison"),
    (["list", "nosuchplant"], "PLANT:1:1: unknown plant"),
]


@pytest.mark.parametrize(("args", "where"), COMMAND_LINE_MISTAKES,
                         ids=[" ".join(a) for a, _ in COMMAND_LINE_MISTAKES])
def test_command_line_mistakes_are_one_located_line(args: list[str], where: str) -> None:
    """Click's usage errors were a boxed block of lines; now one located line, exit 2."""
    code, stdout, stderr = invoke(args)
    assert code == 2 and stdout == "", (stdout, stderr)
    assert stderr.count("\n") == 1 and LOCATED_LINE.match(stderr), stderr
    assert re.match(where, stderr), stderr


def test_usage_errors_of_the_installed_command_are_one_line() -> None:
    """The console script (not only the test runner's entry) prints one line, exit 2, and
    help and --version still exit 0."""
    root = Path(__file__).resolve().parent.parent
    bad = subprocess.run([*console_script(), "run", "--nope"], capture_output=True, text=True,
                         cwd=root, timeout=60)
    assert bad.returncode == 2 and bad.stdout == "", bad
    assert re.fullmatch(r"--nope:1:1: No such option: --nope \(see hpct run --help\)\n",
                        bad.stderr), bad.stderr
    for args in (["--help"], ["run", "--help"], ["--version"]):
        ok = subprocess.run([*console_script(), *args], capture_output=True, text=True,
                            cwd=root, timeout=60)
        assert ok.returncode == 0 and ok.stdout, (args, ok)


def test_a_closed_pipe_is_no_traceback() -> None:
    """`hpct validate --show ... | head -1` printed three chained tracebacks (rich's
    broken-pipe exit met a handler naming an exception the vendored click lacks)."""
    root = Path(__file__).resolve().parent.parent
    proc = subprocess.Popen([*console_script(), "validate", "--show", "configs/quadruped.yaml"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=root)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.readline()
    proc.stdout.close()  # as `head -1` does
    stderr = proc.stderr.read().decode()
    proc.wait(timeout=60)
    assert "Traceback" not in stderr, stderr
