"""Gymnasium envs as plants (issue 27): the backend's contract, its located errors, the
shipped hierarchies' claims on a few seeds (docs/gymnasium.md has all 100), episodes as a
sweep, and the acceptance numbers not reached, kept as strict xfails at the goal.

Every episode here is a real env run through :func:`hpct.load`.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

import hpct
from hpct.backends.registry import UnknownPlant, get_spec
from hpct.cli import app
from tests.conftest import CONFIGS, ROOT

pytest.importorskip("gymnasium", reason="the gymnasium backend needs `pip install hpct[gym]`")

runner = CliRunner()
GYM = sorted(CONFIGS.glob("gym_*.yaml"))
SEEDS = (0, 1, 2)  # the tests' episodes; docs/gymnasium.md runs 0-99 and 1000-1099


def _episode(config: str | Path, seed: int, *sets: str) -> dict[str, Any]:
    result = hpct.load(config, overrides=list(sets), seed=seed).run()
    return result.metrics


def _claims(metrics: dict[str, Any]) -> list[tuple[str, Any, bool]]:
    return [(e["claim"], e["value"], e["passed"]) for e in metrics["expectations"]]


# ------------------------------------------------------------------ validation, engine-free


def test_gym_configs_validate_without_importing_gymnasium() -> None:
    script = (
        "import json, sys\n"
        "from hpct.config.loader import load_config\n"
        "for f in sys.argv[1:]:\n"
        "    load_config(f)\n"
        "print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] in\n"
        "                        ('gymnasium', 'Box2D', 'mujoco', 'pygame'))))\n"
    )
    proc = subprocess.run([sys.executable, "-c", script, *(str(p) for p in GYM)],
                          capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout.strip().splitlines()[-1]) == []
    assert len(GYM) >= 5


def test_any_env_id_is_a_model_and_a_bad_one_is_not() -> None:
    assert get_spec("gymnasium", "Acrobot-v1").key == "gymnasium:Acrobot-v1"
    assert get_spec("gymnasium", "ALE/Pong-v5").model == "ALE/Pong-v5"
    with pytest.raises(UnknownPlant, match="not a Gymnasium env id"):
        get_spec("gymnasium", "two words")


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "env.yaml"
    path.write_text(text)
    return path


def _config(params: str, model: str = "CartPole-v1", extra: str = "") -> str:
    return f"""name: t
