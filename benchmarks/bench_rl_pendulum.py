"""PPO (Stable-Baselines3, CPU) on ``hpct/pendulum`` against the HPCT hierarchy on the same
env and seeds: return, the bob's settling, the number of parameters (issue 28).

Run: nice python benchmarks/bench_rl_pendulum.py [--minutes 13] [--seeds 0,1,2]
(needs ``pip install stable-baselines3``; training stops at the wall-clock budget).

The env is ``hpct.gym.make("pendulum", reward={"terms": [{"error": "bob_x"}]})``: the
action is the cart force (bounded to the plant's 60 N, rescaled to [-1, 1] for PPO), the
observation the cart-pole's nine signals, the reward -|bob x error| per 4 ms tick (the bob
is sent to +1 m at 1 s and to -1 m at 15 s, pushed at 9 s; a fall costs -12,000). PPO
acts every ``REPEAT`` ticks (the same action held), so an episode of 24 s is 1,200
decisions; the hierarchy acts every tick. Both are scored on the per-tick reward summed
over the episode, and on the config's bob settling metrics from the episode's ``info["metrics"]``.
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import gymnasium
import numpy as np

import hpct
import hpct.gym

REPEAT = 5  # ticks per PPO decision (20 ms)
# -|bob x error| per tick; a fall ends the episode with -2 per tick of the run (6,000 ticks:
# as if the bob were 2 m off for all of it), so that falling early never pays
REWARD = {"terms": [{"error": "bob_x"}], "fall": -12_000.0}


class Repeat(gymnasium.Wrapper):  # type: ignore[type-arg]
    """Hold each action for ``REPEAT`` ticks; rewards summed."""

    def step(self, action: Any) -> Any:
        total = 0.0
        for _ in range(REPEAT):
            obs, reward, terminated, truncated, info = self.env.step(action)
            total += float(reward)
            if terminated or truncated:
                break
        return obs, total, terminated, truncated, info


def make_env() -> gymnasium.Env:  # type: ignore[type-arg]
    env = hpct.gym.make("pendulum", reward=REWARD, action_bounds=(-60.0, 60.0))
    return Repeat(gymnasium.wrappers.RescaleAction(env, -1.0, 1.0))


def episode(env: Any, act: Any, seed: int, on_reset: Any = None) -> dict[str, Any]:
    """One episode from ``seed``; ``on_reset`` runs after the env's reset (a Policy's)."""
    obs, _ = env.reset(seed=seed)
    if on_reset is not None:
        on_reset()
    total, done, info = 0.0, False, {}
    while not done:
        obs, reward, terminated, truncated, info = env.step(act(obs))
        total += float(reward)
        done = terminated or truncated
    bob = info["metrics"]["controllers"]["bob_x"]
    return {"seed": seed, "return": total, "status": info["metrics"]["status"],
            "terminated": bool(terminated), "bob_rms_error": bob["rms_error"],
            "settling_times": bob["settling_times"], "final_error": bob["final_error"],
            "claims_held": sum(e["passed"] for e in info["metrics"]["expectations"]),
            "claims": len(info["metrics"]["expectations"])}


def hierarchy_params() -> int:
    """Numbers the hierarchy is set by: every non-default gain, limit, rate blend time
    constant and linkage weight."""
    model = hpct.load("pendulum").model
    count = 0
    for level in model.levels:
        for c in level.controllers:
            count += sum(1 for k in ("kp", "ki", "kd", "limit", "rate_blend")
                         if getattr(c, k) is not None)
        if level.linkage is not None and level.linkage.kind == "matrix":
            count += int(np.size(level.linkage.matrix))
    return count


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--minutes", type=float, default=13.0)
    parser.add_argument("--seeds", default="0,1,2")
    parser.add_argument("--out", default=None, help="write the numbers as JSON here")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    try:
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.callbacks import BaseCallback
    except ImportError as exc:
        raise SystemExit(f"needs stable-baselines3 (and torch): {exc}") from None
    torch.set_num_threads(1)

    class Budget(BaseCallback):
        def __init__(self, seconds: float) -> None:
            super().__init__()
            self.deadline = time.perf_counter() + seconds

        def _on_step(self) -> bool:
            return time.perf_counter() < self.deadline

    started = time.perf_counter()
    model = PPO("MlpPolicy", make_env(), seed=0, device="cpu", verbose=0)
    model.learn(total_timesteps=10_000_000, callback=Budget(60 * args.minutes))
    trained = time.perf_counter() - started
    params = sum(p.numel() for p in model.policy.parameters())

    env = make_env()
    ppo = [episode(env, lambda o: model.predict(o, deterministic=True)[0], s) for s in seeds]
    raw = hpct.gym.make("pendulum", reward=REWARD)
    policy = hpct.Policy("pendulum", env=raw)
    hier = [episode(raw, policy, s, policy.reset) for s in seeds]
    out = {"ppo": {"timesteps": int(model.num_timesteps), "decisions_per_tick": 1 / REPEAT,
                   "train_seconds": trained, "parameters": params, "episodes": ppo},
           "hpct": {"parameters": hierarchy_params(), "episodes": hier}}
    text = json.dumps(out, indent=1)
    print(text)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
