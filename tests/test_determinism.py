"""Same config and seed, same numbers: every shipped config, run twice.

Runs are capped at 2 s of simulated time to keep the suite fast; the check is exact
equality of every metric (but wall time) and of the whole rollout.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

import hpct
from tests.conftest import CONFIGS

CAP = 2.0


def _capped(path: Path) -> list[str]:
    """Overrides that shorten the run to CAP and keep the disturbances that fall in it."""
    raw = yaml.safe_load(path.read_text())
    duration = min(float(raw["timing"]["duration"]), CAP)
    kept = [d for d in raw.get("disturbances", [])
            if (d.get("at") if d.get("at") is not None else d["random"].get("start", 0.0))
            <= duration]
    return [f"timing.duration={duration}", f"disturbances={json.dumps(kept)}"]


def _run(path: Path, seed: int | None = None) -> tuple[dict, object]:
    experiment = hpct.load(path, overrides=_capped(path), seed=seed)
    result = experiment.run()
    metrics = {k: v for k, v in result.metrics.items() if k != "wall_time"}
    return metrics, result.rollout


@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.yaml")), ids=lambda p: p.stem)
def test_same_seed_same_numbers(path: Path) -> None:
    first, roll_a = _run(path)
    second, roll_b = _run(path)
    assert first == second
    for name in ("perception", "reference", "output", "command"):
        assert np.array_equal(getattr(roll_a, name), getattr(roll_b, name), equal_nan=True)


def test_seed_reaches_the_noise_stream(tmp_path: Path) -> None:
    """Different seeds draw different linkage noise (the seed is really used)."""
    text = (CONFIGS / "two_leg.yaml").read_text().replace(
        "        pitch: {x_rate: -1.0, y_rate: 1.0}\n",
        "        pitch: {x_rate: -1.0, y_rate: 1.0}\n      noise: {scale: 0.3}\n")
    path = tmp_path / "noisy.yaml"
    path.write_text(text)
    a, _ = _run(path, seed=1)
    b, _ = _run(path, seed=2)
    c, _ = _run(path, seed=1)
    assert a["controllers"] != b["controllers"]
    assert a == c
