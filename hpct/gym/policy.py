"""A hierarchy as a Gymnasium policy: ``action = policy(observation)``.

``hpct.Policy(config, env=env)`` builds the config's hierarchy and, each call, reads the
signals it perceives out of the observation, ticks the hierarchy once with the config's
references at that tick, and returns the action:

- for an :class:`~hpct.gym.env.HpctEnv` with ``action="actuators"``, the bottom level's
  outputs (the actuator commands); with ``action="level:NAME"``, the references the
  hierarchy sets for level NAME (the whole hierarchy is ticked; only those are used);
- for any other env, such as the ``gymnasium`` backend's (a Gymnasium env run as an hpct
  plant), the actuator commands, the env's observation being read as the plant's
  signals. **The seam**: the observation's entries are named by ``observation`` and the
  action's by ``action``; by default they are the plant interface's ``signals`` and
  ``actuators`` in order (``hpct list`` shows them), which is how a backend that wraps a
  Gymnasium env names them. The env's observation must be a flat vector (a ``Box``).

Given an hpct env, the policy also hands its hierarchy's state to the env, so the
episode's ``info["metrics"]`` has the controllers' metrics of ``hpct run``. Linkages
evaluated from the plant's jacobian need ``env`` (an hpct env: its plant).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from hpct.experiment import ConfigLike, experiment_of
from hpct.simulation import Streams


class Policy:
    """The hierarchy of ``config`` mapping observations to actions; ``env``: the env it
    acts in (an :class:`~hpct.gym.env.HpctEnv`, or any env whose observation and action
    are named by ``observation`` and ``action``, see the module's doc)."""

    def __init__(self, config: ConfigLike, *, env: Any = None, seed: int | None = None,
                 observation: Sequence[str] | None = None,
                 action: Sequence[str] | None = None) -> None:
        self.experiment = experiment_of(config, seed)
        self.env = getattr(env, "unwrapped", env)
        r = self.experiment.resolved
        hpct_env = self.env is not None and hasattr(self.env, "observation_names")
        self.observation_names = list(observation) if observation is not None else (
            self.env.observation_names if hpct_env else list(r.interface.signals))
        kind = self.env.action_kind if hpct_env else "actuators"
        self.kind = kind
        missing = [s for s in self.experiment.base_signals if s not in self.observation_names]
        if missing:
            raise ValueError(f"the observation lacks signals the hierarchy perceives: "
                             f"{', '.join(missing)}")
        self._take = np.array([self.observation_names.index(s)
                               for s in self.experiment.base_signals], dtype=int)
        if kind == "actuators":
            names = list(action) if action is not None else list(self.experiment.actuators)
            self._give = np.array([self.experiment.actuators.index(a) for a in names], int)
            self._span: slice | None = None
        else:
            level = kind.removeprefix("level:")
            levels = [lv.name for lv in r.levels]
            start = sum(len(lv.controllers) for lv in r.levels[:levels.index(level)])
            n = len(r.levels[levels.index(level)].controllers)
            self._span = slice(start, start + n)
        self.ticks = round(r.model.timing.duration / r.control_dt)
        self._own = self.experiment.reference_table(np.arange(self.ticks) * r.control_dt)
        self.reset()

    def reset(self, seed: int | None = None) -> None:
        """Start again (at the next episode): the seed of the linkages' noise is ``seed``,
        else the env's current one, else the config's."""
        if seed is None:
            seed = getattr(self.env, "seed_used", None)
        streams = Streams.from_seed(self.experiment.seed if seed is None else seed)
        plant = getattr(getattr(self.env, "sim", None), "plant", None)
        try:
            self.hierarchy = self.experiment.build_hierarchy(plant, streams.noise)
        except ValueError as exc:
            raise ValueError(f"{exc}: give the policy the hpct env (env=...)") from None
        self.k = 0
        if self.kind == "actuators" and hasattr(self.env, "record_state"):
            self.env.record_state(self.hierarchy.buffer)

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        """One tick of the hierarchy on ``observation``; the action."""
        signals = np.asarray(observation, dtype=float)[self._take]
        command = self.hierarchy.tick(signals, self._own[min(self.k, self.ticks - 1)])
        self.k += 1
        if self._span is not None:
            return self.hierarchy.references[self._span].copy()
        return command[self._give]

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """Stable-Baselines3's policy interface (``evaluate_policy`` takes it)."""
        return self(observation), state
