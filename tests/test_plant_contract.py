"""The plant contract of docs/plants.md, checked for every registered plant.

The tests are parametrised over ``registry.all_specs()``, so a new plant (built in, or
from an ``hpct.plants`` entry point) is checked with no edit here. Each ``check_*``
function raises AssertionError when a plant breaks the contract; the deliberately broken
plants at the end show that the metric-key and jacobian checks catch a fault.
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from hpct.backends import registry
from hpct.backends.base import Disturbance, Plant, PlantError, PlantSpec
from hpct.backends.linear import POINT_MASS, PointMass
from hpct.backends.pymunk_arm import SPEC as ARM
from hpct.backends.pymunk_arm import Arm
from tests.conftest import ROOT

SPECS = registry.all_specs()
IDS = [s.key for s in SPECS]
# plants buildable from their default parameters; a gymnasium env's names come from its
# config (tests/test_gymnasium.py checks that plant with configured parameters)
BUILT = [s for s in SPECS if s.backend != "gymnasium"]
BUILT_IDS = [s.key for s in BUILT]
TICKS = 20  # control ticks per check
SUBSTEPS = 4  # physics steps per control tick
SEED = 7
FD_STEP = 1e-6  # rad or m: central differences are then good to ~1e-10
JACOBIAN_TOL = 1e-6


def build(spec: PlantSpec[Any], seed: int = SEED) -> Plant[Any]:
    plant = registry.make_plant(spec, spec.params(), spec.default_physics_dt or 0.001)
    plant.reset(seed)
    return plant


def run_ticks(plant: Plant[Any], ticks: int = TICKS) -> None:
    for _ in range(ticks):
        for _ in range(SUBSTEPS):
            plant.step()
        plant.after_tick()


def signals_of(plant: Plant[Any]) -> np.ndarray:
    return plant.read(plant.interface.signals)


def assert_finite(plant: Plant[Any], when: str) -> None:
    values = signals_of(plant)
    bad = [n for n, v in zip(plant.interface.signals, values, strict=True) if not np.isfinite(v)]
    assert not bad, f"{plant.spec.key}: non-finite {bad} {when}"


# ------------------------------------------------------------------ the checks


IMPORTS_SCRIPT = """
import json, os, sys
from importlib.metadata import entry_points
from hpct.backends import registry
plugins = {ep.value.split(".")[0].split(":")[0] for ep in entry_points(group="hpct.plants")}
out = {}
for key in sys.argv[1:]:
    read, write = os.pipe()
    if os.fork() == 0:  # a child per plant: each starts from the same modules
        before = set(sys.modules)
        spec = registry.get_spec(*key.split(":"))
        spec.describe(spec.params())
        new = {m.split(".")[0] for m in set(sys.modules) - before}
        new -= {m.split(".")[0] for m in before} | set(sys.stdlib_module_names)
        new -= {"hpct", spec.describe.__module__.split(".")[0], *plugins}
        os.write(write, json.dumps(sorted(new)).encode())
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as pipe:
        out[key] = json.loads(pipe.read() or '["(child failed)"]')
    os.wait()
