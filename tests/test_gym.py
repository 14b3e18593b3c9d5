"""hpct's plants as Gymnasium environments and a hierarchy as a policy (issue 28)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

import hpct  # noqa: E402
import hpct.gym  # noqa: E402
from hpct.experiment import load  # noqa: E402
from hpct.packaged import names  # noqa: E402

SHORT = 0.2  # s: the checker takes a few steps and resets only


def _short(name: str) -> list[str]:
    """A duration the config's own events allow, as short as it lets."""
    ticks = 5 * load(name).resolved.control_dt  # a gym env's tick may be long (1 s)
    return [f"timing.duration={max(SHORT, _latest(name), ticks)}"]


def _latest(name: str) -> float:
    """The latest disturbance or window start of a config (validation needs them inside)."""
    model = load(name).model
    times = [d.at for d in model.disturbances if d.at is not None]
    times += [d.random.start for d in model.disturbances if d.random is not None]
    times += [e.window[0] for e in model.expect if e.window is not None]
    if model.metrics.plant_window is not None:
        times.append(model.metrics.plant_window[0])
    return max(times, default=0.0) + 0.1


def _level(name: str) -> str:
    """The second level from the top (the top one's references are the action)."""
    levels = load(name).resolved.levels
    return levels[min(1, len(levels) - 1)].name


HEAVY = {"mini_cheetah", "laikago"}  # a URDF built anew at each of the checker's resets


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in HEAVY else n
                                  for n in names()])
def test_every_packaged_config_is_a_valid_env_for_both_action_kinds(name: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # unbounded boxes are warned about, not refused
        env = gymnasium.make(f"hpct/{name}", overrides=_short(name))
        check_env(env.unwrapped, skip_render_check=True)
        env.close()
        env = hpct.gym.make(name, action=f"level:{_level(name)}", overrides=_short(name))
        check_env(env, skip_render_check=True)
        env.close()


def test_an_episode_with_the_hierarchy_as_policy_gives_the_metrics_of_hpct_run():
    overrides = ["timing.duration=3.0", "metrics.plant_window=[1.0, null]"]
    env = gymnasium.make("hpct/quadruped_walk", overrides=overrides)
    policy = hpct.Policy("quadruped_walk", env=env)
    observation, _ = env.reset(seed=0)
    policy.reset()
    done = False
    while not done:
        observation, _, terminated, truncated, info = env.step(policy(observation))
        done = terminated or truncated
    assert truncated and not terminated
    expected = load("quadruped_walk", overrides).run().metrics
    expected.pop("wall_time")
    assert info["metrics"] == expected
    env.close()


def test_a_random_action_episode_of_the_legged_robot_ends_terminated_when_it_falls():
    env = gymnasium.make("hpct/quadruped", overrides=["timing.duration=8.0"])
    env.action_space.seed(0)
    env.reset(seed=0)
    terminated = truncated = False
    steps = 0
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(env.action_space.sample())
        steps += 1
    assert terminated and not truncated
    assert info["metrics"]["plant"]["fell"] is True
    assert steps < env.unwrapped.sim.ticks
    env.close()


def test_the_ids_name_every_packaged_config_and_the_module_prefix_imports_them():
    assert hpct.gym.register_envs() == [f"hpct/{n}" for n in names()]
    env = gymnasium.make("hpct.gym:hpct/two_leg")
    assert env.unwrapped.action_names == ["leg_x.force", "leg_y.force"]
    env.close()


def test_level_actions_reward_terms_seeds_and_frames():
    reward = {"terms": [{"error": "bob_x"}, {"signal": "pole.angle", "weight": -0.1,
                                              "form": "square"}], "alive": 1.0}
    env = hpct.gym.make("pendulum", action="level:bob_velocity", reward=reward,
                        render_mode="rgb_array", overrides=["timing.duration=10"])
    assert env.action_names == ["bob_vx"]
    first, _ = env.reset(seed=4)
    frame = env.render()
    assert frame.ndim == 3 and frame.dtype == np.uint8
    obs, r, *_ = env.step(np.array([0.0]))
    i = env.observation_names.index
    expected = 1.0 - abs(0.0 - obs[i("bob.x")]) - 0.1 * obs[i("pole.angle")] ** 2
    assert r == pytest.approx(expected)
    again, _ = env.reset(seed=4)
    assert np.array_equal(first, again)
    with pytest.raises(ValueError, match="did you mean 'bob_velocity'"):
        hpct.gym.make("pendulum", action="level:bob_velocty")


def test_the_hierarchy_above_a_level_as_policy_equals_the_run():
    overrides = ["timing.duration=10"]
    env = hpct.gym.make("pendulum", action="level:lean", overrides=overrides)
    policy = hpct.Policy("pendulum", env=env)
    observation, _ = env.reset()
    policy.reset()
    done = False
    while not done:
        observation, _, terminated, truncated, info = env.step(policy(observation))
        done = terminated or truncated
    whole = load("pendulum", overrides).run()
    assert info["metrics"]["plant"] == whole.metrics["plant"]
