"""Config mistakes: each exits 2 with ``FILE:LINE:COL: path.to.field: message``, no traceback.

Every case is a small edit of a valid config on a linear plant. The edit marks the token it
breaks with ``^`` (removed before the file is written); the reported line and column must be
that token's. Most cases run in-process through the typer app; a few run the real console
script in a subprocess, so a traceback could not hide in the test runner.
"""

from __future__ import annotations

import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hpct.cli import app
from tests.conftest import console_script

runner = CliRunner()

POINT_MASS = """\
name: two_level
seed: 0
plant:
  backend: linear
  model: point_mass
  params: {mass: 1.0}
timing: {physics_dt: 0.001, control_dt: 0.001, duration: 2.0}
levels:
  - name: position
    controllers:
      - {name: x, perceive: mass.x, kp: 1.0}
  - name: velocity
    linkage: identity
    defaults: {kp: 4.0}
    controllers:
      - {name: vx, perceive: mass.vx, actuator: mass.force}
references:
  x: {steps: [[1.0, 1.0]]}
expect:
  - {metric: status, eq: ok}
"""

TWO_LEG = """\
name: two_leg
plant: {backend: linear, model: two_leg}
timing: {duration: 1.0}
levels:
  - name: body
    controllers:
      - {name: height, perceive: body.height, kp: 2.0}
      - {name: pitch, perceive: body.pitch, kp: 2.0}
  - name: legs
    linkage: identity
    defaults: {kp: 5.0}
    controllers:
      - {each: "leg_*.rate", actuator: "{stem}.force"}
"""

DISTURB = "disturbances:\n  - {kind: impulse, target: mass, at: 1.0, value: 1.0}\n"

# one problem per line: FILE:LINE:COL: [path: ]message
LINE = re.compile(r"^(?P<file>[^\n]+?):(?P<line>\d+):(?P<col>\d+): (?P<rest>\S.*)$")


@dataclass(frozen=True)
class Case:
    id: str
    text: str  # the config, with ``^`` just before the offending token
    path: str  # field path ("" for problems of the file as a whole)
    message: str  # regex searched in the message
    args: tuple[str, ...] = ()
    lines: int = 1  # how many problems the edit causes
    at: tuple[int, int] | None = None  # position when the text carries no marker


def edit(base: str, old: str, new: str) -> str:
    assert base.count(old) == 1, f"{old!r} must occur once in the base config"
    return base.replace(old, new)


def pm(old: str, new: str) -> str:
    return edit(POINT_MASS, old, new)


def leg(old: str, new: str) -> str:
    return edit(TWO_LEG, old, new)


def pm_disturbed(old: str, new: str) -> str:
    return POINT_MASS + edit(DISTURB, old, new)


def body(field: str) -> str:
    return f"levels.position.controllers.x.{field}"


