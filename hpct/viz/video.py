"""Videos of a run from the plant's ``render()`` frames: GIF (Pillow) or MP4 (H.264 through
``imageio`` and its bundled ffmpeg: ``pip install 'hpct[video]'``).

Frames are taken every ``every`` control ticks so that the video plays at ``speed`` times
real time at ``fps`` frames per second; each frame is ``size`` = (width, height) pixels and
shows the references that have a place in the world as markers (the plant draws them).
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

DEFAULT_SIZE = (640, 480)
SUFFIXES = (".gif", ".mp4")
MP4_HINT = "MP4 needs imageio and imageio-ffmpeg: pip install 'hpct[video]' (or write a .gif)"


class VideoError(RuntimeError):
    """The video cannot be written (unknown format, MP4 support not installed)."""


def parse_size(text: str) -> tuple[int, int]:
    """'640x480' -> (640, 480); ValueError unless both are whole numbers in 16 .. 4096."""
    w, sep, h = text.lower().partition("x")
    if not sep:
        raise ValueError(f"expected WIDTHxHEIGHT such as 640x480, got {text!r}")
    size = (int(w), int(h))
    if not all(16 <= v <= 4096 for v in size):
        raise ValueError(f"width and height are in 16 .. 4096, got {text!r}")
    return size


def check_format(path: str | Path) -> None:
    """VideoError unless ``path`` is a .gif, or an .mp4 with imageio-ffmpeg installed."""
    suffix = Path(path).suffix.lower()
    if suffix not in SUFFIXES:
        raise VideoError(f"unknown video format {suffix or '(none)'!r}; use .mp4 or .gif")
    if suffix == ".mp4" and not mp4_available():
        raise VideoError(MP4_HINT)


def can_render(spec: Any) -> bool:
    """Whether the plant of ``spec`` (a PlantSpec) draws frames (overrides ``render``)."""
    from hpct.backends.base import Plant
    from hpct.backends.registry import plant_class

    return plant_class(spec).render is not Plant.render


def mp4_available() -> bool:
    import importlib.util

    return all(importlib.util.find_spec(m) is not None for m in ("imageio", "imageio_ffmpeg"))


class VideoRecorder:
    """Collects a frame every ``every`` control ticks and writes a GIF or an MP4.

    ``markers``: (index in the hierarchy's reference vector, perceived signal) of the
    controllers whose reference the plant may draw in the world (see :func:`markers_of`).
    """

    def __init__(self, path: str | Path, fps: float, control_dt: float,
                 size: tuple[int, int] | None = None, speed: float = 1.0,
                 markers: Sequence[tuple[int, str]] = ()) -> None:
        if fps <= 0 or speed <= 0:
            raise ValueError("fps and speed are positive")
        self.path = Path(path)
        self.size = size
        self.markers = list(markers)
        self.every = max(1, round(speed / (fps * control_dt)))
        self.fps = speed / (self.every * control_dt)  # sim time runs at `speed` x real
        self.frame_ms = max(20, round(1000.0 / self.fps))  # GIF: 10 ms units, >= 20 plays
        self.frames: list[np.ndarray] = []
        self._writer: Any = None
        self.count = 0
        self.error: str | None = None  # why the file could not be written (the run goes on)

    @property
    def mp4(self) -> bool:
        return self.path.suffix.lower() == ".mp4"

    def capture(self, plant: Any, references: np.ndarray) -> None:
        """Render the plant (with this tick's references as markers) and keep the frame."""
        marks = {signal: float(references[i]) for i, signal in self.markers}
        if self.size is None and not marks:
            self.add(plant.render())
        else:
            self.add(plant.render(self.size, marks))

    def add(self, frame: np.ndarray) -> None:
        frame = np.ascontiguousarray(np.asarray(frame, dtype=np.uint8)[..., :3])
        if self.size is not None and frame.shape[:2] != (self.size[1], self.size[0]):
            from PIL import Image

            frame = np.asarray(Image.fromarray(frame).resize(self.size))
        self.count += 1
        if not self.mp4:
            self.frames.append(frame)
            return
        if self.error is not None:
            return
        try:
            if self._writer is None:
                self._writer = _mp4_writer(self.path, self.fps)
            self._writer.append_data(frame)
        except VideoError:
            raise
        except Exception as exc:
            self._failed(exc)

    def close(self) -> None:
        """Write the video; a file that cannot be written is :attr:`error`, not raised
        (the run it records is kept), and leaves no partial file."""
        if self.mp4:
            writer, self._writer = self._writer, None
            if writer is not None:
                try:
                    writer.close()
                except Exception as exc:
                    self._failed(exc)
            return
        from PIL import Image

        from hpct.atomic import atomic_path

        if not self.frames:
            return
        images = [Image.fromarray(f) for f in self.frames]
        self.frames = []
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with atomic_path(self.path) as tmp:
                images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                               loop=0, duration=self.frame_ms, optimize=False)
        except OSError as exc:
            self._failed(exc)

    def _failed(self, exc: BaseException) -> None:
        why = getattr(exc, "strerror", None) or " ".join(str(exc).split())[:200] or \
            type(exc).__name__
        self.error = why
        if self._writer is not None:
            with contextlib.suppress(Exception):
                self._writer.close()
            self._writer = None
        if self.mp4:  # written in place as it was recorded: no partial file is left
            with contextlib.suppress(OSError):
                self.path.unlink()


GifRecorder = VideoRecorder  # the former name (GIF when the path ends in .gif)


def _mp4_writer(path: Path, fps: float) -> Any:
    try:
        import imageio.v2 as imageio
    except ImportError as exc:
        raise VideoError(MP4_HINT) from exc
    path.parent.mkdir(parents=True, exist_ok=True)
    # yuv420p plays in every browser; macro_block_size 16 pads odd sizes instead of failing
    return imageio.get_writer(str(path), format="FFMPEG", mode="I", fps=fps, codec="libx264",
                              pixelformat="yuv420p", quality=7, macro_block_size=16,
                              ffmpeg_log_level="error")


def markers_of(resolved: Any) -> list[tuple[int, str]]:
    """(reference index, signal) of every controller perceiving one signal with weight 1."""
    out = []
    index = 0
    for level in resolved.levels:
        for c in level.controllers:
            if len(c.perception) == 1 and next(iter(c.perception.values())) == 1.0:
                out.append((index, next(iter(c.perception))))
            index += 1
    return out


def read_frames(path: str | Path) -> tuple[np.ndarray, np.ndarray, int]:
    """(first frame, last frame, frame count) of a GIF or an MP4, decoded."""
    path = Path(path)
    if path.suffix.lower() == ".gif":
        from PIL import Image, ImageSequence

        with Image.open(path) as im:
            frames = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(im)]
        return frames[0], frames[-1], len(frames)
    import imageio.v2 as imageio

    reader: Any = imageio.get_reader(str(path), format="FFMPEG")
    try:
        first = last = None
        count = 0
        for frame in reader:
            if first is None:
                first = np.asarray(frame)
            last = np.asarray(frame)
            count += 1
    finally:
        reader.close()
    if first is None or last is None:
        raise VideoError(f"{path}: no frames")
    return first, last, count
