"""Configs that extend configs (issue 25, part 4): how a file merges over its base, where
every problem is reported (the file and line that wrote the value), the resolved config
printed by `hpct config` and `hpct validate --show`, and the same metrics from an extended
config as from the flat config it replaces (short real runs).
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

import hpct
from hpct.cli import app
from hpct.config import extends
from hpct.config.errors import ConfigError
from hpct.config.loader import load_config, read_document, resolved_yaml
from tests.conftest import CONFIGS
from tests.test_config_errors import _place, check_report

runner = CliRunner()

BASE = """\
name: base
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
disturbances:
  - {kind: impulse, target: mass, at: 1.5, value: 0.5}
expect:
  - {metric: status, eq: ok}
"""
FLAT = yaml.safe_load(BASE)


def write(tmp_path: Path, files: dict[str, str]) -> dict[str, tuple[int, int] | None]:
    """Write each file (``^`` marks a token, removed); returns each file's marker."""
    marks = {}
    for name, text in files.items():
        text, marks[name] = _place(text)
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    return marks


def merged(tmp_path: Path, child: str, base: str = BASE) -> Any:
    write(tmp_path, {"base.yaml": base, "child.yaml": child})
    return read_document(tmp_path / "child.yaml").data


def flat(**edits: Any) -> Any:
    out = copy.deepcopy(FLAT)
    for key, value in edits.items():
        out[key] = value
    return out


# ----------------------------------------------------------------- how a file merges


def test_mappings_merge_key_by_key_and_named_items_by_name(tmp_path: Path) -> None:
    data = merged(tmp_path, "extends: base.yaml\nname: child\ntiming: {duration: 3.0}\n"
                            "levels: [{name: position, controllers: [{name: x, kp: 3.0}]}]\n")
    want = flat(name="child")
    want["timing"]["duration"] = 3.0
    want["levels"][0]["controllers"][0]["kp"] = 3.0  # and nothing else of levels
    assert data == want
    assert list(data) == list(want)  # the base's key order, extends gone


def test_other_lists_are_replaced_and_an_empty_one_clears(tmp_path: Path) -> None:
    data = merged(tmp_path, "extends: base.yaml\nreferences: {x: {steps: [[0.5, 2.0]]}}\n"
                            "disturbances: []\nexpect: [{metric: passed, eq: true}]\n")
    assert data == flat(references={"x": {"steps": [[0.5, 2.0]]}}, disturbances=[],
                        expect=[{"metric": "passed", "eq": True}])


def test_a_new_name_follows_the_item_before_it(tmp_path: Path) -> None:
    data = merged(tmp_path, """\
extends: base.yaml
levels:
  - name: position
    controllers:
      - {name: first, perceive: mass.x}
      - {name: x, kp: 2.0}
      - {name: after_x, perceive: mass.x}
  - {name: middle, controllers: [{name: m, perceive: mass.x}]}
""")
    assert [lv["name"] for lv in data["levels"]] == ["position", "middle", "velocity"]
    assert [c["name"] for c in data["levels"][0]["controllers"]] == ["x", "after_x", "first"]


def test_remove_deletes_inherited_keys_and_items(tmp_path: Path) -> None:
    data = merged(tmp_path, "extends: base.yaml\nremove: [disturbances, "
                            "levels.position.controllers.x, plant.params.mass]\n"
                            "levels: [{name: position, controllers: [{name: x2, perceive: "
                            "mass.x}]}]\n")
    want = flat()
    del want["disturbances"], want["plant"]["params"]["mass"]
    want["levels"][0]["controllers"] = [{"name": "x2", "perceive": "mass.x"}]
    assert data == want


def test_a_chain_of_bases_and_overrides_on_top(tmp_path: Path) -> None:
    write(tmp_path, {"base.yaml": BASE,
                     "mid/mid.yaml": "extends: ../base.yaml\ntiming: {duration: 5.0}\n",
                     "child.yaml": "extends: mid/mid.yaml\nname: child\n"})
    data = read_document(tmp_path / "child.yaml", ["timing.duration=4"]).data
    want = flat(name="child")
    want["timing"]["duration"] = 4
    assert data == want