CASES = [
    # ---------------------------------------------------------------- schema
    Case("unknown_top_level_key", pm("seed: 0", "^sed: 0"), "sed",
         r"unknown key 'sed' \(did you mean 'seed'\?\)"),
    Case("unknown_controller_key", pm("kp: 1.0}", "^kpp: 1.0}"), body("kpp"),
         r"unknown key 'kpp' \(did you mean 'kp'\?\)"),
    Case("unknown_key_in_level_defaults",
         pm("defaults: {kp: 4.0}", "defaults: {^kd_filter: 4.0}"),
         "levels.velocity.defaults.kd_filter",
         r"unknown key 'kd_filter' \(did you mean 'd_filter'\?\)"),
    Case("negative_perception_filter", pm("kp: 1.0}", "kp: 1.0, ^p_filter: -0.01}"),
         body("p_filter"), r"greater than or equal to 0 \(got -0\.01\)"),
    Case("wrong_type", pm("kp: 1.0}", '^kp: "fast"}'), body("kp"),
         r"valid number.*\(got 'fast'\)"),
    Case("wrong_type_in_combination", pm("perceive: mass.x,", "perceive: {^mass.x: a},"),
         body("perceive.mass.x"), r"valid number.*\(got 'a'\)"),  # one line, not one per form
    Case("missing_required_field", pm("  backend: linear\n  model: point_mass\n",
                                      "  ^backend: linear\n"),
         "plant.model", r"required field is missing"),
    Case("bad_name", pm("name: two_level", "^name: two level"), "name",
         r"should match pattern"),
    Case("control_dt_not_multiple", pm("control_dt: 0.001", "^control_dt: 0.0025"),
         "timing.control_dt", r"whole multiple of physics_dt \(0\.001\); ratio is 2\.5"),
    Case("negative_duration", pm("duration: 2.0", "^duration: -1.0"), "timing.duration",
         r"greater than 0 \(got -1\.0\)"),
    Case("zero_duration", pm("duration: 2.0", "^duration: 0"), "timing.duration",
         r"greater than 0 \(got 0\)"),
    Case("non_monotone_step_times",
         pm("{steps: [[1.0, 1.0]]}", "{^steps: [[1.0, 1.0], [0.5, 2.0]]}"),
         "references.x.steps", r"times must not decrease: point 1 is at t = 0\.5"),
    Case("reference_of_no_known_form", pm("x: {steps:", "^x: {stepz:"), "references.x",
         r"a reference is a number or a mapping with one of: steps, waypoints, sine"),
    Case("reference_bad_for_capitalised_name",  # `X` is a key of the data, not a type tag
         edit(pm("{name: x,", "{name: X,"), "  x: {steps:", "  ^X: {stepz:"), "references.X",
         r"a reference is a number or a mapping"),
    Case("expectation_without_comparison", pm("{metric: status, eq: ok}", "^{metric: status}"),
         "expect.0", r"needs one of lt, le, gt, ge, eq, ne"),
    Case("unknown_linkage_word", pm("linkage: identity", "^linkage: identiti"),
         "levels.velocity.linkage", r"unknown linkage 'identiti' \(did you mean 'identity'\?\)"),
    # ---------------------------------------------------------------- plant
    Case("unknown_backend", pm("backend: linear", "^backend: linaer"), "plant.backend",
         r"unknown backend 'linaer' \(did you mean 'linear'\?\)"),
    Case("unknown_model", pm("model: point_mass", "^model: point_mas"), "plant.model",
         r"no model 'point_mas' \(did you mean 'point_mass'\?\)"),
    Case("unknown_plant_param", pm("{mass: 1.0}", "{^mas: 1.0}"), "plant.params.mas",
         r"has no parameter 'mas' \(did you mean 'mass'\?\)"),
    Case("bad_plant_param_value", pm("{mass: 1.0}", "{^mass: -1.0}"), "plant.params.mass",
         r"greater than 0"),
    # ---------------------------------------------------------------- controllers
    Case("perception_signal_missing", pm("perceive: mass.x,", "^perceive: mass.xx,"),
         body("perceive"), r"no signal 'mass\.xx' \(did you mean 'mass\.x'\?\)"),
    Case("unknown_signal_in_combination",
         pm("perceive: mass.x,", "perceive: {mass.x: 1.0, ^mass.y: 0.5},"),
         body("perceive.mass.y"), r"no signal 'mass\.y'"),
    Case("actuator_missing", pm("actuator: mass.force", "^actuator: mass.forc"),
         "levels.velocity.controllers.vx.actuator",
         r"no actuator 'mass\.forc' \(did you mean 'mass\.force'\?\)"),
    Case("bottom_controller_without_actuator",
         pm("- {name: vx, perceive: mass.vx, actuator: mass.force}",
            "- ^{name: vx, perceive: mass.vx}"),
         "levels.velocity.controllers.vx", r"'vx' drives no actuator"),
    Case("actuator_above_the_bottom", pm("kp: 1.0}", "kp: 1.0, ^actuator: mass.force}"),
         body("actuator"), r"only the bottom level drives actuators"),
    Case("controller_without_gain", pm("- {name: x, perceive: mass.x, kp: 1.0}",
                                       "- ^{name: x, perceive: mass.x}"),
         "levels.position.controllers.x", r"has no gain: set kp, ki or kd"),
    Case("duplicate_controller_names", pm("{name: vx,", "{^name: x,"),
         "levels.velocity.controllers.x.name", r"duplicate controller name 'x'"),
    Case("duplicate_level_names", pm("- name: velocity", "- ^name: position"),
         "levels.1.name", r"duplicate level name 'position'"),
    Case("each_glob_matches_nothing", leg('{each: "leg_*.rate"', '{^each: "arm_*.rate"'),
         "levels.legs.controllers.0.each", r"'arm_\*\.rate' matches no signal of linear:two_leg",
         lines=2),  # and, as a consequence, the identity linkage has 2 rows but 0 columns
    # ---------------------------------------------------------------- linkages
    Case("linkage_shape_mismatch", pm("linkage: identity", "linkage: ^[[1.0, 2.0]]"),
         "levels.velocity.linkage.matrix", r"matrix is 1x2 but must be 1x1"),
    Case("identity_with_unequal_counts",
         leg("    linkage: identity", "    ^linkage: identity").replace(
             "      - {name: pitch,",
             "      - {name: roll, perceive: body.pitch_rate, kp: 1.0}\n      - {name: pitch,"),
         "levels.legs.linkage", r"identity linkage needs equal counts; 'body' has 3 "
         r"controllers, 'legs' has 2"),
    Case("linkage_dict_unknown_upper", pm("linkage: identity", "linkage: {matrix: {^xx: {vx: 1}}}"),
         "levels.velocity.linkage.matrix.xx",
         r"'xx' is not a controller of level 'position' \(did you mean 'x'\?\)"),
    Case("linkage_dict_unknown_lower", pm("linkage: identity", "linkage: {matrix: {x: {^vxx: 1}}}"),
         "levels.velocity.linkage.matrix.x.vxx",
         r"'vxx' is not a controller of level 'velocity' \(did you mean 'vx'\?\)"),
    Case("missing_linkage_on_lower_level",
         pm("  - name: velocity\n    linkage: identity\n", "  - ^name: velocity\n"),
         "levels.velocity", r"needs a `linkage` from level 'position'"),
    Case("linkage_on_top_level", pm("  - name: position\n",
                                    "  - name: position\n    ^linkage: identity\n"),
         "levels.position.linkage", r"the top level has no level above it"),
    Case("unknown_linkage_pattern", pm("linkage: identity", "linkage: {^pattern: leged}"),
         "levels.velocity.linkage.pattern",
         r"unknown linkage pattern 'leged' \(did you mean 'legged'\?\)"),
    Case("drives_target_not_in_level_below",
         leg("kp: 2.0}\n      - {name: pitch", "kp: 2.0, drives: [{^target: leg_z.kp}]}\n"
             "      - {name: pitch"),
         "levels.body.controllers.height.drives.0.target",
         r"'leg_z' is not a controller of the level below \('legs'\)"),
    Case("drives_unknown_parameter",
         leg("kp: 2.0}\n      - {name: pitch", "kp: 2.0, drives: [{^target: leg_x.gain}]}\n"
             "      - {name: pitch"),
         "levels.body.controllers.height.drives.0.target",
         r"PARAM one of bias, bias_rate, kp, ki, kd, reference"),
    # ---------------------------------------------------------------- references, claims
    Case("reference_for_unknown_controller", pm("  x: {steps", "  ^xx: {steps"),
         "references.xx", r"no controller named 'xx' \(did you mean 'x'\?\)"),
    Case("expectation_unknown_controller_key",
         pm("{metric: status, eq: ok}", "{^metric: controllers.x.unknown, lt: 1}"),
         "expect.0.metric", r"controllers have no metric 'unknown'; keys: rms_error"),
    Case("expectation_unknown_controller",
         pm("{metric: status, eq: ok}", "{^metric: controllers.xx.rms_error, lt: 1}"),
         "expect.0.metric", r"no controller named 'xx' \(did you mean 'x'\?\)"),
    Case("expectation_unknown_plant_metric",
         pm("{metric: status, eq: ok}", "{^metric: plant.unknown, lt: 1}"),
         "expect.0.metric", r"plant reports no metric 'unknown'; plant metrics: max_abs_x"),
    Case("expectation_unknown_head", pm("{metric: status, eq: ok}", "{^metric: stauts, eq: ok}"),
         "expect.0.metric", r"unknown metric 'stauts' \(did you mean 'status'\?\)"),
    Case("window_on_a_metric_measured_while_stepping",
         pm("{metric: status, eq: ok}", "{metric: plant.max_abs_x, lt: 1, ^window: [1.0, null]}"),
         "expect.0.window", r"plant.max_abs_x is measured while stepping, over the whole run; "
         r"`window` applies to controllers.\* and the plant's task metrics \(none\)"),
    Case("expectation_window_reversed",
         pm("{metric: status, eq: ok}",
            "{metric: controllers.x.rms_error, lt: 1, ^window: [2.0, 1.0]}"),
         "expect.0.window", r"a window needs t0 < t1, got \[2.0, 1.0\]"),
    Case("plant_window_negative", POINT_MASS + "metrics: {^plant_window: [-1.0, null]}\n",
         "metrics.plant_window", r"a window starts at t0 >= 0, got -1.0"),
    Case("plant_window_misspelt", POINT_MASS + "metrics: {^window: [1.0, null]}\n",
         "metrics.window", r"unknown key 'window'"),
    # ---------------------------------------------------------------- disturbances
    Case("disturbance_kind_plant_lacks", pm_disturbed("kind: impulse", "^kind: remove_leg"),
         "disturbances.0.kind", r"no disturbance 'remove_leg'; kinds: impulse"),
    Case("disturbance_target_plant_lacks", pm_disturbed("target: mass", "^target: body"),
         "disturbances.0.target", r"impulse has no target 'body'; targets: mass"),
    Case("disturbance_value_wrong_size", pm_disturbed("value: 1.0", "^value: [1.0, 2.0]"),
         "disturbances.0.value", r"takes 1 value\(s\), got 2"),
    Case("disturbance_after_the_end", pm_disturbed("at: 1.0", "^at: 5.0"),
         "disturbances.0.at", r"time 5\.0 is after the end of the run \(2\.0 s\)"),
    # ---------------------------------------------------------------- YAML itself
    Case("unsafe_yaml_tag", pm("seed: 0", 'seed: ^!!python/object/apply:os.system ["echo hi"]'),
         "seed", r"YAML: tag not allowed: !!python/object/apply:os\.system"),
    Case("unknown_yaml_tag", pm("seed: 0", "seed: ^!secret 0"), "seed",
         r"YAML: tag not allowed: !secret"),
    Case("yaml_syntax_error", pm("[[1.0, 1.0]]}", "[[1.0, 1.0]^}"), "",
         r"YAML: expected ',' or '\]', but got '\}'"),
    Case("duplicate_yaml_key", pm("seed: 0\n", "seed: 0\n^seed: 1\n"), "seed",
         r"YAML: duplicate key 'seed'"),
    Case("duplicate_key_in_flow_mapping", pm("kp: 1.0}", "kp: 1.0, ^kp: 2.0}"),
         "levels.0.controllers.0.kp", r"YAML: duplicate key 'kp'"),
    Case("recursive_alias", pm("seed: 0", "seed: 0\ndescription: ^&a [*a]"), "description.0",
         r"YAML: an alias refers to a node that contains it"),
    Case("empty_file", "", "", r"^the file is empty$", at=(1, 1)),
    Case("comments_only", "# nothing here\n", "", r"^the file is empty$", at=(1, 1)),
    Case("top_level_not_a_mapping", "^- name: two_level\n", "", r"top level must be a mapping"),
]


