"""Videos of every renderable plant: MP4 (H.264) and GIF from `hpct run --video`, decoded
back (size, first and last frames differ); size, speed and reference markers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from hpct.cli import app
from hpct.viz.video import mp4_available, read_frames
from tests.conftest import CONFIGS

runner = CliRunner()

# a second or two of each plant, its disturbances off (they fall after the end)
SHORT = {
    "pendulum": ["timing.duration=1.5", "disturbances=[]",
                 "plant.params.initial_angle_deg=5"],
    "backhoe": ["timing.duration=1.5", "references.reach.move.start=0.2",  # move at once
                "references.reach.move.ease=0.3"],
    "biped2d": ["timing.duration=1.5", "disturbances=[]"],
    "quadruped": ["timing.duration=1.5"],
}


def _video(tmp_path: Path, config: str, name: str, *extra: str) -> Path:
    target = tmp_path / name
    args = ["run", str(CONFIGS / f"{config}.yaml"), "--json", "--video", str(target), *extra]
    for o in SHORT[config]:
        args += ["--set", o]
    result = runner.invoke(app, args)
    assert result.exit_code in (0, 1), result.output  # 1: a claim of the full run failed
    return target


@pytest.mark.parametrize("config", list(SHORT))
def test_mp4_and_gif_play(tmp_path: Path, config: str) -> None:
    if not mp4_available():
        pytest.skip("MP4 needs imageio and imageio-ffmpeg (pip install 'hpct[video]')")
    mp4 = _video(tmp_path, config, "run.mp4")  # the defaults: 640 x 480, 20 fps, real time
    first, last, count = read_frames(mp4)
    assert first.shape == last.shape == (480, 640, 3)
    assert count == _frames(config, 20.0)  # 1.5 s at about 20 frames per second
    changed = np.abs(first.astype(int) - last.astype(int)).max(axis=-1) > 64
    assert changed.sum() > 200  # the plant moved (more than compression noise)
    gif = _video(tmp_path, config, "run.gif", "--video-size", "320x240", "--fps", "10")
    first, last, count = read_frames(gif)
    assert first.shape == last.shape == (240, 320, 3)
    assert not np.array_equal(first, last)
    # identical neighbours are merged (their durations summed): the whole plays in real time
    assert 2 <= count <= _frames(config, 10.0) and _gif_ms(gif) == 100 * _frames(config, 10.0)


def _gif_ms(path: Path) -> int:
    from PIL import Image

    with Image.open(path) as im:
        total = 0
        for i in range(im.n_frames):
            im.seek(i)
            total += im.info["duration"]
    return total


def _frames(config: str, fps: float) -> int:
    """Frames in 1.5 s: one every `every` ticks (real time: the rate follows the ticks)."""
    import hpct
    from hpct.viz.video import VideoRecorder

    dt = hpct.load(CONFIGS / f"{config}.yaml").resolved.control_dt
    every = VideoRecorder("x.gif", fps, dt).every
    return -(-round(1.5 / dt) // every)


def test_speed_changes_the_frames_not_the_rate(tmp_path: Path) -> None:
    gif = _video(tmp_path, "pendulum", "fast.gif", "--video-speed", "3", "--fps", "10",
                 "--video-size", "160x120")
    # 1.5 s at 3x: half a second of video; a frame every 0.3 s of sim, 100 ms each
    first, _, _ = read_frames(gif)
    assert _gif_ms(gif) == 500 and first.shape == (120, 160, 3)


def test_bad_video_options_are_bad_input(tmp_path: Path) -> None:
    pendulum = str(CONFIGS / "pendulum.yaml")
    res = runner.invoke(app, ["run", pendulum, "--video", str(tmp_path / "v.avi")])
    assert res.exit_code == 2 and "use .mp4 or .gif" in res.output
    res = runner.invoke(app, ["run", pendulum, "--video", str(tmp_path / "v.gif"),
                              "--video-size", "640by480"])
    assert res.exit_code == 2 and "--video-size" in res.output


def test_references_are_drawn_where_they_have_a_place() -> None:
    from hpct.backends.pymunk_arm import Arm, ArmParams
    from hpct.backends.pymunk_cartpole import CartPole, CartPoleParams

    red = np.array([220, 30, 30])

    def reds(frame: np.ndarray) -> int:
        return int((frame == red).all(axis=-1).sum())

    pole = CartPole(CartPoleParams(), 0.001)
    pole.reset(0)
    plain = pole.render((640, 480))
    assert plain.shape == (480, 640, 3) and reds(plain) == 0
    flagged = pole.render((640, 480), {"bob.x": 0.5})
    assert reds(flagged) > 50  # the bob's target, half a metre right of it
    columns = np.nonzero((flagged == red).all(axis=-1).any(axis=0))[0]
    assert columns.min() > 320  # right of the cart (the frame is centred on it)

    arm = Arm(ArmParams(n=3), 0.001)
    arm.reset(0)
    assert reds(arm.render((320, 320))) == 0
    first = arm.render((320, 320), {"bucket.reach": 3.0, "bucket.lift": 0.5})
    later = arm.render((320, 320), {"bucket.reach": 3.5, "bucket.lift": 0.5})
    assert reds(first) > 20 and reds(later) > 20  # the commanded tip: a cross
    path = np.array([220, 40, 40])  # the path commanded so far, once it has two points
    assert not (first == path).all(axis=-1).any() and (later == path).all(axis=-1).sum() > 10
