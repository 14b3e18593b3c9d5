"""Every shipped config is an executable claim, and a reproducible one.

Each config in configs/ is run in full, twice: its `expect:` claims must all hold (what
`hpct run` checks for its exit code), and the second run must give exactly the same
metrics (but wall time) and the same rollout.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hpct
from tests.conftest import CONFIGS


def _run(path: Path, seed: int | None = None, overrides: list[str] | None = None) -> tuple:
    result = hpct.load(path, overrides=overrides, seed=seed).run()
    metrics = {k: v for k, v in result.metrics.items() if k != "wall_time"}
    return result, metrics


@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.yaml")), ids=lambda p: p.stem)
def test_claims_hold_and_repeat_exactly(path: Path) -> None:
    first, metrics_a = _run(path)
    failed = [e["claim"] for e in first.metrics["expectations"] if not e["passed"]]
    assert first.status == "ok" and not failed, failed
    assert first.metrics["expectations"], "a shipped config states its claims"
    second, metrics_b = _run(path)
    assert metrics_a == metrics_b
    for name in ("perception", "reference", "output", "command"):
        assert np.array_equal(getattr(first.rollout, name), getattr(second.rollout, name),
                              equal_nan=True)


def test_seed_reaches_the_noise_stream(tmp_path: Path) -> None:
    """Different seeds draw different linkage noise (the seed is really used)."""
    text = (CONFIGS / "two_leg.yaml").read_text().replace(
        "        pitch: {x_rate: -1.0, y_rate: 1.0}\n",
        "        pitch: {x_rate: -1.0, y_rate: 1.0}\n      noise: {scale: 0.3}\n")
    path = tmp_path / "noisy.yaml"
    path.write_text(text)
    short = ["timing.duration=3"]
    _, a = _run(path, seed=1, overrides=short)
    _, b = _run(path, seed=2, overrides=short)
    _, c = _run(path, seed=1, overrides=short)
    assert a["controllers"] != b["controllers"]
    assert a == c