def _place(text: str) -> tuple[str, tuple[int, int] | None]:
    """Remove the ``^`` marker; return the text and the marker's (line, column), 1-based."""
    if text.count("^") == 0:
        return text, None
    assert text.count("^") == 1, "one marker per case"
    index = text.index("^")
    line = text.count("\n", 0, index) + 1
    col = index - (text.rfind("\n", 0, index) + 1) + 1
    return text.replace("^", ""), (line, col)


def check_report(stderr: str, file: str, at: tuple[int, int], path: str, message: str,
                 lines: int | None = 1) -> None:
    """Every line is FILE:LINE:COL: ...; the expected one is there with the right place,
    path and message; no traceback."""
    assert "Traceback" not in stderr
    problems = [ln for ln in stderr.splitlines() if ln.strip()]
    assert problems, "no problem reported"
    for ln in problems:
        assert LINE.match(ln), f"not FILE:LINE:COL: ... -> {ln!r}"
    prefix = f"{file}:{at[0]}:{at[1]}: " + (f"{path}: " if path else "")
    hits = [ln[len(prefix):] for ln in problems if ln.startswith(prefix)]
    assert hits, f"expected a line starting {prefix!r}, got:\n{stderr}"
    assert any(re.search(message, h) for h in hits), f"{message!r} not in {hits}"
    if lines is not None:
        assert len(problems) == lines, stderr