plant:
  backend: gymnasium
  model: {model}
  params:
{params}
timing: {{physics_dt: 0.02, duration: 1.0}}
levels:
  - name: bottom
    controllers:
      - {{name: a, perceive: pole.angle, actuator: cart.push, kp: 10}}
{extra}"""


CARTPOLE = """    observation:
      - {index: 2, name: pole.angle}
    action:
      - {name: cart.push}
    discrete: {0: [-1.0], 1: [1.0]}"""


@pytest.mark.parametrize(("params", "where", "message"), [
    ("    observation:\n      - {slice: [0, 3], name: obs}\n    action: [{name: cart.push}]",
     "plant.params.observation.obs", "needs '{i}'"),
    ("    observation:\n      - {index: 2, name: pole.angle}\n      - {index: 2, name: b}\n"
     "    action: [{name: cart.push}]", "plant.params", "component 2 appears twice"),
    ("    observation: [{index: 2, name: pole.angle}]\n    action: [{name: cart.push}]\n"
     "    discrete: {0: [1.0, 2.0]}", "plant.params", "2 values for 1 actuators"),
    ("    observation: [{index: 2, name: pole.angle}]\n    actions: [{name: cart.push}]",
     "plant.params", "did you mean 'action'"),
    ("    observation: [{index: 2, name: pole.angle}]\n"
     "    action: [{name: cart.push, range: [1, -1]}]", "plant.params.action.cart.push",
     "low < high"),
])
def test_bad_names_are_one_located_line_at_validate(tmp_path: Path, params: str, where: str,
                                                    message: str) -> None:
    path = _write(tmp_path, _config(params))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert lines[0].startswith(f"{path}:") and f": {where}" in lines[0], lines
    assert message in result.output


@pytest.mark.parametrize(("model", "sets", "where", "message"), [
    ("CartPol-v1", [], "plant.model", "not a registered Gymnasium env"),
    ("CartPole-v1", ["timing.physics_dt=0.01"], "timing.physics_dt", "steps 0.02 s"),
    ("CartPole-v1", ["plant.params.gravity=3"], "plant.params", "gravity"),
    ("CartPole-v1", ["plant.params.observation.0.index=7"], "plant.params.observation",
     "4 components"),
])
def test_run_start_problems_are_one_located_line(tmp_path: Path, model: str,
                                                 sets: list[str], where: str,
                                                 message: str) -> None:
    path = _write(tmp_path, _config(CARTPOLE, model))
    assert runner.invoke(app, ["validate", str(path)]).exit_code == 0
    result = runner.invoke(app, ["run", str(path), *(a for s in sets for a in ("--set", s))])
    assert result.exit_code == 2, result.output
    line = result.output.strip().splitlines()[-1]
    assert f": {where}" in line and message in line, line
    assert "Traceback" not in result.output


# ------------------------------------------------------------------ the plant


def test_episode_metrics_status_and_determinism() -> None:
    spec = get_spec("gymnasium", "CartPole-v1")
    config = CONFIGS / "gym_cartpole.yaml"
    short = "timing.duration=2.0"  # 100 steps: the run's duration ends it, status ok
    a, b = _episode(config, 5, short), _episode(config, 5, short)
    assert a["status"] == "ok" and a["plant"]["episode_steps"] == 100
    assert a["plant"] == b["plant"] and a["controllers"] == b["controllers"]
    params = hpct.load(config).resolved.params
    assert set(a["plant"]) == set(spec.describe(params).metrics)
    pushed = _episode(config, 5, short, "levels.rate.controllers.rate.kp=-10")  # wrong sign
    assert pushed["status"] == "terminated" and pushed["plant"]["terminated"]
    assert pushed["terminated_at"] == pytest.approx(0.02 * pushed["plant"]["episode_steps"])
    assert pushed["plant"]["return"] == pushed["plant"]["episode_steps"]  # +1 per step
    # the run's seed is the env's: hpct seed 5 starts where gymnasium's reset(seed=5) does
    import gymnasium

    env = gymnasium.make("CartPole-v1")
    first, _ = env.reset(seed=5)
    env.close()
    run = hpct.load(config, overrides=[short], seed=5).run()
    x, vx, angle, minus_rate = run.rollout.perception[0]  # the first tick's perceptions
    assert np.array_equal([x, vx, angle, -minus_rate], np.asarray(first, dtype=float))


def test_info_entries_are_metrics(tmp_path: Path) -> None:
    """Numeric info entries a config names are reported (final and mean); MountainCar has
    none, so a named entry it never gives is null, not an error."""
    text = (CONFIGS / "gym_mountaincar.yaml").read_text().replace(
        "    action:\n", "    info: [x_velocity]\n    action:\n")
    path = _write(tmp_path, text)
    m = _episode(path, 0, "timing.duration=5")
    assert m["plant"]["x_velocity_final"] is None and m["plant"]["x_velocity_mean"] is None
    pytest.importorskip("mujoco")
    ant = _episode(CONFIGS / "gym_ant.yaml", 0, "timing.duration=1.0")  # 20 steps
    assert isinstance(ant["plant"]["x_velocity_mean"], float)
    assert isinstance(ant["plant"]["x_velocity_final"], float)


def test_frames_make_a_video(tmp_path: Path) -> None:
    gif = tmp_path / "cartpole.gif"
    result = runner.invoke(app, ["run", str(CONFIGS / "gym_cartpole.yaml"), "--set",
                                 "timing.duration=0.4", "--video", str(gif)])
    assert result.exit_code in (0, 1), result.output
    from PIL import Image

    with Image.open(gif) as img:
        assert img.size[0] > 0 and getattr(img, "n_frames", 1) >= 2


def test_frames_make_a_report(tmp_path: Path) -> None:
    """`--report` on an env: the page, its traces and a video of the env's frames."""
    out = tmp_path / "report"
    result = runner.invoke(app, ["run", str(CONFIGS / "gym_cartpole.yaml"), "--set",
                                 "timing.duration=0.4", "--report", str(out)])
    assert result.exit_code in (0, 1), result.output
    assert (out / "report.html").stat().st_size > 0 and (out / "trace.npz").exists()
    videos = [p for p in out.iterdir() if p.stem == "video"]
    assert videos and videos[0].stat().st_size > 0, sorted(p.name for p in out.iterdir())


# ------------------------------------------------------------------ the shipped hierarchies


@pytest.mark.parametrize("name", ["gym_cartpole", "gym_mountaincar", "gym_lunarlander",
                                  "gym_lunarlander_discrete"])
@pytest.mark.parametrize("seed", SEEDS)
def test_shipped_hierarchy_meets_its_claims(name: str, seed: int) -> None:
    m = _episode(CONFIGS / f"{name}.yaml", seed)
    print(name, seed, m["status"], round(m["plant"]["return"], 1))
    assert m["passed"], _claims(m)


