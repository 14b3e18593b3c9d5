"""One run: config -> plant + hierarchy -> control loop -> rollout and metrics.

The loop per control tick: deliver due disturbances, read the plant's base signals (and
the signals its task metrics need, ``interface.records``, in the same read), tick the
hierarchy, write the actuators, step the physics ``control_dt / physics_dt`` times, let
the plant check its bounds. A divergence, an error raised mid-run (``status: error``, with
the reason and the time) and Ctrl-C each end the run as a result, not a crash. After the
run the plant's task metrics are computed from the recording over the config's
``metrics.plant_window`` and over each ``expect:`` window.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hpct.backends.base import Disturbance, Plant, Window
from hpct.backends.registry import make_plant
from hpct.config.errors import ConfigError, Problem
from hpct.config.limits import MAX_SEED
from hpct.config.loader import load_config
from hpct.config.models import DisturbanceConfig, ExperimentConfig
from hpct.config.models import Linkage as LinkageConfig
from hpct.config.semantic import LevelSpec, Resolved
from hpct.control.bank import ControllerBank, Gains
from hpct.control.gait import GaitSequencer
from hpct.control.hierarchy import PARAMS, EntryDrive, Hierarchy, Level, ParamDrive, RoleSwitch
from hpct.control.legged_pattern import LEG_RE
from hpct.control.linkage import (
    JacobianLinkage,
    Linkage,
    Noise,
    NoiseSpec,
    PartialJacobianLinkage,
    StaticLinkage,
    VelocityLinkage,
)
from hpct.control.perception import RateBlend
from hpct.control.sequence import SequenceBank
from hpct.metrics import (
    all_controller_metrics,
    check,
    describe,
    lookup,
    task_metrics,
    task_trace,
)
from hpct.plain import plain
from hpct.rollout import Rollout
from hpct.signals import evaluate
from hpct.simulation import FINISHED, Progress, Result, Simulation, Streams

__all__ = ["FINISHED", "ConfigLike", "Experiment", "Progress", "Result", "Simulation", "Streams",
           "experiment_of", "load"]


@dataclass
class Experiment:
    """A validated config (``resolved``) with the seed of its run: what :func:`load`
    returns; :meth:`run` simulates it to the end, :class:`hpct.simulation.Simulation`
    steps it by hand."""

    resolved: Resolved
    seed: int
    gui: bool = False
    base_signals: tuple[str, ...] = field(init=False)
    read_signals: tuple[str, ...] = field(init=False)  # base, then the other records
    _record_index: np.ndarray = field(init=False, repr=False)  # records in read_signals

    def __post_init__(self) -> None:
        names: list[str] = []
        for level in self.resolved.levels:
            for c in level.controllers:
                names.extend(s for s in c.perception if s not in names)
        for level in self.resolved.levels:  # after every perception: those keep their places
            names.extend(c.rate_of for c in level.controllers
                         if c.rate_of is not None and c.rate_of not in names)
        self.base_signals = tuple(names)
        records = self.resolved.interface.records
        self.read_signals = self.base_signals + tuple(s for s in records if s not in names)
        self._record_index = np.array([self.read_signals.index(s) for s in records], dtype=int)

    @property
    def name(self) -> str:
        return self.resolved.model.name

    @property
    def model(self) -> Any:
        return self.resolved.model

    # ------------------------------------------------------------------ building

    def build_plant(self) -> Plant:
        r = self.resolved
        return make_plant(r.spec, r.params, r.physics_dt, gui=self.gui)

    def build_hierarchy(self, plant: Plant | None, noise_rng: np.random.Generator) -> Hierarchy:
        r = self.resolved
        column = {s: i for i, s in enumerate(self.base_signals)}
        levels: list[Level] = []
        start = 0
        for li, spec in enumerate(r.levels):
            n = len(spec.controllers)
            perception = np.zeros((n, len(self.base_signals)))
            for i, c in enumerate(spec.controllers):
                for s, w in c.perception.items():
                    perception[i, column[s]] += w
            bank = _bank(spec, r.control_dt)
            linkage = None
            if li > 0:
                linkage = self._linkage(li, plant, noise_rng)
            levels.append(Level(spec.name, bank, perception, linkage, slice(start, start + n),
                                blend=self._blend(spec, column)))
            start += n
        self._wire_drives(levels)
        self._wire_gaits(levels)
        bottom = r.levels[-1]
        order = {c.actuator: i for i, c in enumerate(bottom.controllers)}
        index = np.array([order[a] for a in self.actuators], dtype=int)
        return Hierarchy(levels, index)

    def _blend(self, spec: LevelSpec, column: dict[str, int]) -> RateBlend | None:
        """The level's rate blends (``rate_of``), None if it has none."""
        if not any(c.rate_of for c in spec.controllers):
            return None
        rows = np.zeros((len(spec.controllers), len(column)))
        for i, c in enumerate(spec.controllers):
            if c.rate_of is not None:
                rows[i, column[c.rate_of]] = 1.0
        tau = np.array([c.rate_blend if c.rate_of else 0.0 for c in spec.controllers])
        return RateBlend(rows, tau, self.resolved.control_dt)

    @property
    def actuators(self) -> list[str]:
        return [c.actuator for c in self.resolved.levels[-1].controllers if c.actuator]

    def _linkage(self, li: int, plant: Plant | None, rng: np.random.Generator) -> Linkage:
        r = self.resolved
        upper, lower = r.levels[li - 1], r.levels[li]
        config = lower.linkage
        assert config is not None
        shape = (len(upper.controllers), len(lower.controllers))
        noise = None
        if config.noise is not None:
            noise = Noise(NoiseSpec(**config.noise.model_dump()), shape, rng)
        if config.kind != "jacobian" and not lower.jacobian_rows and not lower.velocity_rows:
            assert lower.matrix is not None
            return StaticLinkage(lower.matrix, noise)
        if plant is None:
            raise ValueError("a jacobian linkage needs the plant")
        joint_of = dict(zip(r.interface.joint_rates, r.interface.joints, strict=True))
        joints = [joint_of[next(iter(c.perception))] for c in lower.controllers]
        if config.kind == "jacobian":
            return self._jacobian(plant, upper, list(range(shape[0])), joints, config, noise)
        parts: list[tuple[list[int], JacobianLinkage | VelocityLinkage]] = []
        if lower.jacobian_rows:
            parts.append((lower.jacobian_rows, self._jacobian(
                plant, upper, lower.jacobian_rows, joints, config, None)))
        if lower.velocity_rows:
            perceptions = [next(iter(upper.controllers[i].perception))
                           for i in lower.velocity_rows]
            parts.append((lower.velocity_rows, VelocityLinkage(
                plant.body_rates, perceptions, joints, config.update_every,
                config.velocity_damping)))
        assert lower.matrix is not None
        static = StaticLinkage(lower.matrix, noise).matrix
        return PartialJacobianLinkage(static, *parts[0], *parts[1:])

    @staticmethod
    def _jacobian(plant: Plant, upper: LevelSpec, rows: list[int], joints: list[str],
                  config: LinkageConfig, noise: Noise | None) -> JacobianLinkage:
        """The jacobian linkage of ``upper``'s controllers ``rows`` (their perceptions as
        weights over the kinematic names they use) over the joints ``joints``."""
        uppers = [upper.controllers[i] for i in rows]
        base: list[str] = []
        for c in uppers:
            base.extend(s for s in c.perception if s not in base)
        weights = np.zeros((len(uppers), len(base)))
        for i, c in enumerate(uppers):
            for s, w in c.perception.items():
                weights[i, base.index(s)] += w
        return JacobianLinkage(plant.jacobian, base, weights, joints, config.update_every,
                               config.normalize, config.frozen, noise)

    def _wire_gaits(self, levels: list[Level]) -> None:
        """A gait level's stance outputs switch the linkage two levels below it."""
        specs = self.resolved.levels
        for li, spec in enumerate(specs):
            if spec.gait is None or li + 2 >= len(specs):
                continue
            names = spec.names
            legs_of = []
            for c in specs[li + 2].controllers:
                m = LEG_RE.search(next(iter(c.perception)))
                legs_of.append(names.index(f"leg{m.group(1)}_stance") if m else -1)
            rows = specs[li + 2].jacobian_rows  # the foot rows; the others act in support
            support = np.array([i not in rows
                                for i in range(len(specs[li + 1].controllers))])[:, None]
            levels[li + 2].role_switch = RoleSwitch(np.array(legs_of), support)

    def _wire_drives(self, levels: list[Level]) -> None:
        specs = self.resolved.levels
        for li, spec in enumerate(specs):
            for ci, c in enumerate(spec.controllers):
                for d in c.drives:
                    if d.param == "linkage":
                        levels[li + 2].entry_drives.append(
                            EntryDrive(d.entry[0], d.entry[1], ci, d.gain, d.mode))
                        continue
                    below = levels[li + 1]
                    drive = below.drives.get(d.param)
                    if drive is None:
                        size = (below.size, levels[li].size)
                        drive = ParamDrive(np.zeros(size), np.zeros(size),
                                           np.zeros(below.size, dtype=bool))
                        below.drives[d.param] = drive
                    if d.mode == "set":
                        drive.set_[d.controller, ci] += d.gain
                        drive.set_mask[d.controller] = True
                    else:
                        drive.add[d.controller, ci] += d.gain
        for level in levels:  # a fixed order keeps runs reproducible
            level.drives = {p: level.drives[p] for p in PARAMS if p in level.drives}

    # ------------------------------------------------------------------ running

    def reference_table(self, times: np.ndarray) -> np.ndarray:
        names = [c.name for lv in self.resolved.levels for c in lv.controllers]
        table = np.zeros((times.size, len(names)))
        for name, ref in self.resolved.references.items():
            table[:, names.index(name)] = evaluate(ref, times)
        return table

    def disturbance_schedule(self, rng: np.random.Generator) -> list[tuple[int, Disturbance]]:
        r = self.resolved
        dt = r.control_dt
        events: list[tuple[float, int, Disturbance]] = []
        for order, d in enumerate(r.model.disturbances):
            size = r.interface.disturbances[d.kind][d.target]
            for when, value in _expand_disturbance(d, size, r.model.timing.duration, rng):
                events.append((when, order, Disturbance(d.kind, d.target, value)))
        events.sort(key=lambda e: (e[0], e[1]))
        return [(int(np.ceil(when / dt - 1e-9)), ev) for when, _, ev in events]

    def run(self, progress: Progress | None = None, video: Any = None) -> Result:
        """Simulate the whole duration (a :class:`hpct.simulation.Simulation` run to its
        end). ``video``: an object with ``every`` (ticks), ``add(frame)`` and ``close()``,
        optionally ``capture(plant, references)`` which renders the frame itself (see
        :class:`hpct.viz.video.VideoRecorder`)."""
        with Simulation(self) as sim:
            return sim.run(progress=progress, video=video)

    def _metrics(self, rollout: Rollout, own: np.ndarray, status: str, reason: str | None,
                 done: int, plant_metrics: dict[str, Any], wall: float) -> dict[str, Any]:
        r = self.resolved
        bands = [c.settle_band for lv in r.levels for c in lv.controllers]
        perceive = {c.name: c.perception for lv in r.levels for c in lv.controllers}
        trace = task_trace(rollout, perceive, r.params, r.control_dt)
        plant_window = r.model.metrics.plant_window
        plant_task = task_metrics(r.spec, trace, plant_window)
        metrics: dict[str, Any] = {
            "name": r.model.name,
            "status": status,
            "sim_time": float(done * r.control_dt),
            "steps": int(done * r.substeps),
            "wall_time": float(wall),
            "seed": self.seed,
            "controllers": all_controller_metrics(rollout, own, bands),
            "plant": {**plant_metrics, **plant_task},
            "expectations": [],
        }
        if status != "ok":
            metrics[f"{status}_at"] = float(done * r.control_dt)
            metrics["reason"] = reason
        metrics["expectations"] = self._claims(metrics, rollout, own, bands, trace, plant_task)
        # every claim holds (and the run finished): what `hpct run` exits 0 on
        metrics["passed"] = status in FINISHED and all(e["passed"]
                                                       for e in metrics["expectations"])
        return metrics

    def _claims(self, metrics: dict[str, Any], rollout: Rollout, own: np.ndarray,
                bands: list[Any], trace: Any, plant_task: dict[str, Any]
                ) -> list[dict[str, Any]]:
        """Each ``expect:`` claim, its value and verdict; a claim whose window lies after
        the run's end (a shortened or stopped run) is ``evaluated: false``, not failed."""
        r = self.resolved
        plant_window = r.model.metrics.plant_window
        windowed: dict[Window, dict[str, Any]] = {}  # claims sharing a window share it
        claims: list[dict[str, Any]] = []
        for e in r.model.expect:
            entry: dict[str, Any] = {"metric": e.metric, "claim": describe(e)}
            if e.window is not None and e.window[0] >= metrics["sim_time"] - 1e-9:
                claims.append({**entry, "value": None, "passed": False, "evaluated": False})
                continue
            source = metrics
            if e.window is not None:
                if e.window not in windowed:
                    windowed[e.window] = {
                        "controllers": all_controller_metrics(rollout, own, bands, e.window),
                        # the plant window's task metrics are those computed above
                        "plant": plant_task if e.window == plant_window
                        else task_metrics(r.spec, trace, e.window)}
                source = windowed[e.window]
            try:
                value = lookup(source, e.metric)
            except KeyError:
                value = None
            claims.append({**entry, "value": plain(value), "passed": check(e, value)})
        return claims