print(json.dumps(out))
"""


def engine_imports(specs: list[PlantSpec[Any]]) -> dict[str, list[str]]:
    """For each spec, the third-party packages that looking it up and describing its
    default parameters imports, beyond what hpct's registry needs (numpy, pydantic) and
    the plant's own package: one fresh interpreter, a forked child per plant."""
    proc = subprocess.run([sys.executable, "-c", IMPORTS_SCRIPT, *(s.key for s in specs)],
                          capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    found: dict[str, list[str]] = json.loads(proc.stdout)
    return found


@pytest.fixture(scope="module")
def describe_imports() -> dict[str, list[str]]:
    return engine_imports(SPECS)


def check_deterministic(spec: PlantSpec[Any]) -> None:
    """Two plants, same seed, same commands: bit-identical signals after reset and steps."""
    a, b = build(spec), build(spec)
    try:
        assert np.array_equal(signals_of(a), signals_of(b)), f"{spec.key}: reset differs"
        command = np.full(len(a.interface.actuators), 0.1)
        for plant in (a, b):
            plant.write(plant.interface.actuators, command)
            run_ticks(plant)
        assert np.array_equal(signals_of(a), signals_of(b)), f"{spec.key}: steps differ"
        assert json.dumps(a.metrics(), sort_keys=True) == json.dumps(b.metrics(), sort_keys=True)
    finally:
        a.close()
        b.close()


def check_signals_finite(spec: PlantSpec[Any]) -> None:
    """Every declared signal (and recorded signal) is readable and finite after reset and
    after steps; readable names one at a time give the same values as all at once."""
    plant = build(spec)
    try:
        iface = plant.interface
        assert len(set(iface.signals)) == len(iface.signals), f"{spec.key}: repeated signals"
        assert_finite(plant, "after reset")
        run_ticks(plant)
        assert_finite(plant, "after steps")
        together = signals_of(plant)
        alone = np.array([plant.read((name,))[0] for name in iface.signals])
        assert np.array_equal(together, alone), f"{spec.key}: read depends on the tuple"
        records = tuple(getattr(iface, "records", ()))
        if records:
            assert np.all(np.isfinite(plant.read(records))), f"{spec.key}: records"
    finally:
        plant.close()


def check_actuators(spec: PlantSpec[Any]) -> None:
    """Every declared actuator can be written, alone and all together, and acts: a
    command of 1 on it alone changes some signal against a plant left at zero."""
    iface = spec.describe(spec.params())
    still = build(spec)
    run_ticks(still, 5)
    baseline = signals_of(still)
    still.close()
    for name in iface.actuators:
        plant = build(spec)
        try:
            plant.write(iface.actuators, np.zeros(len(iface.actuators)))
            plant.write((name,), np.array([1.0]))
            run_ticks(plant, 5)
            assert_finite(plant, f"after writing {name}")
            assert not np.array_equal(signals_of(plant), baseline), f"{name} does nothing"
        finally:
            plant.close()


def check_disturbances(spec: PlantSpec[Any]) -> None:
    """Every declared disturbance kind and target is accepted with its declared size (and
    the plant stays finite); an undeclared kind is a PlantError."""
    declared = spec.describe(spec.params()).disturbances
    for kind, targets in declared.items():
        for target, size in targets.items():
            plant = build(spec)
            try:
                run_ticks(plant, 2)
                plant.disturb(Disturbance(kind, target, np.full(size, 0.01)))
                run_ticks(plant, 2)
                if kind == "force":  # zeros release a held force
                    plant.disturb(Disturbance(kind, target, np.zeros(size)))
                    run_ticks(plant, 1)
                assert_finite(plant, f"after {kind} on {target}")
            finally:
                plant.close()
    target, size = next(((t, n) for ts in declared.values() for t, n in ts.items()), ("", 1))
    plant = build(spec)
    try:
        with pytest.raises(PlantError):
            plant.disturb(Disturbance("no_such_kind", target, np.zeros(size)))
    finally:
        plant.close()


def _task_trace(plant: Plant[Any], ticks: int) -> Any:
    """A TaskTrace (the task-metric seam, where it exists) of a run without references."""
    from hpct.backends import base

    iface = plant.interface
    records = tuple(getattr(iface, "records", ()))
    time, rows = [], []
    for _ in range(ticks):
        time.append(plant.time)
        rows.append(plant.read(records) if records else np.zeros(0))
        run_ticks(plant, 1)
    values = np.array(rows).reshape(ticks, len(records))
    known = {
        "time": np.array(time),
        "signals": {n: values[:, i] for i, n in enumerate(records)},
        "references": {},
        "controllers": {},
        "commands": {a: np.zeros(ticks) for a in iface.actuators},
        "params": plant.params,
        "control_dt": SUBSTEPS * plant.physics_dt,
    }
    fields = {f.name for f in dataclasses.fields(base.TaskTrace)}
    assert fields <= set(known), f"TaskTrace has fields this test does not know: {fields}"
    return base.TaskTrace(**{k: v for k, v in known.items() if k in fields})


def check_metrics(spec: PlantSpec[Any]) -> None:
    """metrics() returns exactly interface.metrics, JSON-serialisable; where the spec has
    task metrics, they return exactly interface.task_metrics."""
    plant = build(spec)
    try:
        run_ticks(plant)
        iface = plant.interface
        got = plant.metrics()
        assert set(got) == set(iface.metrics), (
            f"{spec.key}: metrics() keys differ from the interface: undeclared "
            f"{sorted(set(got) - set(iface.metrics))}, missing "
            f"{sorted(set(iface.metrics) - set(got))}"
        )
        json.dumps(got)
        task = getattr(spec, "task_metrics", None)
        if task is not None:
            declared = set(getattr(iface, "task_metrics", ()))
            values = task(_task_trace(plant, TICKS))
            assert set(values) == declared, (
                f"{spec.key}: task_metrics keys {sorted(values)} != declared {sorted(declared)}"
            )
            json.dumps(values)
    finally:
        plant.close()


def check_jacobian(spec: PlantSpec[Any]) -> None:
    """Where the interface lists kinematics: jacobian(kinematics, joints) matches central
    finite differences of kinematics_at to JACOBIAN_TOL, also for a reordered subset."""
    plant = build(spec)
    try:
        iface = plant.interface
        if not iface.kinematics:
            with pytest.raises(PlantError):
                plant.jacobian(iface.readable[:1], iface.joints[:1])
            return
        assert iface.joints, f"{spec.key}: kinematics without joints"
        assert set(iface.joint_rates) <= set(iface.readable), f"{spec.key}: joint_rates"
        command = np.full(len(iface.actuators), 0.1)
        plant.write(iface.actuators, command)
        run_ticks(plant, 5)
        names, joints = iface.kinematics, iface.joints
        jac = plant.jacobian(names, joints)
        assert jac.shape == (len(names), len(joints)), f"{spec.key}: jacobian shape"
        at_zero = plant.kinematics_at(names, np.zeros(len(joints)))
        assert at_zero.shape == (len(names),) and np.all(np.isfinite(at_zero))
        fd = np.empty_like(jac)
        for j in range(len(joints)):
            step = np.zeros(len(joints))
            step[j] = FD_STEP
            fd[:, j] = (plant.kinematics_at(names, step)
                        - plant.kinematics_at(names, -step)) / (2 * FD_STEP)
        worst = np.unravel_index(np.argmax(np.abs(jac - fd)), jac.shape)
        assert np.allclose(jac, fd, rtol=0.0, atol=JACOBIAN_TOL), (
            f"{spec.key}: d {names[worst[0]]} / d {joints[worst[1]]} = {jac[worst]:.9g}, "
            f"finite differences {fd[worst]:.9g}"
        )
        rows, cols = list(range(len(names)))[::-2], list(range(len(joints)))[::-1]
        part = plant.jacobian([names[i] for i in rows], [joints[j] for j in cols])
        assert np.array_equal(part, jac[np.ix_(rows, cols)]), f"{spec.key}: reordered jacobian"
    finally:
        plant.close()


# ------------------------------------------------------------------ every registered plant


def test_every_builtin_plant_is_covered() -> None:
    assert {"linear:point_mass", "pymunk:arm", "pybullet:legged"} <= set(IDS)


@pytest.mark.parametrize("spec", SPECS, ids=IDS)
def test_describe_imports_no_engine(spec: PlantSpec[Any],
                                    describe_imports: dict[str, list[str]]) -> None:
    assert describe_imports[spec.key] == [], f"{spec.key}: describe imported an engine"


@pytest.mark.parametrize("spec", BUILT, ids=BUILT_IDS)
def test_reset_with_a_seed_is_deterministic(spec: PlantSpec[Any]) -> None:
    check_deterministic(spec)


@pytest.mark.parametrize("spec", BUILT, ids=BUILT_IDS)
def test_signals_are_finite(spec: PlantSpec[Any]) -> None:
    check_signals_finite(spec)


@pytest.mark.parametrize("spec", BUILT, ids=BUILT_IDS)
def test_actuators_can_be_written(spec: PlantSpec[Any]) -> None:
    check_actuators(spec)


@pytest.mark.parametrize("spec", BUILT, ids=BUILT_IDS)
def test_disturbances_are_accepted(spec: PlantSpec[Any]) -> None:
    check_disturbances(spec)


@pytest.mark.parametrize("spec", BUILT, ids=BUILT_IDS)
def test_metrics_are_the_declared_keys(spec: PlantSpec[Any]) -> None:
    check_metrics(spec)


@pytest.mark.parametrize("spec", BUILT, ids=BUILT_IDS)
def test_jacobian_matches_finite_differences(spec: PlantSpec[Any]) -> None:
    check_jacobian(spec)


# ------------------------------------------------------------------ broken plants are caught


class UndeclaredMetric(PointMass):
    """A point mass whose metrics() gains a key its interface does not declare."""

    def metrics(self) -> dict[str, Any]:
        return {**super().metrics(), "peak_jerk": 0.0}


class WrongJacobian(Arm):
    """The backhoe with a sign error in the bucket joint's jacobian column."""

    def jacobian(self, perceptions: Any, wrt: Any) -> np.ndarray:
        out = super().jacobian(perceptions, wrt).copy()
        out[:, [w == "joint3.angle" for w in wrt]] *= -1.0
        return out


def _broken(spec: PlantSpec[Any], model: str, cls: type) -> PlantSpec[Any]:
    return dataclasses.replace(spec, backend="broken", model=model,
                               factory=f"{__name__}:{cls.__qualname__}")


@pytest.fixture
def broken() -> Iterator[dict[str, PlantSpec[Any]]]:
    specs = {"metric": _broken(POINT_MASS, "metric_key", UndeclaredMetric),
             "jacobian": _broken(ARM, "jacobian", WrongJacobian)}
    for spec in specs.values():
        registry.register(spec)
    try:
        yield specs
    finally:
        for spec in specs.values():
            registry.unregister(spec.backend, spec.model)


def test_an_undeclared_metric_key_fails_the_contract(broken: dict[str, PlantSpec[Any]]) -> None:
    spec = broken["metric"]
    assert spec in registry.all_specs()
    with pytest.raises(AssertionError, match=r"undeclared \['peak_jerk'\]"):
        check_metrics(spec)
    check_jacobian(spec)  # the rest of the contract still holds


def test_a_wrong_jacobian_fails_the_contract(broken: dict[str, PlantSpec[Any]]) -> None:
    spec = broken["jacobian"]
    with pytest.raises(AssertionError, match=r"joint3\.angle"):
        check_jacobian(spec)
    check_metrics(spec)


def test_registry_rejects_a_bad_spec_when_registering() -> None:
    with pytest.raises(registry.InvalidPlant, match="is a built-in plant"):
        registry.register(POINT_MASS)
    bad_factory = dataclasses.replace(POINT_MASS, backend="broken", model="factory",
                                      factory="hpct.backends.linear:NoSuchClass")
    with pytest.raises(registry.InvalidPlant, match="NoSuchClass"):
        registry.register(bad_factory)
    no_module = dataclasses.replace(bad_factory, factory="no_such_module:Plant")
    with pytest.raises(registry.InvalidPlant, match="no_such_module"):
        registry.register(no_module)
    assert "broken" not in registry.backends()


def test_a_class_without_a_registered_spec_says_so() -> None:
    class Unregistered(PointMass):
        pass

    # built directly, a subclass does not take its parent's spec (whose factory names the
    # parent); through the registry it takes the spec it is built for
    with pytest.raises(PlantError, match="Unregistered has no spec of its own"):
        Unregistered(POINT_MASS.params(), 0.001)
    assert Unregistered(POINT_MASS.params(), 0.001, spec=POINT_MASS).spec is POINT_MASS