def invoke(args: list[str]) -> tuple[int, str, str]:
    result = runner.invoke(app, args)
    # a clean exit is SystemExit; anything else escaped the CLI's error handling
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        result.exception)
    return result.exit_code, result.stdout, result.stderr


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_mistake_is_reported_at_its_token(case: Case, tmp_path: Path) -> None:
    text, at = _place(case.text)
    at = at or case.at
    assert at is not None
    file = tmp_path / "exp.yaml"
    file.write_text(text)
    code, stdout, stderr = invoke(["validate", str(file), *case.args])
    assert code == 2, stderr
    assert "ok" not in stdout
    check_report(stderr, str(file), at, case.path, case.message, case.lines)


def test_distinct_kinds_are_many() -> None:
    assert len({c.id for c in CASES}) == len(CASES) >= 25


def test_valid_bases_pass(tmp_path: Path) -> None:
    """The unedited configs are valid: each failure above is the edit's doing."""
    for i, text in enumerate((POINT_MASS, TWO_LEG, POINT_MASS + DISTURB)):
        file = tmp_path / f"ok{i}.yaml"
        file.write_text(text)
        code, _, stderr = invoke(["validate", str(file)])
        assert code == 0, stderr


def test_unsafe_tag_is_not_executed(tmp_path: Path) -> None:
    flag = tmp_path / "pwned"
    text = POINT_MASS.replace("seed: 0", f'seed: !!python/object/apply:os.system ["touch {flag}"]')
    (tmp_path / "exp.yaml").write_text(text)
    code, _, _ = invoke(["validate", str(tmp_path / "exp.yaml")])
    assert code == 2 and not flag.exists()


