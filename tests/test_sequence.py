"""A level's ``sequence:``: states that set channels and move on when a perception crosses
a threshold (hpct/config/sequence.py, hpct/control/sequence.py), on the linear point mass."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import hpct
from hpct.cli import app

SHUTTLE = """name: shuttle
plant: {backend: linear, model: point_mass, params: {mass: 1.0}}
timing: {physics_dt: 0.01, duration: 12.0}
levels:
  - name: route
    controllers:
      - {name: drift, perceive: mass.vx, kp: 0.0}     # the level's own controller, first
    sequence:
      channels:
        - {name: target}
        - {name: stiff, value: 1.0, drives: [{target: x.kp, mode: set}]}
        - {name: seen, perceive: mass.x}
      start: right
      states:
        - name: right
          set: {target: 1.0, stiff: 2.0}
          next: [{to: left, when: seen, above: 0.9}]
        - name: left
          set: {target: -1.0, stiff: 4.0}
          next: [{to: right, when: seen, below: -0.9}]
  - name: position
    linkage: {matrix: {target: {x: 1.0}}}
    controllers:
      - {name: x, perceive: mass.x, kp: 1.0}
  - name: velocity
    linkage: identity
    controllers:
      - {name: vx, perceive: mass.vx, kp: 8.0, actuator: mass.force}
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "shuttle.yaml"
    path.write_text(text)
    return path


def test_the_sequence_moves_on_its_perceptions_and_sets_its_channels(tmp_path: Path) -> None:
    result = hpct.load(_write(tmp_path, SHUTTLE)).run()
    ro = result.rollout
    names = list(ro.controllers)
    assert names == ["drift", "target", "stiff", "seen", "x", "vx"]
    x = ro.perception[:, names.index("seen")]
    target = ro.output[:, names.index("target")]
    # each tick's output is the state after that tick's transitions: left once x > 0.9,
    # right again once x < -0.9, and nothing else moves it
    state = 1.0
    expected = []
    for value in x:
        if state > 0 and value > 0.9:
            state = -1.0
        elif state < 0 and value < -0.9:
            state = 1.0
        expected.append(state)
    assert np.array_equal(target, expected)
    assert (np.diff(target) != 0).sum() >= 4  # it shuttles, more than twice each way
    # the stiffness channel sets the position loop's kp (2 going right, 4 going left)
    error = ro.reference[:, names.index("x")] - ro.perception[:, names.index("x")]
    kp = ro.output[:, names.index("x")] / np.where(error == 0, np.nan, error)
    going = np.isfinite(kp)
    assert np.allclose(kp[going], np.where(target[going] > 0, 2.0, 4.0))
    assert np.all(ro.output[:, names.index("drift")] == 0.0)  # its own controller ran
    again = hpct.load(_write(tmp_path, SHUTTLE)).run().rollout
    assert np.array_equal(again.output, ro.output)  # deterministic


@pytest.mark.parametrize(("old", "new", "where", "message"), [
    ("[{to: left, when: seen, above: 0.9}]", "[{to: lef, when: seen, above: 0.9}]",
     "levels.route.sequence.states.right.next.0.to", "no state 'lef'"),
    ("[{to: left, when: seen, above: 0.9}]", "[{to: left, when: target, above: 0.9}]",
     "levels.route.sequence.states.right.next.0.when",
     "'target' is no channel with a perception"),
    ("set: {target: 1.0, stiff: 2.0}", "set: {targt: 1.0}",
     "levels.route.sequence.states.right.set.targt", "did you mean 'target'"),
    ("[{to: left, when: seen, above: 0.9}]", "[{to: left, when: seen}]",
     "levels.route.sequence.states.right.next.0", "exactly one of `below` or `above`"),
    ("{name: seen, perceive: mass.x}", "{name: seen, perceive: mass.z}",
     "levels.route.sequence.channels.seen.perceive", "no signal 'mass.z'"),
    ("{name: drift, perceive: mass.vx", "{name: seen, perceive: mass.vx",
     "levels.route.sequence.channels.seen.name", "duplicate controller name 'seen'"),
    ("drives: [{target: x.kp, mode: set}]", "drives: [{target: y.kp, mode: set}]",
     "levels.route.sequence.channels.stiff.drives.0.target", "'y' is not a controller"),
])
def test_a_bad_sequence_is_one_located_line(tmp_path: Path, old: str, new: str, where: str,
                                           message: str) -> None:
    assert old in SHUTTLE
    path = _write(tmp_path, SHUTTLE.replace(old, new, 1))
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    line = result.output.strip().splitlines()[0]
    assert line.startswith(f"{path}:") and f": {where}" in line and message in result.output, \
        result.output
    assert "Traceback" not in result.output
