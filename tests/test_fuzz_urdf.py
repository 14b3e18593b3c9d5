"""Property-based fuzzing of URDF reading (issue 29, acceptance 2): random mutations of
the shipped models' URDF files (attribute values, removed, doubled and swapped elements)
never raise anything but a located refusal (``UrdfError`` from the reader, pydantic's
``ValidationError`` from the body's parameters), each naming the file, and none takes
longer than 10 s.

The CI profile runs 100 examples (fixed by ``derandomize``); ``HPCT_FUZZ_URDF_EXAMPLES=N``
runs N, ``HPCT_FUZZ_RANDOM=1`` draws new ones (docs/reliability.md has the long run).
"""

from __future__ import annotations

import itertools
import os
import re
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from hpct.backends.legged.body_urdf import UrdfBody
from hpct.backends.legged.urdf_model import SHIPPED, UrdfError, data_dir, load, resolve

pytestmark = pytest.mark.skipif(data_dir() is None, reason="pybullet_data not installed")

EXAMPLES = int(os.environ.get("HPCT_FUZZ_URDF_EXAMPLES", "100"))
SETTINGS = settings(deadline=None, derandomize=not os.environ.get("HPCT_FUZZ_RANDOM"),
                    database=None, max_examples=EXAMPLES,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])
MODELS = sorted(SHIPPED)
TEXTS = {m: Path(resolve(m)).read_text() if data_dir() else "" for m in MODELS}
ATTR = re.compile(r'(\w+)="([^"]*)"')
ELEMENT = re.compile(r"<(\w+)[^<>]*/>")
VALUES = st.one_of(
    st.sampled_from(["nan", "NaN", "inf", "-inf", "-1", "0", "1e308", "-1e308", "1e-320",
                     "", " ", "x", "1 2", "0 0 0", "nan 0 0", "1 1 1 1", "-0.1 0.2 0.3",
                     "package://a1/meshes/calf.obj", "meshes/none.obj", "../a1/trunk.obj",
                     "/etc/passwd", "revolute", "fixed", "continuous", "prismatic",
                     "FL_toe", "trunk", "base", "toe_fl"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.text(alphabet="0123456789.-e +nai", max_size=10),
)
NAMES = itertools.count()


def _mutate(text: str, data: st.DataObject) -> str:
    """One to four edits: an attribute's value replaced, an empty element removed or
    doubled, or two attribute values swapped."""
    for _ in range(data.draw(st.integers(1, 4), label="edits")):
        attrs = list(ATTR.finditer(text))
        kind = data.draw(st.sampled_from(["value", "value", "remove", "double", "swap"]))
        if kind in ("remove", "double"):
            els = list(ELEMENT.finditer(text))
            m = els[data.draw(st.integers(0, len(els) - 1))]
            new = "" if kind == "remove" else m.group(0) * 2
            text = text[:m.start()] + new + text[m.end():]
        elif kind == "swap":
            a, b = sorted(data.draw(st.lists(st.integers(0, len(attrs) - 1), min_size=2,
                                             max_size=2)))
            ma, mb = attrs[a], attrs[b]
            text = (text[:ma.start(2)] + mb.group(2) + text[ma.end(2):mb.start(2)]
                    + ma.group(2) + text[mb.end(2):])
        else:
            m = attrs[data.draw(st.integers(0, len(attrs) - 1))]
            text = text[:m.start(2)] + data.draw(VALUES) + text[m.end(2):]
    return text


@pytest.fixture(scope="module")
def folders(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A folder per model beside the model's own meshes (as Bullet finds them)."""
    out = {}
    for model in MODELS:
        folder = tmp_path_factory.mktemp(model)
        source = Path(resolve(model)).parent
        for entry in source.iterdir():
            if entry.is_dir() or entry.suffix == ".obj":
                (folder / entry.name).symlink_to(entry)
        out[model] = folder
    return out


@SETTINGS
@given(model=st.sampled_from(MODELS), data=st.data())
def test_mutated_urdfs_are_read_or_refused_in_one_line(folders: dict[str, Path],
                                                      model: str,
                                                      data: st.DataObject) -> None:
    path = folders[model] / f"fuzz{next(NAMES)}.urdf"  # a new name: no cached reading
    path.write_text(_mutate(TEXTS[model], data))
    started = time.perf_counter()
    try:
        try:
            load(str(path))
        except UrdfError as exc:
            message = str(exc)
            assert "\n" not in message and str(path) in message, message
        else:
            UrdfBody(urdf=str(path))
    except ValidationError as exc:
        for error in exc.errors():
            assert "\n" not in str(error["msg"]), error
    finally:
        path.unlink()
    assert time.perf_counter() - started < 10.0
