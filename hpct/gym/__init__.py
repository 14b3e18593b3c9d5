"""hpct's plants as Gymnasium environments (``pip install 'hpct[gym]'``).

``import hpct.gym`` registers ``hpct/NAME`` for every packaged config, so
``gymnasium.make("hpct/pendulum")`` works after it (or in one step,
``gymnasium.make("hpct.gym:hpct/pendulum")``, which imports this module first).
:func:`make` builds the same environment from any config: a file, a packaged name, or an
``hpct.Config`` built in code. See :class:`hpct.gym.env.HpctEnv` for the observation,
action, reward and termination, and :class:`hpct.gym.policy.Policy` for a hierarchy as
the policy.
"""

from __future__ import annotations

from typing import Any

from hpct.gym.env import HpctEnv
from hpct.gym.policy import Policy
from hpct.gym.reward import Reward, Term

__all__ = ["HpctEnv", "Policy", "Reward", "Term", "make", "register_envs"]


def make(config: Any, **kwargs: Any) -> HpctEnv:
    """The environment of ``config`` (file, packaged name, ``hpct.Config`` or
    ``Experiment``); ``kwargs`` as :class:`HpctEnv` takes them."""
    return HpctEnv(config, **kwargs)


def register_envs() -> list[str]:
    """Register ``hpct/NAME`` for every packaged config (again: a no-op); returns the ids."""
    import gymnasium

    from hpct.packaged import names

    ids = []
    for name in names():
        env_id = f"hpct/{name}"
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="hpct.gym.env:HpctEnv",
                               kwargs={"config": name}, disable_env_checker=False)
        ids.append(env_id)
    return ids


register_envs()