def test_file_not_found(tmp_path: Path) -> None:
    missing = tmp_path / "nothere.yaml"
    code, _, stderr = invoke(["validate", str(missing)])
    assert code == 2
    check_report(stderr, str(missing), (1, 1), "", r"cannot read: No such file or directory")


# ---------------------------------------------------------------------------- --set


SET_CASES = [
    ("set_path_that_does_not_exist", ["levels.position.controllers.y.kp=2"], 1,
     "levels.position.controllers.y.kp", r"no item named 'y' \(names: x\)"),
    ("set_missing_key_second_argument", ["seed=1", "plant.nothere.x=2"], 2,
     "plant.nothere.x", r"no key 'nothere' under plant"),
    ("set_without_equals", ["levels.position"], 1, "levels.position", r"expected PATH=VALUE"),
    ("set_value_not_yaml", ["seed=[1"], 1, "seed", r"value '\[1' is not valid YAML: expected"),
    ("set_value_invalid", ["seed=-1"], 1, "seed",
     r"greater than or equal to 0 \(got -1\) \(from --set seed=-1\)"),
    ("set_unknown_key", ["plant.paramz=1"], 1, "plant.paramz",
     r"unknown key 'paramz' \(did you mean 'params'\?\)"),
]


@pytest.mark.parametrize(("sets", "index", "path", "message"),
                         [c[1:] for c in SET_CASES], ids=[c[0] for c in SET_CASES])
