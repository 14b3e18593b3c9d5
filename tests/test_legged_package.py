"""The legged plant's package (issue 25): a terrain kind added from outside the package
(a registry call, and an installed package's entry point) runs on real pybullet; the
nested parameters, and an old flat name refused with one located line naming its place."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import hpct
from hpct.backends.legged import terrain
from hpct.backends.legged.body_urdf import UrdfBody
from hpct.backends.legged.params import MOVED, LeggedParams
from hpct.cli import app
from tests.conftest import CONFIGS, ROOT, console_script

LOCATED = re.compile(r"^[^:\n]+:\d+:\d+: ")

# a user's terrain module: a plane raised to `height` (what the test imports, and what the
# entry point test installs beside a dist-info)
PLATEAU = '''
from typing import Any, Literal

import numpy as np
from pydantic import Field

from hpct.backends.legged.terrain import Ground, TerrainParams


class PlateauGround(Ground):
    def __init__(self, client: Any, body: int, params: "Plateau") -> None:
        super().__init__(client, [body], params.friction)
        self.level = params.height

    def height_at(self, x: float, y: float, z_from: float) -> float:
        return self.level


class Plateau(TerrainParams):
    """Flat ground raised to `height`."""

    kind: Literal["plateau"] = Field("plateau", description="ground kind")
    height: float = Field(0.25, ge=0, description="height of the ground, m")

    def build(self, client: Any, rng: np.random.Generator) -> Ground:
        import pybullet

        shape = client.createCollisionShape(pybullet.GEOM_PLANE)
        body = int(client.createMultiBody(0, shape, -1, (0, 0, self.height)))
        return PlateauGround(client, body, self)
'''
SHORT = ["timing.duration=1.5", "disturbances=[]", "expect=[]"]


@pytest.fixture
def plateau(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> type[terrain.TerrainParams]:
    (tmp_path / "plateau_terrain.py").write_text(PLATEAU)
    monkeypatch.syspath_prepend(str(tmp_path))
    import plateau_terrain

    cls = plateau_terrain.Plateau
    terrain.register(cls)
    yield cls
    terrain.unregister("plateau")
    sys.modules.pop("plateau_terrain", None)


def test_a_registered_terrain_kind_runs(plateau: type[terrain.TerrainParams]) -> None:
    """The quadruped stands up on a plateau 25 cm high: the robot is spawned on it, and
    body.height is measured from it (the standing reference, 0.30 m, is reached)."""
    assert "plateau" in terrain.kinds()
    result = hpct.load(CONFIGS / "quadruped.yaml", overrides=[
        *SHORT, "plant.params.terrain={kind: plateau, height: 0.25}"]).run()
    m = result.metrics
    assert m["status"] == "ok" and not m["plant"]["fell"], m["plant"]
    assert m["plant"]["final_height"] == pytest.approx(0.30, abs=0.01)
    from hpct.backends.legged.plant import LeggedPlant

    plant = LeggedPlant(LeggedParams(terrain={"kind": "plateau", "height": 0.25}), 1 / 240)
    plant.reset(0)
    try:  # spawned on the plateau; body.height counts from it
        z, height = plant.read(("body.z", "body.height"))
        assert z - height == pytest.approx(0.25, abs=1e-12) and 0.1 < height < 0.3
    finally:
        plant.close()


def test_terrain_kind_errors_are_located(plateau: type[terrain.TerrainParams],
                                         tmp_path: Path) -> None:
    """An unknown kind, and a field another kind has: one located line each, exit 2."""
    from typer.testing import CliRunner

    for value, want in (("{kind: platau}", "plant.params.terrain.kind: unknown terrain kind "
                         "'platau' (did you mean 'plateau'?)"),
                        ("{kind: plateau, riser: 0.1}",
                         "plant.params.terrain.riser: no terrain parameter 'riser'")):
        res = CliRunner().invoke(app, ["validate", str(CONFIGS / "quadruped.yaml"),
                                       "--set", f"plant.params.terrain={value}"])
        lines = [ln for ln in res.output.splitlines() if ln.strip()]
        assert res.exit_code == 2 and len(lines) == 1, res.output
        assert want in lines[0], lines[0]
    with pytest.raises(terrain.InvalidTerrain, match="built-in kind"):
        terrain.register(type("Flat2", (terrain.Flat,), {}))


def test_an_entry_point_terrain_kind_runs(tmp_path: Path) -> None:
    """A package that names its terrain in the `hpct.terrains` entry point group (a
    dist-info as an installer writes it): a config uses the kind and runs."""
    (tmp_path / "plateau_terrain.py").write_text(PLATEAU)
    info = tmp_path / "plateau_terrain-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: plateau-terrain\n"
                                   "Version: 0.1\n")
    (info / "entry_points.txt").write_text(
        f"[{terrain.ENTRY_POINT_GROUP}]\nplateau = plateau_terrain:Plateau\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(tmp_path), str(ROOT), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep)}
    sets = [x for s in [*SHORT, "plant.params.terrain={kind: plateau, height: 0.1}"]
            for x in ("--set", s)]
    proc = subprocess.run([*console_script(), "run", str(CONFIGS / "quadruped.yaml"),
                           "--json", *sets], capture_output=True, text=True, env=env,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    m = json.loads(proc.stdout)
    assert not m["plant"]["fell"] and m["plant"]["final_height"] == pytest.approx(0.30,
                                                                                  abs=0.01)


def test_an_old_flat_name_names_its_new_place(tmp_path: Path) -> None:
    """In a file and with --set: one located line, exit 2, pointing at the old key."""
    from typer.testing import CliRunner

    text = (CONFIGS / "hexapod_stairs_up.yaml").read_text()
    old = text.replace("    terrain: {kind: stairs, riser: 0.04,",
                       "    stairs_riser: 0.04\n    terrain: {kind: stairs,")
    assert old != text
    path = tmp_path / "old.yaml"
    path.write_text(old)
    res = CliRunner().invoke(app, ["validate", str(path)])
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert res.exit_code == 2 and len(lines) == 1 and LOCATED.match(lines[0]), res.output
    line, col = (int(x) for x in lines[0].split(":")[1:3])
    assert old.splitlines()[line - 1][col - 1:].startswith("stairs_riser")
    assert lines[0].endswith("plant.params.stairs_riser: moved to plant.params.terrain.riser"
                             " (with terrain.kind: stairs)")
    res = CliRunner().invoke(app, ["validate", str(CONFIGS / "quadruped.yaml"),
                                   "--set", "plant.params.body_mass=9"])
    assert res.exit_code == 2
    assert res.output.strip() == ("--set:1:1: plant.params.body_mass: moved to "
                                  "plant.params.body.mass (from --set plant.params.body_mass=9)")
    res = CliRunner().invoke(app, ["validate", str(CONFIGS / "quadruped.yaml"),
                                   "--set", "plant.params.terrain=rough"])
    assert res.exit_code == 2 and "terrain: {kind: rough}" in res.output, res.output


@pytest.mark.parametrize("old", sorted(MOVED))
def test_every_old_name_has_a_new_place(old: str) -> None:
    """Each old flat name's new place is a parameter of that group (of the body or
    terrain kind it names)."""
    place = MOVED[old].split(" ")[0]
    group, name = place.split(".")
    params = LeggedParams(terrain={"kind": "rough" if old.startswith("rough_")
                                   else "stairs"})
    model = getattr(params, group)
    urdf = name in UrdfBody.model_fields and name not in type(params.body).model_fields
    fields = UrdfBody.model_fields if urdf else type(model).model_fields
    assert name in fields, (old, place)
