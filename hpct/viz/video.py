"""Animated GIFs of a run from the plant's ``render()`` frames (Pillow, no ffmpeg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


class GifRecorder:
    """Collects a frame every ``every`` control ticks and writes them as one GIF."""

    def __init__(self, path: str | Path, fps: float, control_dt: float) -> None:
        self.path = Path(path)
        self.fps = fps
        self.every = max(1, round(1.0 / (fps * control_dt)))
        self.frame_ms = max(10, round(1000.0 * self.every * control_dt))  # real time
        self.frames: list[np.ndarray] = []

    def add(self, frame: np.ndarray) -> None:
        self.frames.append(np.asarray(frame, dtype=np.uint8))

    def close(self) -> None:
        from PIL import Image

        if not self.frames:
            return
        images = [Image.fromarray(f[..., :3]) for f in self.frames]
        self.path.parent.mkdir(parents=True, exist_ok=True)
        images[0].save(self.path, save_all=True, append_images=images[1:], loop=0,
                       duration=self.frame_ms, optimize=True)