def test_set_mistake_names_the_argument(sets: list[str], index: int, path: str, message: str,
                                        tmp_path: Path) -> None:
    """A --set problem is placed at ``--set:N:1`` (N: which --set) with the path it named."""
    file = tmp_path / "exp.yaml"
    file.write_text(POINT_MASS)
    args = ["validate", str(file)]
    for s in sets:
        args += ["--set", s]
    code, _, stderr = invoke(args)
    assert code == 2
    check_report(stderr, "--set", (index, 1), path, message)


# ---------------------------------------------------------------------------- several at once


def test_several_schema_mistakes_all_reported(tmp_path: Path) -> None:
    text = (POINT_MASS.replace("seed: 0", "^sed: 0")
            .replace("kp: 1.0}", "^kpp: 1.0}")
            .replace("duration: 2.0", "^duration: -2.0")
            .replace("{metric: status, eq: ok}", "^{metric: status}"))
    expected = [("sed", "did you mean 'seed'"), ("timing.duration", "greater than 0"),
                ("levels.position.controllers.x.kpp", "did you mean 'kp'"),
                ("expect.0", "needs one of")]  # in file order
    _check_several(text, expected, tmp_path)


def test_several_plant_mistakes_all_reported(tmp_path: Path) -> None:
    text = (POINT_MASS.replace("perceive: mass.x,", "^perceive: mass.xx,")
            .replace("actuator: mass.force", "^actuator: mass.forc")
            .replace("  x: {steps", "  x: {steps: [[1.0, 1.0]]}\n  ^y: {steps")
            .replace("metric: status, eq: ok", "^metric: plant.nothing, lt: 1"))
    expected = [("levels.position.controllers.x.perceive", "no signal 'mass.xx'"),
                ("levels.velocity.controllers.vx.actuator", "no actuator 'mass.forc'"),
                ("references.y", "no controller named 'y'"),
                ("expect.0.metric", "no metric 'nothing'")]  # in file order
    _check_several(text, expected, tmp_path)


def _check_several(marked: str, expected: list[tuple[str, str]], tmp_path: Path) -> None:
    marks: list[tuple[int, int]] = []
    while "^" in marked:
        index = marked.index("^")
        marks.append((marked.count("\n", 0, index) + 1,
                      index - (marked.rfind("\n", 0, index) + 1) + 1))
        marked = marked[:index] + marked[index + 1:]
    file = tmp_path / "exp.yaml"
    file.write_text(marked)
    code, _, stderr = invoke(["validate", str(file)])
    assert code == 2
    lines = stderr.splitlines()
    assert len(lines) == len(expected), stderr
    for at, (path, message) in zip(marks, expected, strict=True):
        check_report(f"{_line_for(lines, path)}\n", str(file), at, path, re.escape(message))


def _line_for(lines: list[str], path: str) -> str:
    found = [ln for ln in lines if f": {path}: " in ln]
    assert len(found) == 1, (path, lines)
    return found[0]


# ---------------------------------------------------------------------------- real processes


PROCESS_CASES = [c for c in CASES if c.id in {
    "unsafe_yaml_tag", "recursive_alias", "yaml_syntax_error", "perception_signal_missing",
    "unknown_controller_key"}]


@pytest.mark.parametrize("command", ["validate", "run"])
@pytest.mark.parametrize("case", PROCESS_CASES, ids=[c.id for c in PROCESS_CASES])
def test_real_process_prints_no_traceback(case: Case, command: str, tmp_path: Path) -> None:
    """The console script (validate and run) in its own process: exit 2, located line."""
    text, at = _place(case.text)
    assert at is not None
    file = tmp_path / "exp.yaml"
    file.write_text(text)
    proc = subprocess.run([*console_script(), command, str(file)], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stdout
    check_report(proc.stderr, str(file), at, case.path, case.message, case.lines)


def test_python_c_entry_point_missing_file(tmp_path: Path) -> None:
    missing = tmp_path / "nothere.yaml"
    proc = subprocess.run([sys.executable, "-c", "from hpct.cli import app; app()",
                           "validate", str(missing), "--set", "seed=1"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    check_report(proc.stderr, str(missing), (1, 1), "", r"cannot read")