def _bank(spec: LevelSpec, dt: float) -> Any:
    """A level's bank: a gait's sequencer, a sequence's bank, or its controllers' bank."""
    if spec.gait is not None:
        return GaitSequencer(spec.gait, dt)
    if spec.sequence is not None:
        n = spec.sequence.offset
        return SequenceBank(spec.sequence, ControllerBank(_gains(spec, n), dt) if n else None)
    return ControllerBank(_gains(spec), dt)


def _gains(spec: LevelSpec, n: int | None = None) -> Gains:
    cs = spec.controllers[:n]

    def col(attr: str) -> np.ndarray:
        return np.array([getattr(c, attr) for c in cs], dtype=float)

    return Gains(col("kp"), col("ki"), col("kd"), col("d_filter"), col("low"), col("high"),
                 col("i_limit"), col("bias"), col("feedforward"), col("p_filter"))


def _expand_disturbance(d: DisturbanceConfig, size: int, duration: float,
                        rng: np.random.Generator) -> list[tuple[float, np.ndarray]]:
    """(time, value) events; random kicks get seeded directions over the chosen axes."""
    if d.random is None:
        value = np.atleast_1d(np.asarray(d.value if d.value is not None else [], dtype=float))
        if value.size == 0:
            value = np.zeros(size)
        assert d.at is not None
        events = [(d.at, value)]
        if d.kind == "force" and d.duration is not None:
            events.append((d.at + d.duration, np.zeros(size)))
        return events
    spec = d.random
    out = []
    when = spec.start
    end = duration if spec.until is None else min(spec.until, duration)
    while when <= end + 1e-12:
        direction = rng.normal(size=len(spec.axes))
        direction /= np.linalg.norm(direction) or 1.0
        value = np.zeros(size)
        value[spec.axes] = spec.magnitude * direction
        out.append((when, value))
        when += spec.every
    return out


