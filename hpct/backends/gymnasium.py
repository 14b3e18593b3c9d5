"""Any Gymnasium environment as a plant (``pip install 'hpct[gym]'``).

``plant: {backend: gymnasium, model: ENV_ID, params: {...}}``: the model is the env id
given to ``gymnasium.make``; ``params`` are the env's own keyword arguments, except four
keys that say what hpct calls the env's vectors (the env does not name them, so the config
does, and ``hpct validate`` checks a config without importing gymnasium):

- ``observation``: the observation's components as signals, each ``{index: I, name: N}``
  or ``{slice: [A, B], name: "lidar.{i}"}`` (one signal per component, ``{i}`` counting
  from 0), with an optional ``unit``;
- ``action``: the action's components as actuators ``{name: N, index: I, range: [lo, hi]}``
  (commands are clipped to the range; a component no actuator names is held at 0);
- ``discrete``: for a discrete action space, the actuator values each action stands for
  (``{0: [0, 0], 2: [1, 0], ...}``); every step takes the action whose values are nearest
  to the commands;
- ``info``: numeric ``info`` entries to report as metrics (``KEY_final``, ``KEY_mean``);
- ``attributes``: ``{metric: dotted.attribute}`` of the unwrapped env, read when the run
  ends and reported as ``METRIC_final`` (the walker's ``hull.position.x``).

One physics step is one ``env.step``; ``physics_dt`` is only hpct's clock for it (time =
steps x physics_dt) and must equal the env's own step where the env states one (``dt``,
``tau``); ``control_dt`` a multiple of it repeats the action over that many steps. The
run's seed is ``env.reset(seed=...)``. ``terminated`` or ``truncated`` ends the run with
that status; the summed reward is the metric ``return``. Frames are ``rgb_array`` renders.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from hpct.backends.base import (
    EpisodeEnded,
    Interface,
    Plant,
    PlantError,
    PlantParams,
    PlantSpec,
)

RESERVED = ("observation", "action", "discrete", "info", "attributes")
METRICS = ("return", "episode_steps", "terminated", "truncated", "final_reward")
# gymnasium's own env id rule: [namespace/]name[-vN]
ENV_ID = re.compile(r"(?:[\w:.-]+/)?[\w:.-]+?(?:-v\d+)?")
EXAMPLES = ("CartPole-v1", "MountainCarContinuous-v0", "LunarLanderContinuous-v3",
            "LunarLander-v3", "BipedalWalker-v3", "Ant-v5")


class _Entry(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class ObservationSignal(_Entry):
    name: str = Field(min_length=1, description="signal name; with a slice, '{i}' numbers them")
    index: int | None = Field(None, ge=0, description="component of the observation vector")
    slice: tuple[int, int] | None = Field(None, description="[start, stop) components")
    unit: str = Field("", description="unit, for the reader")

    @model_validator(mode="after")
    def _one_place(self) -> ObservationSignal:
        if (self.index is None) == (self.slice is None):
            raise ValueError("give index or slice (one of them)")
        if self.slice is not None:
            a, b = self.slice
            if not 0 <= a < b:
                raise ValueError(f"a slice is [start, stop) with 0 <= start < stop, got [{a}, {b}]")
            if b - a > 1 and "{i}" not in self.name:
                raise ValueError("a slice of several components needs '{i}' in its name")
        return self

    def names(self) -> list[tuple[int, str]]:
        """(component, signal name) of each component this entry names."""
        if self.index is not None:
            return [(self.index, self.name)]
        assert self.slice is not None
        a, b = self.slice
        return [(a + i, self.name.replace("{i}", str(i))) for i in range(b - a)]


class ActionActuator(_Entry):
    name: str = Field(min_length=1, description="actuator name")
    index: int | None = Field(None, ge=0, description="component of the action vector "
                              "(default: the entry's position)")
    range: tuple[float, float] = Field((-1.0, 1.0), description="commands are clipped to it")
    unit: str = Field("", description="unit, for the reader")

    @model_validator(mode="after")
    def _ordered(self) -> ActionActuator:
        if not self.range[0] < self.range[1]:
            raise ValueError(f"range is [low, high] with low < high, got {list(self.range)}")
        return self


class GymParams(PlantParams):
    """The env's keyword arguments (any other key) and hpct's names for its vectors."""

    model_config = ConfigDict(extra="allow", frozen=True, allow_inf_nan=False)

    observation: tuple[ObservationSignal, ...] = Field(
        (), description="the observation's components as signals")
    action: tuple[ActionActuator, ...] = Field(
        (), description="the action's components as actuators")
    discrete: dict[int, tuple[float, ...]] | None = Field(
        None, description="discrete action -> the actuator values it stands for")
    info: tuple[str, ...] = Field((), description="numeric info entries reported as metrics")
    attributes: dict[str, str] = Field(
        default_factory=dict, description="metric -> dotted attribute of the unwrapped env, "
        "read at the end of the run")

    @model_validator(mode="after")
    def _consistent(self) -> GymParams:
        for key in self.model_extra or {}:
            close = difflib.get_close_matches(key, RESERVED, n=1, cutoff=0.75)
            if close:
                raise ValueError(f"{key!r} would be passed to the env; did you mean "
                                 f"{close[0]!r}?")
        _unique([n for e in self.observation for _, n in e.names()], "signal name")
        _unique([i for e in self.observation for i, _ in e.names()], "observation component")
        _unique([a.name for a in self.action], "actuator name")
        _unique([i for i, _ in action_slots(self)], "action component")
        if self.discrete is not None:
            if not self.discrete:
                raise ValueError("discrete: map at least one action to actuator values")
            for action, values in self.discrete.items():
                if action < 0:
                    raise ValueError(f"discrete: actions are numbered from 0, got {action}")
                if len(values) != len(self.action):
                    raise ValueError(f"discrete: action {action} has {len(values)} values for "
                                     f"{len(self.action)} actuators")
        return self

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """What ``gymnasium.make`` is given besides the env id."""
        return dict(self.model_extra or {})


def _unique(items: Sequence[Any], what: str) -> None:
    seen: set[Any] = set()
    for item in items:
        if item in seen:
            raise ValueError(f"{what} {item!r} appears twice")
        seen.add(item)


def action_slots(p: GymParams) -> list[tuple[int, str]]:
    """(action component, actuator name) in the order of ``action``."""
    return [(a.index if a.index is not None else i, a.name) for i, a in enumerate(p.action)]


def metric_names(p: GymParams) -> tuple[str, ...]:
    return METRICS + tuple(f"{k}_{s}" for k in p.info for s in ("final", "mean")) + tuple(
        f"{k}_final" for k in p.attributes)


def _interface(p: GymParams) -> Interface:
    return Interface(signals=tuple(n for e in p.observation for _, n in e.names()),
                     actuators=tuple(a.name for a in p.action), metrics=metric_names(p))


def spec(model: str) -> PlantSpec[GymParams]:
    """The plant spec of one env id (any id gymnasium's rule accepts; whether the env is
    registered is known only when the run starts and gymnasium is imported)."""
    if not ENV_ID.fullmatch(model):
        raise ValueError(f"{model!r} is not a Gymnasium env id ([namespace/]name[-vN])")
    return PlantSpec(
        backend="gymnasium", model=model,
        summary=f"Gymnasium's {model}: signals and actuators named in params "
        "(docs/gymnasium.md)",
        params=GymParams, describe=_interface,
        factory="hpct.backends.gymnasium:GymPlant", default_physics_dt=None)


class GymPlant(Plant[GymParams]):
    """One env episode; the observation after the last step is what ``read`` returns."""

    has_window = True  # the env's render_mode "human", where a display exists

    def __init__(self, params: GymParams, physics_dt: float, *,
                 spec: PlantSpec[GymParams] | None = None, gui: bool = False) -> None:
        super().__init__(params, physics_dt, spec=spec, gui=gui)
        self.env: Any = None
        self._signals = {n: i for e in params.observation for i, n in e.names()}
        self._slots = action_slots(params)
        self._ranges = np.array([a.range for a in params.action], dtype=float).reshape(-1, 2)
        self._commands = np.zeros(len(params.action))
        self._obs = np.zeros(0)
        self._read_cache: dict[tuple[str, ...], np.ndarray] = {}
        self._write_cache: dict[tuple[str, ...], np.ndarray] = {}
        self._reset_tallies()

    def _reset_tallies(self) -> None:
        self.total = 0.0
        self.steps = 0
        self.last_reward = 0.0
        self.ended: str | None = None
        self._info_last: dict[str, float] = {}
        self._info_sum: dict[str, float] = {}

    # ------------------------------------------------------------------ episode
    def reset(self, seed: int) -> None:
        from hpct.backends import gymnasium_env as ge

        self.close()
        self.env = ge.make(self.spec.model, self.params, self.physics_dt, self.gui)
        self._obs_size, self._action = ge.check_spaces(self.env, self.params, self._slots)
        self._reset_tallies()
        self.time = 0.0
        seed_ = self.run_seed if self.run_seed is not None else seed
        obs, _ = self.env.reset(seed=int(seed_))
        self._observe(obs)
        self._points = None if self.params.discrete is None else (
            np.array(list(self.params.discrete), dtype=int),
            np.array(list(self.params.discrete.values()), dtype=float).reshape(
                len(self.params.discrete), -1))

    def step(self) -> None:
        if self.ended is not None:  # a repeated action after the episode's end
            return
        obs, reward, terminated, truncated, info = self.env.step(self._env_action())
        self._observe(obs)
        self.steps += 1
        self.time = self.steps * self.physics_dt
        self.last_reward = float(reward)
        self.total += self.last_reward
        for key in self.params.info:
            value = info.get(key)
            if isinstance(value, int | float | np.number) and not isinstance(value, bool):
                self._info_last[key] = float(value)
                self._info_sum[key] = self._info_sum.get(key, 0.0) + float(value)
        if terminated or truncated:
            self.ended = "terminated" if terminated else "truncated"

    def after_tick(self) -> None:
        if self.ended is not None:
            raise EpisodeEnded(self.ended, f"the episode {self.ended} after {self.steps} "
                               f"steps (return {self.total:.2f})")

    def _observe(self, obs: Any) -> None:
        self._obs = np.asarray(obs, dtype=float).ravel()

    def _env_action(self) -> Any:
        u = np.clip(self._commands, self._ranges[:, 0], self._ranges[:, 1])
        if self._points is not None:
            keys, points = self._points
            return int(keys[int(np.argmin(np.sum((points - u) ** 2, axis=1)))])
        action = self._action.copy()
        for (slot, _), value in zip(self._slots, u, strict=True):
            action[slot] = value
        return action

    # ------------------------------------------------------------------ signals
    def read(self, names: Sequence[str]) -> np.ndarray:
        key = tuple(names)
        index = self._read_cache.get(key)
        if index is None:
            try:
                index = np.array([self._signals[n] for n in key], dtype=int)
            except KeyError as exc:
                raise PlantError(f"{self.spec.key} has no signal {exc.args[0]!r}") from None
            self._read_cache[key] = index
        return self._obs[index]

    def write(self, names: Sequence[str], values: np.ndarray) -> None:
        key = tuple(names)
        index = self._write_cache.get(key)
        if index is None:
            order = [a.name for a in self.params.action]
            try:
                index = np.array([order.index(n) for n in key], dtype=int)
            except ValueError:
                raise PlantError(f"{self.spec.key} has no actuator among {key}") from None
            self._write_cache[key] = index
        self._commands[index] = values

    def metrics(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "return": self.total, "episode_steps": self.steps,
            "terminated": self.ended == "terminated", "truncated": self.ended == "truncated",
            "final_reward": self.last_reward}
        for key in self.params.info:
            out[f"{key}_final"] = self._info_last.get(key)
            total = self._info_sum.get(key)
            out[f"{key}_mean"] = None if total is None or not self.steps else total / self.steps
        if self.params.attributes:
            from hpct.backends import gymnasium_env as ge

            for key, path in self.params.attributes.items():
                out[f"{key}_final"] = ge.attribute(self.env, path)
        return out

    def render(self, size: tuple[int, int] | None = None,
               markers: Mapping[str, float] | None = None) -> np.ndarray:
        from hpct.backends import gymnasium_env as ge

        if self.env is None:
            raise PlantError(f"{self.spec.key}: nothing to render before reset")
        return ge.frame(self.env, size)

    def close(self) -> None:
        if self.env is not None:
            self.env.close()
            self.env = None