def test_packaged_names_and_a_local_file_first(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    shipped = load_config(CONFIGS / "two_level.yaml")[0].model_dump()
    for target in ("two_level", "hpct:two_level", "two_level.yaml"):
        write(tmp_path, {"child.yaml": f"extends: {target}\n"})
        assert load_config(tmp_path / "child.yaml")[0].model_dump() == shipped, target
    write(tmp_path, {"two_level.yaml": BASE, "child.yaml": "extends: two_level.yaml\n"})
    assert read_document(tmp_path / "child.yaml").data == FLAT  # next to the file: it wins
    write(tmp_path, {"child.yaml": "extends: hpct:two_level\n"})
    assert read_document(tmp_path / "child.yaml").data["name"] == "two_level"


# ----------------------------------------------------------------- one located line, exit 2

CHILD = "extends: base.yaml\nname: child\n"
CASES = [
    # (id, files, file that has the marker, path, message); child.yaml is validated
    ("key_wrong_only_in_the_base", {"base.yaml": BASE.replace("kp: 1.0}", "^kpp: 1.0}"),
                                    "child.yaml": CHILD},
     "base.yaml", "levels.position.controllers.x.kpp",
     r"unknown key 'kpp' \(did you mean 'kp'\?\) \(inherited by .*child\.yaml\)$"),
    ("value_wrong_where_the_child_overrides_it",
     {"base.yaml": BASE, "child.yaml": CHILD + "levels:\n  - name: position\n    "
                                               "controllers: [{name: x, ^kp: fast}]\n"},
     "child.yaml", "levels.position.controllers.x.kp", r"valid number.*\(got 'fast'\)$"),
    ("inherited_value_made_wrong_by_the_child",  # the base's push is after the child's end
     {"base.yaml": BASE.replace("at: 1.5", "^at: 1.5"),
      "child.yaml": CHILD + "timing: {duration: 1.0}\n"},
     "base.yaml", "disturbances.0.at", r"after the end of the run .*\(inherited by "),
    ("non_finite_in_the_base", {"base.yaml": BASE.replace("{mass: 1.0}", "{^mass: .nan}"),
                                "child.yaml": CHILD},
     "base.yaml", "plant.params.mass", r"finite number"),
    ("yaml_error_in_the_base", {"base.yaml": BASE.replace("  x: {steps:", "  x: 1\n  ^x: {steps:"),
                                "child.yaml": CHILD},
     "base.yaml", "references.x", r"YAML: duplicate key 'x' \(inherited by .*child\.yaml\)$"),
    ("base_not_a_mapping", {"base.yaml": "^- a\n", "child.yaml": CHILD},
     "base.yaml", "", r"top level must be a mapping \(inherited by"),
    ("chain_names_every_child",
     {"base.yaml": BASE.replace("kp: 1.0}", "^kpp: 1.0}"),
      "mid.yaml": "extends: base.yaml\n", "child.yaml": "extends: mid.yaml\n"},
     "base.yaml", "levels.position.controllers.x.kpp",
     r"\(inherited by .*mid\.yaml <- .*child\.yaml\)$"),
    ("cycle", {"child.yaml": "extends: b.yaml\n", "b.yaml": "extends: ^child.yaml\n"},
     "b.yaml", "extends", r"extends cycle: .*child\.yaml -> .*b\.yaml -> .*child\.yaml"),
    ("extends_itself", {"child.yaml": "extends: ^child.yaml\n"},
     "child.yaml", "extends", r"this file extends itself"),
    ("missing_name", {"child.yaml": "extends: ^two_levl\n"}, "child.yaml", "extends",
     r"no packaged config of that name \(did you mean 'two_level'\?\)"),
    ("missing_path", {"child.yaml": "extends: ^sub/none.yaml\n"}, "child.yaml", "extends",
     r"no file 'sub/none\.yaml' next to this one"),
    ("extends_a_list", {"child.yaml": "extends: ^[base.yaml]\n"}, "child.yaml", "extends",
     r"a config's name or a path .* got \['base\.yaml'\]"),
    ("extends_a_number", {"child.yaml": "extends: ^3\n"}, "child.yaml", "extends",
     r"a config's name or a path .* got 3"),
    ("extends_nested", {"base.yaml": BASE, "child.yaml": CHILD + "timing: {^extends: x}\n"},
     "child.yaml", "timing.extends", r"unknown key 'extends'"),
    ("remove_without_extends", {"child.yaml": BASE + "^remove: [seed]\n"}, "child.yaml",
     "remove", r"only with extends"),
    ("remove_of_nothing", {"base.yaml": BASE, "child.yaml": CHILD + "remove: [^seed]\n"},
     "child.yaml", "remove.0", r"no key 'seed' under the top level .*in the base"),
    ("remove_of_no_item", {"base.yaml": BASE,
                           "child.yaml": CHILD + "remove: [^levels.position.controllers.y]\n"},
     "child.yaml", "remove.0", r"no item named 'y' \(names: x\) in the base"),
    ("remove_not_a_list", {"base.yaml": BASE, "child.yaml": CHILD + "remove: ^seed\n"},
     "child.yaml", "remove", r"a list of dotted paths"),
]


@pytest.mark.parametrize("files,where,path,message", [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_each_problem_is_one_line_at_the_file_that_wrote_it(
        files: dict[str, str], where: str, path: str, message: str, tmp_path: Path) -> None:
    marks = write(tmp_path, files)
    at = marks[where]
    assert at is not None
    result = runner.invoke(app, ["validate", str(tmp_path / "child.yaml")])
    assert result.exit_code == 2, result.output
    check_report(result.stderr, str(tmp_path / where), at, path, message)


def test_set_on_an_extended_config_is_placed_at_its_argument(tmp_path: Path) -> None:
    write(tmp_path, {"base.yaml": BASE, "child.yaml": CHILD})
    result = runner.invoke(app, ["validate", str(tmp_path / "child.yaml"), "--set",
                                 "seed=1", "--set", "levels.position.controllers.x.kp=fast"])
    assert result.exit_code == 2
    check_report(result.stderr, "--set", (2, 1), "levels.position.controllers.x.kp",
                 r"valid number.*\(from --set levels.position.controllers.x.kp=fast\)$")


def test_more_bases_than_the_limit(tmp_path: Path) -> None:
    n = extends.MAX_EXTENDS
    write(tmp_path, {"base.yaml": BASE, **{f"c{i}.yaml": f"extends: c{i + 1}.yaml\n"
                                           for i in range(n)},
                     f"c{n}.yaml": "extends: base.yaml\n", "child.yaml": "extends: c1.yaml\n"})
    assert read_document(tmp_path / "c1.yaml").data == FLAT  # 16 bases: c2 .. c16, base
    result = runner.invoke(app, ["validate", str(tmp_path / "child.yaml")])
    assert result.exit_code == 2
    check_report(result.stderr, str(tmp_path / f"c{n}.yaml"), (1, 10), "extends",
                 rf"more than {n} bases in a chain \(inherited by .*c{n - 1}\.yaml <- ")


def test_the_size_limit_holds_on_the_merged_document(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    write(tmp_path, {"base.yaml": BASE, "child.yaml": CHILD})
    size = len(read_document(tmp_path / "child.yaml").marks)
    monkeypatch.setattr(extends, "MAX_NODES", size - 1)  # each file alone is far below
    with pytest.raises(ConfigError) as exc:
        read_document(tmp_path / "child.yaml")
    assert str(exc.value) == (f"{tmp_path / 'child.yaml'}:1:10: extends: the merged config "
                              f"has more than {size - 1} values")


# ----------------------------------------------------------------- the resolved config


def test_hpct_config_prints_the_merged_config(tmp_path: Path) -> None:
    write(tmp_path, {"base.yaml": BASE, "child.yaml": CHILD})
    result = runner.invoke(app, ["config", str(tmp_path / "child.yaml"), "--set", "seed=3"])
    assert result.exit_code == 0, result.output
    assert yaml.safe_load(result.stdout) == {**flat(name="child"), "seed": 3}
    bad = runner.invoke(app, ["config", str(tmp_path / "child.yaml"), "--set", "seed=-1"])
    assert bad.exit_code == 2 and bad.stdout == ""
    assert bad.stderr.startswith("--set:1:1: seed: ")


def test_validate_show_prints_it_after_validating(tmp_path: Path) -> None:
    write(tmp_path, {"base.yaml": BASE, "child.yaml": CHILD})
    result = runner.invoke(app, ["validate", "--show", str(tmp_path / "child.yaml")])
    assert result.exit_code == 0, result.output
    assert resolved_yaml(tmp_path / "child.yaml") in result.stdout


@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.yaml")), ids=lambda p: p.stem)
def test_the_resolved_config_is_the_config(path: Path) -> None:
    """What `hpct config` prints validates to the same model (every shipped config)."""
    model = load_config(path)[0]
    text = resolved_yaml(path)
    assert "extends" not in yaml.safe_load(text)
    assert load_config(path, text=text)[0] == model


# ----------------------------------------------------------------- same metrics

WALL = {"wall_time", "steps_per_s", "realtime_factor"}


def metrics(path: Path | str, sets: list[str]) -> dict[str, Any]:
    result = hpct.load(path, overrides=sets).run()
    return {k: v for k, v in result.metrics.items() if k not in WALL}


def test_an_extended_config_runs_as_the_flat_one(tmp_path: Path) -> None:
    child = CHILD + ("timing: {duration: 3.0}\n"
                     "levels: [{name: velocity, defaults: {kp: 6.0}}]\n")
    write(tmp_path, {"base.yaml": BASE, "child.yaml": child})
    by_hand = BASE.replace("name: base", "name: child").replace("duration: 2.0",
                                                               "duration: 3.0")
    write(tmp_path, {"flat.yaml": by_hand.replace("defaults: {kp: 4.0}", "defaults: {kp: 6.0}")})
    assert metrics(tmp_path / "child.yaml", []) == metrics(tmp_path / "flat.yaml", [])


@pytest.mark.parametrize("config,base,sets", [
    ("pendulum_tilt", "pendulum", ["plant.params.initial_angle_deg=10.0", "disturbances=[]",
                                   "references.bob_x=0.0"]),
    ("backhoe4_k_half", "backhoe4", [
        "plant.params.initial_deg=[44.627, -104.069, -52.034, 51.476]",
        "levels.bucket.controllers.equalise23.perceive={a3: 1.0, a2: -0.5}"]),
])
def test_a_shipped_variant_runs_as_its_base_with_its_changes(config: str, base: str,
                                                             sets: list[str]) -> None:
    """Real physics, 1 s: the variant's file and its base with the variant's changes as
    --set (the flat config it replaces) give the same numbers."""
    short = ["timing.duration=1.0", "expect=[]"]
    mine = metrics(CONFIGS / f"{config}.yaml", short)
    theirs = metrics(CONFIGS / f"{base}.yaml", [*sets, *short, f"name={config}"])
    assert mine == theirs
    assert mine["steps"] == 1000 and mine["status"] == "ok"
