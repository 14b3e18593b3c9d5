"""python-control interop (issue 28): the closed loop as state-space matrices."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hpct.analysis import analyse, state_space, state_space_matrices
from hpct.experiment import load

ROOT = Path(__file__).resolve().parent.parent


def test_the_matrices_have_the_analysis_eigenvalues_and_follow_the_reference():
    ss = state_space_matrices(load("two_level"))
    eig = np.sort_complex(np.linalg.eigvals(ss.A))
    assert np.allclose(eig, np.sort_complex(analyse("two_level", []).eigenvalues))
    # a held reference is followed exactly: the DC gain from r to the perception is 1
    dc = ss.C @ np.linalg.solve(-ss.A, ss.B) + ss.D
    assert dc == pytest.approx(np.eye(1))
    assert ss.inputs == ss.outputs == ["x"]


def test_with_python_control_the_analysis_returns_a_statespace_whose_step_is_the_run():
    control = pytest.importorskip("control")
    sys_ = state_space("two_level")
    assert isinstance(sys_, control.StateSpace)
    run = load("two_level").run()
    t = run.rollout.time
    ref = run.rollout.reference[:, 0]
    start = int(np.argmax(ref != ref[0]))
    response = control.step_response(sys_ * float(ref[start] - ref[0]), t[start:] - t[start])
    y = np.squeeze(response.outputs)
    # the simulated loop (a 1 ms discrete tick) against the continuous one
    assert np.max(np.abs(run.rollout.perception[start:, 0] - ref[0] - y)) < 0.01
    metrics = run.metrics["controllers"]["x"]
    info = control.step_info(sys_, SettlingTimeThreshold=0.02)
    assert metrics["rise_time"] == pytest.approx(info["RiseTime"], abs=0.01)
    assert metrics["overshoot"] == pytest.approx(info["Overshoot"] / 100, abs=0.005)


@pytest.mark.parametrize("suffix", [".json", ".npz", ".mat"])
def test_analyze_export_writes_the_matrices(tmp_path: Path, suffix: str):
    out = tmp_path / f"loop{suffix}"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-m", "hpct", "analyze", "two_leg", "--export",
                           str(out)], capture_output=True, text=True, env=env, check=False)
    assert done.returncode == 0, done.stderr
    expected = state_space_matrices(load("two_leg"))
    if suffix == ".json":
        got = json.loads(out.read_text())
        assert np.array_equal(got["A"], expected.A) and got["state"] == expected.state
    elif suffix == ".npz":
        got = np.load(out)
        assert np.array_equal(got["B"], expected.B)
    else:
        from scipy.io import loadmat

        assert np.array_equal(loadmat(out)["C"], expected.C)


def test_analyze_export_refuses_a_bad_suffix_as_bad_input(tmp_path: Path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-m", "hpct", "analyze", "two_leg", "--export",
                           str(tmp_path / "m.txt")], capture_output=True, text=True, env=env,
                          check=False)
    assert done.returncode == 2
    assert done.stderr.strip().endswith("export to .json, .npz or .mat")
    assert "Traceback" not in done.stderr