def load(path: str | Path, overrides: list[str] | None = None, seed: int | None = None,
         gui: bool = False, *, text: str | None = None) -> Experiment:
    """Validate ``path`` (with ``--set`` style overrides) into a runnable experiment;
    ``path`` may also name a packaged config (``"quadruped"``, see :mod:`hpct.packaged`).
    With ``text``, that is the config's content (``path`` only names it in messages)."""
    from hpct.packaged import resolve

    if seed is not None and not (isinstance(seed, int) and 0 <= seed <= MAX_SEED):
        raise ConfigError([Problem("--seed", 1, 1, "seed", f"a seed is a whole number in "
                                   f"0 .. 2^63-1 ({MAX_SEED}), got {seed!r}")])
    source = path if text is not None else resolve(path)
    _, resolved = load_config(source, overrides, text=text)
    return Experiment(resolved, resolved.model.seed if seed is None else seed, gui=gui)


ConfigLike = str | Path | ExperimentConfig | Experiment


def experiment_of(config: ConfigLike, seed: int | None = None,
                  overrides: list[str] | None = None, gui: bool = False) -> Experiment:
    """An :class:`Experiment` from a file or packaged name, a config built in code (checked
    against its plant here, problems reported at the caller's line), or an experiment."""
    if isinstance(config, Experiment):
        if overrides:
            raise ValueError("overrides apply to a file; pass the Experiment without them")
        return config if seed is None else Experiment(config.resolved, seed, gui=gui or config.gui)
    if isinstance(config, ExperimentConfig):
        if overrides:
            raise ValueError("overrides apply to a file; change the config's fields instead")
        from hpct.config.build import resolve_in_code

        resolved = resolve_in_code(config)
        return Experiment(resolved, resolved.model.seed if seed is None else seed, gui=gui)
    return load(config, overrides, seed=seed, gui=gui)


Simulation.coerce = experiment_of
