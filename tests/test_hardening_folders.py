"""Hostile run folders (issue 29, items 1, 4, 14 and the plot options of 16): ``hpct report``
and ``hpct plot`` read only the files hpct writes there, by fixed names, inside the folder,
under size limits; a tampered or truncated folder is one located line (exit 2), never a
traceback, and never a file from elsewhere in the page.
"""

from __future__ import annotations

import base64
import io
import json
import os
import re
import shutil
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from hpct.cli import app
from tests.conftest import CONFIGS

runner = CliRunner()
LOCATED = re.compile(r"^\S.*:\d+:\d+: \S")
SHORT = ["--set", "timing.duration=0.3"]


def invoke(args: list[str]) -> tuple[int, str, str]:
    result = runner.invoke(app, args)
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        result.exception)
    return result.exit_code, result.stdout, result.stderr


def refused(args: list[str], where: str = "", message: str = "") -> str:
    """The command exits 2 with one located line starting ``where`` and matching
    ``message``; returns that line."""
    code, _, err = invoke(args)
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == 2 and len(lines) == 1 and LOCATED.match(lines[0]), (code, err)
    assert "Traceback" not in err
    assert lines[0].startswith(where), (where, lines[0])
    assert re.search(message, lines[0]), (message, lines[0])
    return lines[0]