def test_every_gym_config_is_a_hierarchy() -> None:
    """More than one level, references from above, only the bottom level writes actions."""
    for path in GYM:
        levels = hpct.load(path).resolved.levels
        assert len(levels) >= 2, path.name
        bottom = levels[-1]
        assert all(c.actuator for c in bottom.controllers), path.name
        assert not any(c.actuator for lv in levels[:-1] for c in lv.controllers), path.name


def test_episodes_sweep_summarises_claims_and_return(tmp_path: Path) -> None:
    store = tmp_path / "episodes.sqlite"
    result = runner.invoke(app, ["sweep", str(CONFIGS / "gym_cartpole.yaml"), "--seeds", "3",
                                 "--store", str(store), "--workers", "1"])
    assert result.exit_code == 0, result.output
    assert "3 episodes" in result.output and "plant.return ge 475.0" in result.output
    assert "3/3" in result.output and "500 / 500 / 500" in result.output
    report = runner.invoke(app, ["results", str(store), "--report"])
    assert report.exit_code == 0, report.output
    page = (tmp_path / "episodes-report.html").read_text()
    assert "id=episodes" in page and "return over 3 episodes" in page


# ------------------------------------------------------------------ goals not reached

# measured with `hpct sweep gym_bipedalwalker --seeds 100` (docs/gymnasium.md): no fall
# and half the course on 100/100 of seeds 0-99 and of seeds 1000-1099 (--set seed=1000);
# return >= 300 on 0/100 of either (means 287.5 and 287.4)
BIPEDAL_GOAL = "measured on seeds 0-99: return >= 300 on 0/100 (mean 287.5, best 291.6)"


@pytest.mark.parametrize("seed", SEEDS)
def test_bipedalwalker_walks_half_the_course_without_falling(seed: int) -> None:
    """The sequence walks it (docs/gymnasium.md: all 100 seeds, and the held-out ones)."""
    m = _episode(CONFIGS / "gym_bipedalwalker.yaml", seed)
    assert m["plant"]["final_reward"] != -100, m["plant"]  # -100: the hull hit the ground
    assert m["plant"]["hull_x_final"] >= 46.7, m["plant"]  # half the course
    assert m["passed"], _claims(m)


def test_bipedalwalker_catches_a_stall() -> None:
    """Seed 39 stalls with both feet ahead of the hull (it fell there, tipping backwards,
    before the catch): the support hip passes 1.0, the stepping leg is put down behind the
    hull, and the walker goes on to the end of the course. Without the catch it falls."""
    config = CONFIGS / "gym_bipedalwalker.yaml"
    run = hpct.load(config, seed=39).run()
    m = run.metrics
    assert m["plant"]["final_reward"] != -100 and m["passed"], _claims(m)
    assert m["plant"]["hull_x_final"] >= 84.0, m["plant"]  # on to the end (88.7)
    names = list(run.rollout.controllers)
    caught = run.rollout.output[:, [names.index("hip_1_target"), names.index("hip_2_target")]]
    assert np.any(caught == -0.2)  # only the catch states set a hip behind the hull
    never = "levels.gait.sequence.states.0.next.1.above=9"  # swing_1's catch switched off
    fell = _episode(config, 39, never, "levels.gait.sequence.states.4.next.1.above=9")
    assert fell["plant"]["final_reward"] == -100, fell["plant"]


@pytest.mark.xfail(strict=True, reason=f"BipedalWalker-v3 goal (return >= 300 on >= 50/100) "
                   f"not reached: {BIPEDAL_GOAL}")
def test_bipedalwalker_goal_return() -> None:
    m = _episode(CONFIGS / "gym_bipedalwalker.yaml", 1)
    assert m["plant"]["return"] >= 300.0, m["plant"]


@pytest.mark.parametrize("seed", SEEDS[:2])
def test_ant_trots_half_a_metre_a_second(seed: int) -> None:
    """Ant-v5's sequence trot: 1000 steps without terminating, >= 0.5 m/s forward
    (docs/gymnasium.md: seeds 0-9 and the held-out 1000-1009)."""
    pytest.importorskip("mujoco")
    m = _episode(CONFIGS / "gym_ant.yaml", seed)
    assert m["status"] == "truncated" and m["plant"]["episode_steps"] == 1000, m["plant"]
    assert m["plant"]["x_velocity_mean"] >= 0.5, m["plant"]
    assert m["passed"], _claims(m)
