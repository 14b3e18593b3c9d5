"""One config's plant as a ``gymnasium.Env`` (a step is one control tick).

- **observation**: the plant's signals (every signal of its interface, then any other the
  hierarchy perceives), or the subset named by ``observe``; :attr:`HpctEnv.observation_names`
  lists them in order.
- **action**: ``"actuators"``, the plant's inputs (the policy replaces the whole
  hierarchy), or ``"level:NAME"``, the references of level NAME's controllers (the policy
  sits on top of NAME and the levels below it, which run as configured; the levels above
  are left out). :attr:`HpctEnv.action_names` lists them.
- **reward**: a declared :class:`~hpct.gym.reward.Reward` (terms over signals and
  controller errors, a fall penalty, a claims penalty).
- **termination**: the plant fell (its ``fell`` metric turned true: a plant that starts
  fallen, a hanging pole, is not ended by it), diverged or failed; truncation: the
  config's duration is reached.
- ``render_mode="rgb_array"``: frames from the plant's renderer; seeds through
  ``reset(seed=...)`` (the first unseeded reset uses the config's seed).

The episode's metrics (those of ``hpct run``: controllers, plant, claims; not its
``wall_time``; NaN as None) are in the last step's ``info["metrics"]``.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from hpct.config.limits import MAX_SEED
from hpct.experiment import ConfigLike, Experiment, Simulation, experiment_of
from hpct.gym.reward import Reward, Term

TERMINAL = ("diverged", "error", "interrupted")


def below(experiment: Experiment, level: str) -> Experiment:
    """The experiment with the levels above ``level`` left out: ``level`` becomes the top,
    its controllers' references are set from outside."""
    r = experiment.resolved
    names = [lv.name for lv in r.levels]
    if level not in names:
        from hpct.config.semantic import did_you_mean

        raise ValueError(f"action: no level named {level!r}{did_you_mean(level, names)}; "
                         f"levels: {', '.join(names)}")
    i = names.index(level)
    top = dataclasses.replace(r.levels[i], linkage=None, matrix=None, jacobian_rows=[])
    levels = [top, *r.levels[i + 1:]]
    kept = {c.name for lv in levels for c in lv.controllers}
    references = {k: v for k, v in r.references.items() if k in kept}
    model = r.model.model_copy(update={"levels": r.model.levels[i:],
                                       "references": references})
    resolved = dataclasses.replace(
        r, model=model, levels=levels, references=references,
        controller_level={c.name: li for li, lv in enumerate(levels) for c in lv.controllers})
    return Experiment(resolved, experiment.seed, gui=experiment.gui)


class HpctEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    """``config``: a file, a packaged config's name, an ``hpct.Config`` or an
    ``Experiment``; ``action``: ``"actuators"`` or ``"level:NAME"``; ``observe``: signal
    names (default all); ``reward``: a :class:`Reward` or its fields as a dict;
    ``action_bounds``: (low, high) of the action space (default the bottom controllers'
    output limits for actuators, unbounded for references); ``overrides``: ``--set``
    style, for a file."""

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 30}  # noqa: RUF012

    def __init__(self, config: ConfigLike = "pendulum", *, action: str = "actuators",
                 observe: list[str] | None = None, reward: Reward | dict[str, Any] | None = None,
                 action_bounds: tuple[float, float] | None = None,
                 render_mode: str | None = None, overrides: list[str] | None = None,
                 seed: int | None = None) -> None:
        full = experiment_of(config, seed, overrides)
        self.full = full
        self.action_kind = action
        if action == "actuators":
            self.experiment = full
        elif action.startswith("level:"):
            self.experiment = below(full, action.removeprefix("level:"))
        else:
            raise ValueError(f"action is 'actuators' or 'level:NAME', got {action!r}")
        interface = full.resolved.interface
        default = list(dict.fromkeys([*interface.signals, *full.base_signals]))
        self.observation_names = list(observe) if observe is not None else default
        readable = set(interface.readable)
        for name in self.observation_names:
            if name not in readable:
                from hpct.config.semantic import did_you_mean

                raise ValueError(f"observe: the plant has no signal {name!r}"
                                 f"{did_you_mean(name, sorted(readable))}")
        self.reward_spec = reward if isinstance(reward, Reward) else Reward(**(reward or {}))
        self._terms = self._compile_reward(readable)
        extra = [s for s in self._reward_signals if s not in self.observation_names]
        self.sim = Simulation(self.experiment, observe=[*self.observation_names, *extra])
        self._reward_index = np.array([self.sim.read_names.index(s)
                                       for s in self._reward_signals], dtype=int)
        # the config's own reference of each error term's controller, at every tick
        table = full.reference_table(self.sim.rollout.time)
        names = [c.name for lv in full.resolved.levels for c in lv.controllers]
        self._targets = table[:, [names.index(t.error) if t.error else 0
                                  for t, _ in self._terms]]
        # the terms as arrays: x = weights @ signals, negated and offset by the reference
        # for errors, then |x|, x^2 or x, times the gain
        self._weights = np.array([w for _, w in self._terms]).reshape(len(self._terms), -1)
        self._is_error = np.array([t.error is not None for t, _ in self._terms], dtype=float)
        self._weights = self._weights * np.where(self._is_error, 1.0, -1.0)[:, None]
        forms = ("abs", "square", "value")
        self._form = np.array([forms.index(t.form) for t, _ in self._terms])
        self._gain = np.array([t.weight for t, _ in self._terms])
        self._setup_spaces(action_bounds)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": max(1, round(1 / self.sim.dt))}
        self._state: np.ndarray | None = None  # a policy's hierarchy, recorded with a step
        self._seeded = False
        self._done = True
        self._fell_at_start = False

    # ------------------------------------------------------------------ set-up

    def _compile_reward(self, readable: set[str]) -> list[tuple[Term, np.ndarray]]:
        """Each term as (term, weights over the reward signals)."""
        spec = self.reward_spec
        terms = list(spec.terms) or [Term(error=c.name) for c in
                                     self.full.resolved.levels[0].controllers]
        perceive = {c.name: c.perception for lv in self.full.resolved.levels
                    for c in lv.controllers}
        signals: list[str] = []
        for t in terms:
            for s in ([t.signal] if t.signal else list(perceive.get(t.error or "", {}))):
                if s not in signals:
                    signals.append(s)
        self._reward_signals = signals
        compiled = []
        for t in terms:
            w = np.zeros(len(signals))
            if t.signal is not None:
                if t.signal not in readable:
                    raise ValueError(f"reward: the plant has no signal {t.signal!r}")
                w[signals.index(t.signal)] = 1.0
                compiled.append((t, w))
                continue
            if t.error not in perceive:
                raise ValueError(f"reward: no controller named {t.error!r}")
            for s, weight in perceive[t.error].items():
                w[signals.index(s)] += weight
            compiled.append((t, w))
        return compiled

    def _setup_spaces(self, bounds: tuple[float, float] | None) -> None:
        r = self.experiment.resolved
        if self.action_kind == "actuators":
            self.action_names = list(self.sim.actuators)
            by = {c.actuator: c for c in r.levels[-1].controllers}
            low = np.array([by[a].low for a in self.action_names])
            high = np.array([by[a].high for a in self.action_names])
        else:
            self.action_names = [c.name for c in r.levels[0].controllers]
            low, high = np.full((2, len(self.action_names)), np.inf) * [[-1], [1]]
        if bounds is not None:
            low, high = np.full(low.shape, bounds[0]), np.full(high.shape, bounds[1])
        self._box = spaces.Box(low.astype(float), high.astype(float), dtype=np.float64)
        self.action_space = self._box
        n = len(self.observation_names)
        self.observation_space = spaces.Box(-np.inf, np.inf, (n,), dtype=np.float64)

    # ------------------------------------------------------------------ gymnasium

    @property
    def seed_used(self) -> int:
        """The run seed of the current episode."""
        return self.sim.seed

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None:
            run_seed = seed % (MAX_SEED + 1)
        elif not self._seeded:
            run_seed = self.full.seed
            self._np_random, _ = gymnasium.utils.seeding.np_random(run_seed)
        else:
            run_seed = int(self.np_random.integers(0, MAX_SEED))
        self._seeded = True
        self.sim.reset(run_seed)
        self._state = None
        self._done = False
        self.sim.observe()
        self._fell_at_start = self._fell()  # a plant that starts fallen (a hanging pole)
        return self._observation(), {"time": self.sim.time}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._done:
            raise RuntimeError("the episode has ended: call reset()")
        sim = self.sim
        box = self._box
        a = np.clip(np.asarray(action, dtype=float).reshape(-1), box.low, box.high)
        if self.action_kind == "actuators":
            sim.act(a, state=self._state)
        else:
            sim.own_references()[:a.size] = a
            sim.act()
        if not sim.done:
            sim.observe()
        terminated = sim.status in TERMINAL or (self._fell() and not self._fell_at_start)
        truncated = not terminated and sim.done
        reward = self._reward()
        info: dict[str, Any] = {"time": sim.time, "status": sim.status}
        if terminated:
            reward += self.reward_spec.fall
        if terminated or truncated:
            self._done = True
            result = sim.result()
            failed = sum(not e["passed"] for e in result.metrics["expectations"])
            reward += self.reward_spec.claims * failed
            info["metrics"] = _finite({k: v for k, v in result.metrics.items()
                                       if k != "wall_time"})
        return self._observation(), float(reward), bool(terminated), bool(truncated), info

    def render(self) -> Any:
        if self.render_mode != "rgb_array":
            return None
        plant = self.sim.plant
        if plant is None:
            raise RuntimeError("render() needs a reset() first")
        return plant.render()

    def close(self) -> None:
        self.sim.close()
        super().close()

    # ------------------------------------------------------------------ helpers

    def record_state(self, state: np.ndarray | None) -> None:
        """Record ``state`` (perceptions, references and outputs of the same controllers,
        e.g. a :class:`~hpct.gym.policy.Policy`'s hierarchy) with each step's command."""
        self._state = state

    def _values(self) -> np.ndarray:
        """This tick's readings (read anew after the run's last tick)."""
        sim = self.sim
        if sim.done and sim.plant is not None:
            return sim.plant.read(sim.read_names)
        return sim.reading()

    def _observation(self) -> np.ndarray:
        return self._values()[self.sim.observed_index[:len(self.observation_names)]].copy()

    def _reward(self) -> float:
        x = self._weights @ self._values()[self._reward_index]
        x = self._targets[min(self.sim.tick_index, self.sim.ticks - 1)] * self._is_error - x
        x = np.where(self._form == 0, np.abs(x), np.where(self._form == 1, x * x, x))
        total = self.reward_spec.alive + float(self._gain @ x)
        return total if np.isfinite(total) else -1e9

    def _fell(self) -> bool:
        plant = self.sim.plant
        if plant is None or "fell" not in self.full.resolved.interface.metrics:
            return False
        return bool(plant.metrics().get("fell"))


def _finite(value: Any) -> Any:
    """Metrics with NaN (a controller that did not run has no errors) as None."""
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value
