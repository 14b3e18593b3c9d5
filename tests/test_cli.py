"""The command line on the linear plants: exit codes, JSON, output files, listings."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

import hpct
from hpct.cli import app
from tests.conftest import CONFIGS

runner = CliRunner()
TWO_LEVEL = str(CONFIGS / "two_level.yaml")


def test_version() -> None:
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and hpct.__version__ in result.stdout


def test_run_json_prints_exactly_one_object() -> None:
    result = runner.invoke(app, ["run", TWO_LEVEL, "--json"])
    assert result.exit_code == 0
    metrics = json.loads(result.stdout)  # the whole of stdout is one JSON value
    assert set(metrics) >= {"status", "sim_time", "steps", "wall_time", "seed",
                            "controllers", "plant", "expectations"}
    assert metrics["steps"] == 12000 and metrics["sim_time"] == pytest.approx(12.0)
    assert set(metrics["controllers"]["x"]) >= {"rms_error", "max_abs_error", "final_error",
                                                "settling_time"}
    assert all(e["passed"] for e in metrics["expectations"])


def test_failed_expectation_exits_1() -> None:
    result = runner.invoke(app, ["run", TWO_LEVEL, "--json", "--set",
                                 "expect=[{metric: controllers.x.settling_time, lt: 1.0}]"])
    assert result.exit_code == 1
    assert json.loads(result.stdout)["expectations"][0]["passed"] is False


def test_diverged_run_exits_1_and_reports_time() -> None:
    result = runner.invoke(app, ["run", str(CONFIGS / "two_leg.yaml"), "--json", "--set",
                                 "levels.legs.linkage.matrix.height.x_rate=-1.5"])
    assert result.exit_code == 1
    metrics = json.loads(result.stdout)
    assert metrics["status"] == "diverged" and metrics["diverged_at"] > 1.0


def test_seed_option_is_recorded() -> None:
    result = runner.invoke(app, ["run", TWO_LEVEL, "--json", "--seed", "42"])
    assert json.loads(result.stdout)["seed"] == 42


@pytest.mark.slow  # a real process or a full run: CI runs it, the quick set does not
def test_out_writes_metrics_trace_and_plot(tmp_path: Path) -> None:
    result = runner.invoke(app, ["run", TWO_LEVEL, "--out", str(tmp_path)])
    assert result.exit_code == 0
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    trace = pd.read_csv(tmp_path / "trace.csv")
    assert list(trace.columns[:4]) == ["t", "x.perception", "x.reference", "x.output"]
    assert len(trace) == metrics["steps"]  # control_dt == physics_dt here
    assert (tmp_path / "plot.png").stat().st_size > 10_000


def test_rollout_exports_agree(tmp_path: Path) -> None:
    result = hpct.load(TWO_LEVEL).run()
    frame = result.rollout.to_pandas()
    result.rollout.to_parquet(tmp_path / "t.parquet")
    again = pd.read_parquet(tmp_path / "t.parquet")
    assert frame.equals(again)
    assert frame["x.perception"].iloc[-1] == pytest.approx(1.0, abs=1e-6)


def test_validate_reports_ok() -> None:
    result = runner.invoke(app, ["validate", TWO_LEVEL, str(CONFIGS / "two_leg.yaml")])
    assert result.exit_code == 0 and result.stdout.count(": ok") == 2


def test_schema_is_json() -> None:
    result = runner.invoke(app, ["schema"])
    assert json.loads(result.stdout)["title"] == "hpct experiment"


def test_the_shipped_schema_is_the_one_hpct_writes() -> None:
    """schema/hpct.schema.json (what editors complete configs with) is regenerated with
    every change to the config models: `hpct schema -o schema/hpct.schema.json`."""
    shipped = json.loads((CONFIGS.parent / "schema" / "hpct.schema.json").read_text())
    assert json.loads(runner.invoke(app, ["schema"]).stdout) == shipped


def test_list_names_plants_and_signals() -> None:
    data = json.loads(runner.invoke(app, ["list", "--json"]).stdout)
    plants = {f"{p['backend']}:{p['model']}": p for p in data["plants"]}
    assert "leg_x.rate" in plants["linear:two_leg"]["signals"]
    assert "mass.force" in plants["linear:point_mass"]["actuators"]


def test_analyze_json_and_locus_plot(tmp_path: Path) -> None:
    result = runner.invoke(app, ["analyze", TWO_LEVEL, "--json"])
    data = json.loads(result.stdout)
    assert data["stable"] and data["dominant_time_constant"] == pytest.approx(0.5)
    plot = tmp_path / "locus.png"
    result = runner.invoke(app, ["analyze", TWO_LEVEL, "--locus",
                                 "levels.velocity.defaults.kp=0.5:8:16", "--plot", str(plot)])
    assert result.exit_code == 0 and plot.stat().st_size > 10_000


def test_analyze_rejects_a_bad_locus() -> None:
    result = runner.invoke(app, ["analyze", TWO_LEVEL, "--locus", "kp=1:2"])
    assert result.exit_code == 2 and "PATH=A:B:N" in result.output


def test_compare_unknown_topic_is_bad_input() -> None:
    result = runner.invoke(app, ["compare", "pendulm"])
    assert result.exit_code == 2 and "did you mean" in result.output


def test_analyze_refuses_a_nonlinear_plant() -> None:
    result = runner.invoke(app, ["analyze", str(CONFIGS / "pendulum.yaml")])
    assert result.exit_code == 2 and "not a linear plant" in result.output


def test_video_writes_a_gif(tmp_path: Path) -> None:
    from PIL import Image

    gif = tmp_path / "run.gif"
    result = runner.invoke(app, ["run", str(CONFIGS / "pendulum.yaml"), "--video", str(gif),
                                 "--fps", "10", "--set", "timing.duration=1.0", "--set",
                                 "disturbances=[]", "--set", "expect=[]", "--set",
                                 "plant.params.initial_angle_deg=10"])
    assert result.exit_code == 0, result.output
    image = Image.open(gif)
    durations = []
    for i in range(image.n_frames):  # identical neighbours are merged, durations summed
        image.seek(i)
        durations.append(image.info["duration"])
    assert image.n_frames > 5 and sum(durations) == 1000  # 10 frames of 100 ms, real time


def test_video_of_a_plant_that_cannot_render_is_bad_input(tmp_path: Path) -> None:
    result = runner.invoke(app, ["run", TWO_LEVEL, "--video", str(tmp_path / "x.gif")])
    assert result.exit_code == 2 and "cannot render" in result.output


def test_json_stdout_stays_clean_with_pybullet() -> None:
    """pybullet prints banners from C; --json must still be exactly one JSON object."""
    import subprocess
    import sys

    code = "from hpct.cli import app; app()"
    proc = subprocess.run([sys.executable, "-c", code, "run", str(CONFIGS / "quadruped.yaml"),
                           "--json", "--set", "timing.duration=0.25", "--set", "expect=[]"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["status"] == "ok"


def test_list_one_plant_and_a_wrong_name() -> None:
    data = json.loads(runner.invoke(app, ["list", "two_leg", "--json"]).stdout)
    assert [p["model"] for p in data["plants"]] == ["two_leg"]
    result = runner.invoke(app, ["list", "two_lge"])
    assert result.exit_code == 2 and "did you mean" in result.output


def test_ctrl_c_keeps_what_was_simulated(tmp_path: Path,
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    """An interrupted run is summarised and written (exit 130), not lost."""
    from hpct.backends.linear import PointMass

    real_after_tick = PointMass.after_tick
    ticks = []

    def after_tick(self: PointMass) -> None:  # Ctrl-C arrives during tick 3000
        real_after_tick(self)
        ticks.append(1)
        if len(ticks) == 3000:
            raise KeyboardInterrupt

    monkeypatch.setattr(PointMass, "after_tick", after_tick)
    result = runner.invoke(app, ["run", TWO_LEVEL, "--out", str(tmp_path)])
    assert result.exit_code == 130
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["status"] == "interrupted"
    assert metrics["interrupted_at"] == pytest.approx(2.999)
    assert len(pd.read_csv(tmp_path / "trace.csv")) == 2999


def test_validate_show_prints_the_hierarchy() -> None:
    result = runner.invoke(app, ["validate", str(CONFIGS / "biped2d.yaml"), "--show"])
    assert result.exit_code == 0
    text = result.stdout
    assert "linkage body -> joints (matrix)" in text
    assert "leg_l_hip.bias_rate" in text  # the splay controller's drives
    assert "feet.splay_force" in text


def test_the_hpct_command_runs_numpy_with_one_blas_thread(tmp_path: Path) -> None:
    """A multi-threaded BLAS made a 3x3 solve take milliseconds on a loaded machine; the
    command sets the thread variables (where the user has not) before numpy is loaded."""
    from importlib.metadata import entry_points

    (script,) = [e for e in entry_points(group="console_scripts") if e.name == "hpct"]
    assert script.value == "hpct.__main__:main"
    probe = ("import atexit, os, sys\n"
             "loaded = 'numpy' in sys.modules\n"
             "atexit.register(lambda: print(loaded, 'numpy' in sys.modules, "
             "[os.environ.get(k) for k in ('OMP_NUM_THREADS', 'OPENBLAS_NUM_THREADS', "
             "'MKL_NUM_THREADS')]))\n"
             "sys.argv = ['hpct', 'validate', sys.argv[1]]\n"
             "from hpct.__main__ import main\n"
             "main()\n")
    config = str(Path(__file__).resolve().parent.parent / "configs" / "two_level.yaml")
    env = {k: v for k, v in os.environ.items()
           if k not in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}
    res = subprocess.run([sys.executable, "-c", probe, config], capture_output=True,
                         text=True, env=env, timeout=120)
    assert res.stdout.splitlines()[-1] == "False True ['1', '1', '1']", res
    env["OPENBLAS_NUM_THREADS"] = "2"  # the user's choice is kept
    res = subprocess.run([sys.executable, "-c", probe, config], capture_output=True,
                         text=True, env=env, timeout=120)
    assert res.stdout.splitlines()[-1] == "False True ['1', '2', '1']", res
