"""A run stepped by hand: ``sim = hpct.Simulation(config, seed=...)``.

A :class:`Simulation` holds one run's plant, hierarchy and recording. :meth:`~Simulation.step`
is one control tick, exactly the tick of ``hpct run`` (deliver due disturbances, read the
plant, tick the hierarchy, write the actuators, step the physics, let the plant check its
bounds, record); :meth:`~Simulation.run` runs many ticks through the same fast loop that
``hpct run`` uses (:meth:`hpct.experiment.Experiment.run` is built on it), and
:meth:`~Simulation.result` gives the metrics and rollout of what has been simulated so far.
Between ticks :attr:`~Simulation.references` reads and sets the controllers' own
references (a change acts from the next tick on).

For a policy that replaces the hierarchy (see :mod:`hpct.gym`) a tick is split in two:
:meth:`~Simulation.observe` (disturbances, then the plant's readings) and
:meth:`~Simulation.act` (write the given command, step, check, record).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import time as wallclock
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from hpct.backends.base import EpisodeEnded, Plant, PlantDiverged
from hpct.control.hierarchy import Hierarchy
from hpct.rollout import Rollout
from hpct.tick import References, Tick

if TYPE_CHECKING:
    from hpct.experiment import Experiment

Progress = Callable[[float, float], None]  # (sim time, duration)


# statuses of a run that finished: the whole duration, or the plant's episode ended
FINISHED = ("ok", "terminated", "truncated")


@dataclass
class Result:
    """A run's outcome: ``status`` (ok, diverged, interrupted, error), ``metrics`` (what
    ``hpct run --json`` prints), ``rollout`` (every trace) and the ``reason`` it ended
    early. Shown in a notebook as its claims, metrics and traces."""

    # "ok" | "terminated" | "truncated" (the episode ended) | "diverged" | "interrupted" |
    # "error" (raised mid-run)
    status: str
    metrics: dict[str, Any]
    rollout: Rollout
    reason: str | None = None

    @property
    def passed(self) -> bool:
        """Ran to the end and every expectation held."""
        return self.status in FINISHED and all(e["passed"] for e in self.metrics["expectations"])

    def _repr_html_(self) -> str:
        """In a notebook: the claims, the metrics and a trace plot."""
        from hpct.display import html

        return html("result", self)


@dataclass
class Streams:
    """Independent random streams split from the one run seed."""

    plant: int
    noise: np.random.Generator
    disturbance: np.random.Generator

    @classmethod
    def from_seed(cls, seed: int) -> Streams:
        plant, noise, disturbance = np.random.SeedSequence(seed).spawn(3)
        return cls(int(plant.generate_state(1)[0]), np.random.default_rng(noise),
                   np.random.default_rng(disturbance))




class SimulationEnded(RuntimeError):
    """A tick was asked of a simulation that has ended (finished, diverged, failed)."""


class Simulation:
    """One run of ``config`` (a file, a packaged config's name, an ``hpct.Config`` or an
    :class:`~hpct.experiment.Experiment`) that is stepped by hand; ``seed`` replaces the
    config's.

    ``sim.step()`` is one control tick (a :class:`Tick`), ``sim.run(until=t)`` runs to
    time ``t`` (the end when None) and returns :meth:`result`; ``sim.references["x"] = 1``
    changes a reference from the next tick on. Stepped to the end, by either, a
    simulation gives the metrics and rollout of ``hpct run`` bit for bit (but
    ``wall_time``). ``observe`` names further plant signals read every tick (for
    observations; they are in :attr:`observation`)."""

    # hpct.experiment.experiment_of, which turns a config into an Experiment (set when
    # hpct.experiment is imported: it imports this module, so this one does not import it)
    coerce: Callable[..., Any] | None = None

    def __init__(self, config: Any, seed: int | None = None, *,
                 overrides: list[str] | None = None, gui: bool = False,
                 observe: Sequence[str] = ()) -> None:
        if Simulation.coerce is not None:
            self.experiment: Experiment = Simulation.coerce(config, seed, overrides, gui)
        elif hasattr(config, "resolved") and seed is None and not overrides:
            self.experiment = config
        else:
            raise TypeError("a file, a name or a config needs hpct.experiment imported: "
                            "use hpct.Simulation")
        exp = self.experiment
        r = exp.resolved
        self.dt = r.control_dt
        self.ticks = round(r.model.timing.duration / r.control_dt)
        self.controllers = [c.name for lv in r.levels for c in lv.controllers]
        self.signal_names = list(exp.base_signals)
        self.actuators = list(exp.actuators)
        extra = [s for s in observe if s not in exp.read_signals]
        self._names = tuple(exp.read_signals) + tuple(extra)
        self._n_base = len(exp.base_signals)
        self.read_names = self._names  # what each tick reads, in order
        self.observed_index = np.array([self._names.index(s) for s in observe], dtype=int)
        self._ctrl_index = {c: i for i, c in enumerate(self.controllers)}
        self._sig_index = {s: i for i, s in enumerate(self.signal_names)}
        self._act_index = {a: i for i, a in enumerate(self.actuators)}
        self.plant: Plant | None = None
        self.hierarchy: Hierarchy | None = None
        self._perceive: np.ndarray | None = None  # every perception's row (for act())
        self.reset()

    # ------------------------------------------------------------------ state

    @property
    def seed(self) -> int:
        """The run's seed."""
        return self.experiment.seed

    @property
    def time(self) -> float:
        """The start time of the next tick, s."""
        return self.tick_index * self.dt

    @property
    def done(self) -> bool:
        """The run has ended: every tick simulated, or it diverged, failed or was stopped."""
        return self.status != "running"

    @property
    def references(self) -> References:
        """The controllers' own references, to read and set between ticks."""
        return References(self)

    @property
    def observation(self) -> np.ndarray:
        """This tick's readings of the ``observe`` signals (after :meth:`observe`)."""
        return self.reading()[self.observed_index]

    def reading(self) -> np.ndarray:
        """This tick's readings, in :attr:`read_names` order (after :meth:`observe`)."""
        return self._readings[min(self.tick_index, self.ticks - 1)]

    def _column(self, name: str) -> int:
        try:
            return self._ctrl_index[name]
        except KeyError:
            from hpct.config.semantic import did_you_mean

            raise KeyError(f"no controller named {name!r}"
                           f"{did_you_mean(name, self.controllers)}") from None

    def reset(self, seed: int | None = None) -> None:
        """Start the run again (from ``seed`` when given; else the same seed)."""
        self.close()
        if seed is not None:
            self.experiment = dataclasses.replace(self.experiment, seed=seed)
        exp, r = self.experiment, self.experiment.resolved
        streams = Streams.from_seed(exp.seed)
        self._started = wallclock.perf_counter()
        self.rollout = Rollout.allocate(self.ticks, r.control_dt,
                                        [(lv.name, lv.names) for lv in r.levels],
                                        self.actuators, list(r.interface.records))
        self._own = exp.reference_table(self.rollout.time)
        self._schedule = exp.disturbance_schedule(streams.disturbance)
        self._next_event = 0
        self._readings = np.full((self.ticks, len(self._names)), np.nan)
        self.tick_index, self.status = 0, "running"
        self.reason: str | None = None
        self._plant_metrics: dict[str, Any] | None = None
        self._observed_at = -1  # the tick whose readings observe() has taken
        plant = exp.build_plant()
        plant.scheduled = frozenset(event.kind for _, event in self._schedule)
        plant.run_seed = exp.seed
        try:
            plant.reset(streams.plant)
            self.hierarchy = exp.build_hierarchy(plant, streams.noise)
            # imperfect sensing and actuation (plant.params.randomise), seeded like the
            # plant's draws: None when the plant's are perfect
            rnd = getattr(r.params, "randomise", None)
            self._channel = rnd.channel(exp.base_signals, len(self.actuators), streams.plant,
                                        plant) if rnd is not None and rnd.imperfect else None
        except BaseException:
            plant.close()
            raise
        self.plant = plant
        # what step() needs, looked up once
        self._fast: tuple[Any, ...] = (
            plant, self.hierarchy, self._names, tuple(self.actuators), self._n_base,
            r.substeps, self.rollout.controller_block, self.hierarchy.buffer,
            self.rollout.command, self._readings, self._own, self._channel)

    def close(self) -> None:
        """Release the plant (a run's result stays available)."""
        if self.plant is not None:
            if self._plant_metrics is None:
                self._plant_metrics = self.plant.metrics()
            self.plant.close()
            self.plant = None

    def __enter__(self) -> Simulation:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    # ------------------------------------------------------------------ ticks

    def _live(self) -> tuple[Plant, Hierarchy]:
        if self.done or self.plant is None or self.hierarchy is None:
            end = f" ({self.status} at {self.time:g} s)" if self.status != "running" else ""
            raise SimulationEnded(f"the simulation has ended{end}; reset() starts it again")
        return self.plant, self.hierarchy

    def step(self) -> Tick:
        """One control tick of the hierarchy; returns what it saw and did. If the plant
        diverges (or fails) in it, :attr:`status` says so and the tick's values are NaN."""
        if self.status != "running":
            self._live()
        k = self.tick_index
        plant, hierarchy, names, actuators, n_base, substeps, block, state, commands, \
            readings, own, channel = self._fast
        try:
            schedule = self._schedule
            while self._next_event < len(schedule) and schedule[self._next_event][0] <= k:
                plant.disturb(schedule[self._next_event][1])
                self._next_event += 1
            values = plant.read(names)
            signals = values[:n_base]
            if not math.isfinite(sum(signals.tolist())) and not np.isfinite(signals).all():
                raise PlantDiverged("non-finite perception")
            readings[k] = values
            if channel is None:
                command = hierarchy.tick(signals, own[k])
                plant.write(actuators, command)
            else:
                command = channel.tick(hierarchy, signals, own[k])
                plant.write(actuators, channel.act(command))
            for _ in range(substeps):
                plant.step()
            try:
                plant.after_tick()
            except EpisodeEnded:  # the episode's last tick is whole: keep it
                block[k] = state
                commands[k] = command
                self.tick_index = k + 1
                raise
            block[k] = state
            commands[k] = command
            self.tick_index = k + 1
        except BaseException as exc:
            self._fail(exc)
        if self.tick_index == self.ticks and self.status == "running":
            self.status = "ok"
        return Tick(self, k)

    def run(self, until: float | None = None, progress: Progress | None = None,
            video: Any = None) -> Result:
        """Tick until time ``until`` (s; the end of the run when None), then
        :meth:`result`. ``progress`` and ``video`` as :meth:`Experiment.run` takes them."""
        self._live()
        stop = self.ticks if until is None else \
            min(self.ticks, max(self.tick_index, math.ceil(until / self.dt - 1e-9)))
        self._advance(stop, progress, video)
        return self.result()

    def tick(self, k: int) -> Tick:
        """The recorded tick ``k`` (0 <= k < ticks simulated, or the one that failed)."""
        return Tick(self, k)

    def _advance(self, stop: int, progress: Progress | None = None, video: Any = None) -> None:
        """Ticks from the current one up to ``stop``: the loop of ``hpct run``."""
        plant, hierarchy = self._live()
        r = self.experiment.resolved
        substeps, duration, dt = r.substeps, r.model.timing.duration, r.control_dt
        names, actuators, n_base = self._names, tuple(self.actuators), self._n_base
        schedule, next_event, own = self._schedule, self._next_event, self._own
        channel = self._channel
        readings, rollout = self._readings, self.rollout
        report_every = max(1, self.ticks // 200)
        block, state = rollout.controller_block, hierarchy.buffer  # the same layout
        assert block is not None and block.shape[1] == state.shape[0]
        k = start = self.tick_index
        try:
            for k in range(start, stop):
                while next_event < len(schedule) and schedule[next_event][0] <= k:
                    plant.disturb(schedule[next_event][1])
                    next_event += 1
                values = plant.read(names)
                signals = values[:n_base]
                # a finite sum means every reading is finite (a NaN or inf makes it NaN or
                # inf); only a non-finite sum, or an overflowing one, needs the full check
                if not math.isfinite(sum(signals.tolist())) and not np.isfinite(signals).all():
                    raise PlantDiverged("non-finite perception")
                readings[k] = values
                if channel is None:
                    command = hierarchy.tick(signals, own[k])
                    plant.write(actuators, command)
                else:  # the hierarchy sees noisy, late signals; the plant acts late
                    command = channel.tick(hierarchy, signals, own[k])
                    plant.write(actuators, channel.act(command))
                for _ in range(substeps):
                    plant.step()
                try:
                    plant.after_tick()
                except EpisodeEnded:  # the episode's last tick is whole: keep it
                    block[k] = state
                    rollout.command[k] = command
                    k += 1
                    raise
                block[k] = state  # perceptions, references and outputs at once
                rollout.command[k] = command
                if progress is not None and k % report_every == 0:
                    progress(k * dt, duration)
                if video is not None and k % video.every == 0:
                    if hasattr(video, "capture"):  # sized frames with reference markers
                        video.capture(plant, hierarchy.references)
                    else:
                        video.add(plant.render())
            k = stop
        except BaseException as exc:
            self._fail(exc)
        finally:
            self.tick_index, self._next_event = k, next_event
            if video is not None:
                video.close()
        if self.tick_index == self.ticks and self.status == "running":
            self.status = "ok"
            if progress is not None:
                progress(duration, duration)

    def _fail(self, exc: BaseException) -> None:
        """End the run on a divergence, Ctrl-C or an error raised mid-run (other
        BaseExceptions propagate)."""
        if isinstance(exc, EpisodeEnded):  # terminated or truncated
            self.status, self.reason = exc.status, str(exc)
        elif isinstance(exc, PlantDiverged):
            self.status, self.reason = "diverged", str(exc)
        elif isinstance(exc, KeyboardInterrupt):  # keep what was simulated
            self.status, self.reason = "interrupted", "interrupted by the user"
        elif isinstance(exc, Exception):  # the plant (or engine) failed mid-run
            text = " ".join(str(exc).split()) or "(no message)"
            self.status, self.reason = "error", f"{type(exc).__name__}: {text}"
        else:
            raise exc

    # ------------------------------------------------------------------ split ticks

    def observe(self) -> np.ndarray:
        """The first half of a tick: deliver the disturbances due, read the plant; returns
        the hierarchy's base signals (:attr:`signal_names`). A divergence ends the run
        (:attr:`status`) and returns the readings as they are."""
        plant, _ = self._live()
        k = self.tick_index
        values = np.full(len(self._names), np.nan)
        try:
            while self._next_event < len(self._schedule) and \
                    self._schedule[self._next_event][0] <= k:
                plant.disturb(self._schedule[self._next_event][1])
                self._next_event += 1
            values = plant.read(self._names)
            signals = values[:self._n_base]
            if not math.isfinite(sum(signals.tolist())) and not np.isfinite(signals).all():
                raise PlantDiverged("non-finite perception")
            self._readings[k] = values
        except BaseException as exc:
            self._fail(exc)
            return values[:self._n_base]
        self._observed_at = k
        return signals

    def act(self, command: np.ndarray | None = None, state: np.ndarray | None = None) -> None:
        """The second half of a tick: write ``command`` (in :attr:`actuators` order; None:
        the hierarchy's own, ticked on the observed signals), step the physics, check,
        record. ``state``: the perceptions, references and outputs to record for it (a
        policy's hierarchy buffer; default the hierarchy's own when it ran, else the
        perceptions, the top level's references and NaN for the rest)."""
        plant, hierarchy = self._live()
        k = self.tick_index
        if self._observed_at != k:
            raise RuntimeError("act() needs observe() first, once per tick")
        try:
            signals = self._readings[k, :self._n_base]
            channel = self._channel
            if command is None:
                command = hierarchy.tick(signals, self._own[k]) if channel is None \
                    else channel.tick(hierarchy, signals, self._own[k])
                state = hierarchy.buffer if state is None else state
            command = np.asarray(command, dtype=float)
            plant.write(tuple(self.actuators),
                        command if channel is None else channel.act(command))
            for _ in range(self.experiment.resolved.substeps):
                plant.step()
            ended: EpisodeEnded | None = None
            try:
                plant.after_tick()
            except EpisodeEnded as exc:  # the episode's last tick is whole: keep it
                ended = exc
            if state is None:
                state = self._perceived(hierarchy, k)
            self.rollout.controller_block[k] = state  # type: ignore[index]
            self.rollout.command[k] = command
            self.tick_index = k + 1
            if ended is not None:
                raise ended
        except BaseException as exc:
            self._fail(exc)
        if self.tick_index == self.ticks and self.status == "running":
            self.status = "ok"

    def _perceived(self, hierarchy: Hierarchy, k: int) -> np.ndarray:
        """Without the hierarchy's tick: every perception, the top level's references
        (its own), NaN for the rest."""
        n = len(self.controllers)
        state = np.full(3 * n, np.nan)
        state[:n] = self._perceptions() @ self._readings[k, :self._n_base]
        top = hierarchy.levels[0].span
        state[n + top.start:n + top.stop] = self._own[k, top]
        return state

    def _perceptions(self) -> np.ndarray:
        """Every controller's perception as weights of the base signals, one row each."""
        if self._perceive is None:
            assert self.hierarchy is not None
            self._perceive = np.vstack([level.perception for level in self.hierarchy.levels])
        return self._perceive

    def own_references(self) -> np.ndarray:
        """Every controller's own reference at the current tick (a view: writing it sets
        this tick's references only)."""
        return self._own[min(self.tick_index, self.ticks - 1)]

    # ------------------------------------------------------------------ results

    def result(self) -> Result:
        """Metrics and rollout of the ticks simulated so far (of the whole run once
        :attr:`done`): those of ``hpct run`` for a finished run. An unfinished run's status
        is ``ok`` and its ``sim_time`` says how far it got."""
        done = self.tick_index
        status = "ok" if self.status == "running" else self.status
        rollout = copy.copy(self.rollout)
        rollout.recorded = self.rollout.recorded  # filled from the readings, then cut
        rollout.recorded[:done] = self._readings[:done, self.experiment._record_index]
        rollout.truncate(done)
        plant_metrics = self._plant_metrics if self.plant is None else self.plant.metrics()
        if self._channel is not None:  # the truth: perceptions of the true readings
            rollout.perception = self._readings[:done, :self._n_base] @ self._perceptions().T
            plant_metrics = {**(plant_metrics or {}), "randomised": {
                **(plant_metrics or {}).get("randomised", {}), **self._channel.drawn()}}
        metrics = self.experiment._metrics(
            rollout, self._own[:done], status, self.reason, done, plant_metrics or {},
            wallclock.perf_counter() - self._started)
        return Result(status, metrics, rollout, self.reason)

