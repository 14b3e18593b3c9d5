"""The controller metric keys have one home, hpct/metrics.py: what a run reports under
``controllers.NAME`` is exactly what ``expect:`` accepts (hpct.config.semantic reads
``CONTROLLER_KEYS`` from the metrics module), so a metric added there needs no second edit."""

from __future__ import annotations

import numpy as np
import pytest

import hpct
from hpct.config.errors import ConfigError
from hpct.config.loader import load_config
from hpct.metrics import CONTROLLER_KEYS, all_controller_metrics, controller_metrics
from hpct.rollout import Rollout
from tests.conftest import CONFIGS

CONFIG = CONFIGS / "two_level.yaml"  # linear point mass: a 0.2 s run takes milliseconds


def _series() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.arange(200) * 0.01
    r = np.where(t >= 0.5, 1.0, 0.0)
    return t, 1.0 - np.exp(-t), r


def test_both_producers_report_exactly_the_keys() -> None:
    t, y, r = _series()
    one = controller_metrics(t, y, r, r, None)
    empty = controller_metrics(t[:0], y[:0], r[:0], r[:0], None)
    ro = Rollout.allocate(t.size, 0.01, [("top", ["a"])], ["u"])
    ro.perception[:, 0], ro.reference[:, 0] = y, r
    bulk = all_controller_metrics(ro, r[:, None], [None])["a"]
    assert tuple(one) == tuple(empty) == tuple(bulk) == CONTROLLER_KEYS
    assert bulk == one  # the same numbers from either


def _with_expectations(metrics: list[str]) -> str:
    lines = CONFIG.read_text().rstrip("\n").splitlines()
    lines += [f"  - {{metric: {m}, ne: -1.0}}" for m in metrics]
    return "\n".join(lines) + "\n"


def test_expect_accepts_every_key_a_run_reports() -> None:
    result = hpct.load(CONFIG, ["timing.duration=0.2"]).run()
    reported = result.metrics["controllers"]["x"]
    assert tuple(reported) == CONTROLLER_KEYS
    text = _with_expectations([f"controllers.x.{key}" for key in reported])
    _, resolved = load_config(CONFIG, text=text)  # raises if any key were refused
    assert len(resolved.model.expect) == 3 + len(CONTROLLER_KEYS)


def test_expect_refuses_a_key_no_run_reports() -> None:
    with pytest.raises(ConfigError) as info:
        load_config(CONFIG, text=_with_expectations(["controllers.x.rms_err"]))
    (problem,) = info.value.problems
    assert problem.message.startswith("controllers have no metric 'rms_err' "
                                      "(did you mean 'rms_error'?); keys: rms_error, ")


def test_expect_accepts_every_top_level_key_a_run_reports() -> None:
    """The top-level keys (hpct.config.claims.TOP_KEYS) are written by hpct.experiment, a
    layer above the config: this ties them one way, every scalar a run reports (but its
    ``name``) is accepted; ``diverged_at``, ``interrupted_at`` and ``reason`` appear only
    in runs that end early."""
    from hpct.config.claims import TOP_KEYS

    metrics = hpct.load(CONFIG, ["timing.duration=0.2"]).run().metrics
    scalars = {k for k, v in metrics.items() if not isinstance(v, dict | list)} - {"name"}
    assert scalars <= set(TOP_KEYS), scalars - set(TOP_KEYS)
    assert {"status", "sim_time", "steps", "seed", "passed"} <= scalars
