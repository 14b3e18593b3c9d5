"""Reference signals: steps, waypoints, sine and the operator's eased moves."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import TypeAdapter, ValidationError

from hpct.config.models import Reference
from hpct.signals import evaluate

parse = TypeAdapter(Reference).validate_python


def test_steps_land_on_their_tick() -> None:
    ref = parse({"steps": [[1.0, 2.0], [2.0, -1.0]], "initial": 0.5})
    assert evaluate(ref, np.array([0.0, 0.999, 1.0, 1.5, 2.0, 9.0])).tolist() == \
        [0.5, 0.5, 2.0, 2.0, -1.0, -1.0]


def test_sine_holds_its_start_value_before_start() -> None:
    ref = parse({"sine": {"amplitude": 2.0, "period": 4.0, "offset": 1.0, "start": 1.0}})
    assert evaluate(ref, np.array([0.0, 1.0, 2.0])) == pytest.approx([1.0, 1.0, 3.0])


def test_move_speed_profile() -> None:
    ref = parse({"move": {"start": 3.0, "from": 2.3, "to": 4.3, "speed": 0.25, "ease": 1.5}})
    t = np.linspace(0.0, 14.0, 140001)
    x = evaluate(ref, t)
    v = np.gradient(x, t)
    assert x[t <= 3.0] == pytest.approx(2.3) and x[t >= 12.5] == pytest.approx(4.3)
    assert v.max() == pytest.approx(0.25, rel=1e-6)  # cruises at the set speed
    assert np.all(v >= -1e-9)  # never backwards
    assert np.max(np.abs(np.diff(v))) < 1e-4  # no jump in speed: eased in and out
    # distance covered while easing in: speed * ease / 2
    assert evaluate(ref, np.array([4.5]))[0] == pytest.approx(2.3 + 0.25 * 1.5 / 2)


def test_moves_in_sequence_and_downwards() -> None:
    ref = parse({"move": [{"start": 1, "from": 1, "to": -1, "speed": 0.5},
                          {"start": 6, "from": -1, "to": 0, "speed": 1.0}]})
    assert evaluate(ref, np.array([0, 1, 2, 5, 5.9, 6.5, 8])).tolist() == \
        pytest.approx([1, 1, 0.5, -1, -1, -0.5, 0])


@pytest.mark.parametrize("bad, message", [
    ({"move": [{"start": 0, "from": 0, "to": 1, "speed": 1},
               {"start": 0.5, "from": 1, "to": 0, "speed": 1}]}, "overlaps"),
    ({"move": [{"start": 0, "from": 0, "to": 1, "speed": 1},
               {"start": 2, "from": 0, "to": 2, "speed": 1}]}, "begins at"),
    ({"move": {"start": 0, "from": 0, "to": 1, "speed": 1, "ease": 2}}, "too long"),
    ({"move": {"start": 0, "from": 0, "to": 1, "speed": 0}}, "greater than 0"),
])
def test_bad_moves_are_rejected(bad: dict, message: str) -> None:
    with pytest.raises(ValidationError, match=message):
        parse(bad)