@pytest.fixture(scope="module")
def made(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A --report folder and an --out folder of one short run, made once."""
    base = tmp_path_factory.mktemp("folders")
    report, out = base / "report", base / "out"
    for flag, where in (("--report", report), ("--out", out)):
        extra = ["--no-report-video"] if flag == "--report" else []
        code, _, err = invoke(["run", str(CONFIGS / "two_level.yaml"), *SHORT, flag,
                               str(where), "--json", *extra])
        assert code in (0, 1), err
    return {"report": report, "out": out}


def copy(made: dict[str, Path], kind: str, tmp_path: Path) -> Path:
    target = tmp_path / kind
    shutil.copytree(made[kind], target, symlinks=True)
    return target


# ----------------------------------------------------------------------------- item 1


SECRET = b"SECRET-NOT-IN-THE-FOLDER-" * 8


def _secret(tmp_path: Path) -> Path:
    path = tmp_path / "elsewhere" / "private.mp4"
    path.parent.mkdir()
    path.write_bytes(SECRET)
    return path


def _video_named_in_run_json(d: Path, secret: Path) -> None:
    info = json.loads((d / "run.json").read_text())
    (d / "run.json").write_text(json.dumps({**info, "video": str(secret)}))


def _video_is_a_link(d: Path, secret: Path) -> None:
    (d / "video.mp4").symlink_to(secret)


def _gif_is_a_link(d: Path, secret: Path) -> None:
    (d / "video.gif").symlink_to(secret)


def _metrics_is_a_link(d: Path, secret: Path) -> None:
    secret.write_text(json.dumps({"name": "two_level", "status": "SECRET"}))
    (d / "metrics.json").unlink()
    (d / "metrics.json").symlink_to(secret)


def _run_json_is_a_link(d: Path, secret: Path) -> None:
    secret.write_text((d / "run.json").read_text().replace("two_level", "SECRET"))
    (d / "run.json").unlink()
    (d / "run.json").symlink_to(secret)


def _trace_is_a_link(d: Path, secret: Path) -> None:
    shutil.copy(d / "trace.npz", secret)
    (d / "trace.npz").unlink()
    (d / "trace.npz").symlink_to(secret)


def _config_names_a_robot_file(d: Path, secret: Path) -> None:
    info = json.loads((d / "run.json").read_text())
    info["config_text"] = (CONFIGS / "a1.yaml").read_text().replace(
        "urdf: a1", f"urdf: {secret}")
    (d / "run.json").write_text(json.dumps(info))


def _config_extends_a_file(d: Path, secret: Path) -> None:
    secret.write_text("name: SECRET\n")  # a config a sender points the run's config at
    info = json.loads((d / "run.json").read_text())
    info["config_text"] = f"extends: {secret}\n" + info["config_text"]
    (d / "run.json").write_text(json.dumps(info))


LEAKS: dict[str, Callable[[Path, Path], None]] = {
    "video_named_in_run_json": _video_named_in_run_json,
    "video_is_a_link": _video_is_a_link,
    "gif_is_a_link": _gif_is_a_link,
    "metrics_is_a_link": _metrics_is_a_link,
    "run_json_is_a_link": _run_json_is_a_link,
    "trace_is_a_link": _trace_is_a_link,
    "config_names_a_robot_file": _config_names_a_robot_file,
    "config_extends_a_file": _config_extends_a_file,
}


@pytest.mark.parametrize("command", ["report", "plot"])
@pytest.mark.parametrize("leak", list(LEAKS))
def test_report_and_plot_read_only_the_folders_own_files(
        made: dict[str, Path], tmp_path: Path, leak: str, command: str) -> None:
    d = copy(made, "report", tmp_path)
    secret = _secret(tmp_path)
    LEAKS[leak](d, secret)
    before = secret.stat().st_atime_ns, secret.read_bytes()
    code, out, err = invoke([command, str(d)])
    assert "Traceback" not in err and code in (0, 2), (code, err)
    if code == 2:
        assert LOCATED.match(err.strip()) and len(err.strip().splitlines()) == 1, err
    page = (d / "report.html").read_text() if (d / "report.html").exists() else ""
    for text in (page, out, err):
        assert "SECRET" not in text and base64.b64encode(SECRET).decode()[:40] not in text
    assert secret.read_bytes() == before[1]
    if leak == "config_names_a_robot_file":  # refused before the file is opened (it was
        # read, and refused as a URDF, once the robot moved to plant.params.body.urdf)
        assert code == 2 and "the robot file" in err and "outside the folder" in err, err
    if leak == "config_extends_a_file":  # the base was read (and its name shown)
        assert code == 2 and "is not a packaged config" in err, err


def test_a_run_of_a_config_extending_a_packaged_one_is_remade(tmp_path: Path) -> None:
    """Bases that come with hpct are found by name: remaking such a run's page reads no
    file the folder names."""
    d = tmp_path / "r"
    code, _, err = invoke(["run", str(CONFIGS / "hexapod_walk_rough.yaml"), "--set",
                           "timing.duration=0.1", "--report", str(d), "--no-report-video",
                           "-q"])
    assert code == 1, err  # a 0.1 s walk fails its claims
    assert "extends:" in json.loads((d / "run.json").read_text())["config_text"]
    code, _, err = invoke(["report", str(d)])
    assert code == 0, err


# ----------------------------------------------------------------------------- item 4


def _npz(members: dict[str, bytes], compression: int = zipfile.ZIP_STORED) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression) as z:
        for name, data in members.items():
            z.writestr(name, data)
    return buf.getvalue()


def _npy(array: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.save(buf, array, allow_pickle=True)
    return buf.getvalue()


def _header_only(shape: tuple[int, ...]) -> bytes:
    """An .npy header declaring ``shape`` float64 values, followed by 16 bytes."""
    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        buf, {"descr": "<f8", "fortran_order": False, "shape": shape})
    return buf.getvalue() + b"\0" * 16


NAMES = _npy(np.array(["t", "x.perception", "x.reference"]))


def _bomb(d: Path) -> None:  # 60 MB of zeros deflated to ~60 kB
    (d / "trace.npz").write_bytes(_npz(
        {"names.npy": NAMES, "data.npy": _npy(np.zeros((2_500_000, 3)))},
        zipfile.ZIP_DEFLATED))


def _declares_3_gib(d: Path) -> None:
    (d / "trace.npz").write_bytes(_npz({"names.npy": NAMES,
                                        "data.npy": _header_only((134_217_728, 3))}))


def _names_declare_a_huge_string(d: Path) -> None:
    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        buf, {"descr": "<U100000000", "fortran_order": False, "shape": (3,)})
    (d / "trace.npz").write_bytes(_npz({"names.npy": buf.getvalue() + b"t\0\0\0",
                                        "data.npy": _npy(np.zeros((4, 3)))}))


def _csv_is_dev_zero(d: Path) -> None:
    (d / "trace.npz").unlink(missing_ok=True)
    (d / "trace.csv").unlink(missing_ok=True)
    (d / "trace.csv").symlink_to("/dev/zero")


def _csv_is_a_fifo(d: Path) -> None:
    (d / "trace.npz").unlink(missing_ok=True)
    (d / "trace.csv").unlink(missing_ok=True)
    os.mkfifo(d / "trace.csv")


def _csv_is_a_folder(d: Path) -> None:
    (d / "trace.npz").unlink(missing_ok=True)
    (d / "trace.csv").unlink(missing_ok=True)
    (d / "trace.csv").mkdir()


def _metrics_over_the_limit(d: Path) -> None:
    with open(d / "metrics.json", "r+b") as fh:  # sparse: 100 MB of nothing
        fh.truncate(100 << 20)


TOO_BIG = {"zip_bomb": _bomb, "declares_3_gib": _declares_3_gib,
           "names_declare_a_huge_string": _names_declare_a_huge_string,
           "csv_is_dev_zero": _csv_is_dev_zero, "csv_is_a_fifo": _csv_is_a_fifo,
           "csv_is_a_folder": _csv_is_a_folder, "metrics_over_the_limit": _metrics_over_the_limit}


@pytest.mark.parametrize("command", ["report", "plot"])
@pytest.mark.parametrize("case", list(TOO_BIG))
def test_traces_are_read_within_a_size_limit(made: dict[str, Path], tmp_path: Path,
                                             case: str, command: str) -> None:
    import resource

    d = copy(made, "report", tmp_path)
    TOO_BIG[case](d)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    line = refused([command, str(d)], str(d))
    assert re.search(r"(trace|metrics)\.(npz|csv|json):1:1: ", line), line
    grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before  # kB
    assert grown < 400_000, f"reading grew the process by {grown} kB"


# ----------------------------------------------------------------------------- item 14


def _edit_json(name: str, change: Callable[[dict], object]) -> Callable[[Path], None]:
    def edit(d: Path) -> None:
        data = json.loads((d / name).read_text())
        new = change(data)
        (d / name).write_text(json.dumps(data if new is None else new))
    return edit


def _write(name: str, data: bytes) -> Callable[[Path], None]:
    def edit(d: Path) -> None:
        if name.startswith("trace."):
            (d / "trace.npz").unlink(missing_ok=True)
        (d / name).write_bytes(data)
    return edit


def _truncate(name: str, keep: int) -> Callable[[Path], None]:
    def edit(d: Path) -> None:
        data = (d / name).read_bytes()
        (d / name).write_bytes(data[:keep if keep >= 0 else len(data) + keep])
    return edit


def _trace(names: list[str], data: np.ndarray) -> Callable[[Path], None]:
    return _write("trace.npz", _npz({"names.npy": _npy(np.array(names)),
                                     "data.npy": _npy(data)}))


TAMPERED: dict[str, Callable[[Path], None]] = {
    "npz_truncated": _truncate("trace.npz", 500),
    "npz_truncated_at_its_end": _truncate("trace.npz", -30),
    "npz_empty": _write("trace.npz", b""),
    "npz_not_a_zip": _write("trace.npz", b"PK\x03\x04 not really"),
    "npz_without_names": _write("trace.npz", _npz({"data.npy": _npy(np.zeros((2, 2)))})),
    "npz_of_objects": _write("trace.npz", _npz({
        "names.npy": _npy(np.array(["t"], dtype=object)), "data.npy": _npy(np.zeros((2, 1)))})),
    "npz_data_one_dimensional": _trace(["t"], np.zeros(5)),
    "npz_names_do_not_fit": _trace(["t", "x.perception"], np.zeros((5, 3))),
    "npz_without_t": _trace(["x.perception", "x.reference"], np.zeros((5, 2))),
    "npz_without_samples": _trace(["t", "x.perception"], np.zeros((0, 2))),
    "npz_a_column_twice": _trace(["t", "t"], np.zeros((5, 2))),
    "npz_without_references": _trace(["t", "x.perception", "vx.perception"],
                                     np.zeros((5, 3))),
    "npz_of_another_run": _trace(["t", "bob_x.perception", "bob_x.reference"],
                                 np.zeros((5, 3))),
    "csv_ragged": _write("trace.csv", b"t,x.perception\n0,1\n0.1\n"),
    "csv_not_numbers": _write("trace.csv", b"t,x.perception\n0,one\n"),
    "csv_header_only": _write("trace.csv", b"t,x.perception\n"),
    "csv_empty": _write("trace.csv", b""),
    "csv_not_utf8": _write("trace.csv", b"t,x\xff\n0,1\n"),
    "csv_nul_bytes": _write("trace.csv", b"t,x\0\n0,1\n"),
    "metrics_truncated": _truncate("metrics.json", 40),
    "metrics_a_list": _write("metrics.json", b"[1, 2]"),
    "metrics_deep": _write("metrics.json", b"[" * 100_000 + b"]" * 100_000),
    "metrics_huge_integer": _write("metrics.json", b'{"seed": 1' + b"0" * 5000 + b"}"),
    "metrics_expectations_not_a_list": _edit_json("metrics.json", lambda m: m.update(
        expectations="all good")),
    "metrics_claim_without_passed": _edit_json("metrics.json", lambda m: m.update(
        expectations=[{"claim": "x"}])),
    "metrics_controllers_a_list": _edit_json("metrics.json", lambda m: m.update(
        controllers=[1])),
    "metrics_controller_a_number": _edit_json("metrics.json", lambda m: m.update(
        controllers={"x": 3})),
    "metrics_plant_a_string": _edit_json("metrics.json", lambda m: m.update(plant="x")),
    "metrics_status_a_number": _edit_json("metrics.json", lambda m: m.update(status=3)),
    "metrics_of_another_run": _edit_json("metrics.json", lambda m: m.update(name="other")),
    "run_json_truncated": _truncate("run.json", 30),
    "run_json_without_config_text": _edit_json("run.json", lambda i: i.pop("config_text")),
    "run_json_config_text_a_number": _edit_json("run.json", lambda i: i.update(
        config_text=5)),
    "run_json_bad_yaml": _edit_json("run.json", lambda i: i.update(config_text="a: [")),
    "run_json_invalid_config": _edit_json("run.json", lambda i: i.update(
        config_text=i["config_text"].replace("duration", "durration"))),
    "run_json_another_config": _edit_json("run.json", lambda i: i.update(
        config_text=(CONFIGS / "pendulum.yaml").read_text())),
    "run_json_overrides_a_string": _edit_json("run.json", lambda i: i.update(
        overrides="timing.duration=1")),
    "run_json_bad_override": _edit_json("run.json", lambda i: i.update(
        overrides=["nothere.x=1"])),
    "run_json_seed_negative": _edit_json("run.json", lambda i: i.update(seed=-1)),
    "run_json_seed_a_string": _edit_json("run.json", lambda i: i.update(seed="0")),
    "run_json_a_list": _write("run.json", b"[]"),
}


@pytest.mark.parametrize("command", ["report", "plot"])
@pytest.mark.parametrize("case", list(TAMPERED))
def test_a_tampered_folder_is_one_located_line(made: dict[str, Path], tmp_path: Path,
                                               case: str, command: str) -> None:
    d = copy(made, "report", tmp_path)
    TAMPERED[case](d)
    code, _, err = invoke([command, str(d)])
    assert "Traceback" not in err and code in (0, 2), (code, err)
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and LOCATED.match(lines[0]) and lines[0].startswith(str(d)), err


@pytest.mark.parametrize("case", ["npz_without_t", "csv_ragged", "metrics_a_list",
                                  "run_json_without_config_text", "npz_of_another_run",
                                  "run_json_another_config", "metrics_of_another_run"])
def test_a_tampered_folder_is_refused_at_its_file(made: dict[str, Path], tmp_path: Path,
                                                  case: str) -> None:
    """The cases that cannot be drawn are refused, placed at the damaged file."""
    d = copy(made, "report", tmp_path)
    TAMPERED[case](d)
    file = {"npz": "trace.npz", "csv": "trace.csv", "met": "metrics.json"}.get(
        case[:3], "run.json")
    if case in ("npz_of_another_run", "metrics_of_another_run", "run_json_another_config"):
        file = "run.json"  # the config (run.json's) is not the one the files come from
    for command in ("report", "plot"):
        refused([command, str(d)], str(d / file))


# ------------------------------------------------------------------------- item 16 (plot)


@pytest.mark.parametrize(("args", "where", "message"), [
    (["-o", "PLOT"], "-o:1:1", r"unknown plot format '\(none\)'"),
    (["-o", "PLOT.jpeg"], "-o:1:1", r"unknown plot format '\.jpeg'"),
    (["--from", "nan"], "--from:1:1", "finite"),
    (["--to", "inf"], "--to:1:1", "finite"),
    (["--from", "50"], "--from:1:1", "no samples"),
    (["--to", "-5"], "--to:1:1", "no samples"),
    (["--controllers", "nope"], "--controllers:1:1", "unknown controller"),
])
def test_plot_problems_are_placed_at_their_option(made: dict[str, Path], tmp_path: Path,
                                                  args: list[str], where: str,
                                                  message: str) -> None:
    args = [str(tmp_path / a) if a.startswith("PLOT") else a for a in args]
    refused(["plot", str(made["report"]), *args], where, message)
    assert not list(tmp_path.glob("PLOT*"))


@pytest.mark.parametrize("other", ["pendulum", "backhoe", "quadruped"])
def test_report_refuses_another_runs_config(made: dict[str, Path], tmp_path: Path,
                                            other: str) -> None:
    d = copy(made, "out", tmp_path)
    refused(["report", str(d), "--config", other], "--config:1:1", "the folder's run is")
    assert not (d / "report.html").exists()
    code, _, err = invoke(["report", str(d), "--config", str(CONFIGS / "two_level.yaml"),
                           *SHORT])
    assert code == 0, err
