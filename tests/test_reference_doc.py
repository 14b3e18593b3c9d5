"""docs/reference.md is generated from the code (docs/scripts/reference.py) and current."""

from __future__ import annotations

import importlib.util

from tests.conftest import ROOT


def _script():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("reference", ROOT / "docs/scripts/reference.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_reference_is_current() -> None:
    """Fails when a config model, a plant, a gait or linkage pattern or a terrain kind
    changed and `python docs/scripts/reference.py` was not run."""
    script = _script()
    assert script.main(["--check"]) == 0, "run: python docs/scripts/reference.py"


def test_every_config_key_is_described() -> None:
    """The field's description is the only text: a key without one is fixed at the field."""
    text = (ROOT / "docs" / "reference.md").read_text()
    section = text.split("## Config keys", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| `")]
    assert len(rows) > 100
    bare = [row.split("|")[1].strip() for row in rows if row.rstrip().endswith("|  |")]
    assert not bare, bare


def test_the_reference_names_every_plant_and_gait_pattern() -> None:
    from hpct.backends import registry
    from hpct.control.gait import patterns

    text = (ROOT / "docs" / "reference.md").read_text()
    for spec in registry.all_specs():
        if spec.factory.startswith("hpct."):
            assert f"### `{spec.key}`" in text, spec.key
    for name in patterns.names():
        assert f"| `{name}` |" in text, name
