"""The part of the gymnasium plant that imports gymnasium: making the env, checking its
spaces against the config's names, frames. Imported only when a run starts."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from hpct.backends.base import PlantError

if TYPE_CHECKING:
    from hpct.backends.gymnasium import GymParams


def _gymnasium() -> Any:
    try:
        import gymnasium
    except ImportError:
        raise PlantError("the gymnasium backend needs gymnasium: "
                               "pip install 'hpct[gym]'", ("plant", "backend")) from None
    return gymnasium


def make(env_id: str, params: GymParams, physics_dt: float, gui: bool) -> Any:
    """``gymnasium.make(env_id, **kwargs)``; a located PlantError if the id is not a
    registered env, the kwargs do not fit it, or ``physics_dt`` is not its step."""
    gym = _gymnasium()
    try:
        env = gym.make(env_id, render_mode="human" if gui else "rgb_array",
                       disable_env_checker=True, **params.env_kwargs)
    except gym.error.Error as exc:  # NameNotFound, VersionNotFound, NamespaceNotFound ...
        raise PlantError(f"{env_id!r} is not a registered Gymnasium env "
                               f"({_text(exc)})", ("plant", "model")) from None
    except TypeError as exc:  # a keyword argument the env does not take
        raise PlantError(f"{env_id}: {_text(exc)}", ("plant", "params")) from None
    own = _own_step(env)
    if own is not None and not math.isclose(own, physics_dt, rel_tol=1e-6):
        env.close()
        raise PlantError(f"{env_id} steps {own:g} s: set timing.physics_dt to {own:g} "
                               "(one physics step is one env step)", ("timing", "physics_dt"))
    return env


def _text(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _own_step(env: Any) -> float | None:
    """The env's own time step where it states one (MuJoCo's ``dt``, CartPole's ``tau``)."""
    inner = env.unwrapped
    for attr in ("dt", "tau"):
        value = getattr(inner, attr, None)
        if isinstance(value, int | float) and value > 0:
            return float(value)
    return None


def check_spaces(env: Any, params: GymParams, slots: list[tuple[int, str]]
                 ) -> tuple[int, np.ndarray]:
    """(observation size, the zero action) after checking the config's names fit the env."""
    gym = _gymnasium()
    obs_space, act_space = env.observation_space, env.action_space
    if not isinstance(obs_space, gym.spaces.Box):
        raise PlantError(f"{env.spec.id}: the observation is {obs_space}, not a Box "
                               "(flatten it with a wrapper first)", ("plant", "params"))
    size = int(np.prod(obs_space.shape))
    for i, entry in enumerate(params.observation):
        top = max(c for c, _ in entry.names())
        if top >= size:
            raise PlantError(f"{env.spec.id}: the observation has {size} components "
                                   f"(0 to {size - 1}), {entry.name!r} reads component {top}",
                                   ("plant", "params", "observation", i))
    if isinstance(act_space, gym.spaces.Discrete):
        if params.discrete is None:
            raise PlantError(f"{env.spec.id}'s actions are {act_space}: map them to "
                                   "actuator values with `discrete:`", ("plant", "params"))
        start, n = int(act_space.start), int(act_space.n)
        bad = [k for k in params.discrete if not start <= k < start + n]
        if bad:
            raise PlantError(f"{env.spec.id} has actions {start} to {start + n - 1}, "
                                   f"not {bad[0]}", ("plant", "params", "discrete"))
        return size, np.zeros(0)
    if not isinstance(act_space, gym.spaces.Box) or len(act_space.shape) != 1:
        raise PlantError(f"{env.spec.id}: actions are {act_space}; the backend drives "
                               "a Box vector or a Discrete space", ("plant", "params"))
    if params.discrete is not None:
        raise PlantError(f"{env.spec.id}'s actions are a Box vector: drop `discrete:`",
                               ("plant", "params", "discrete"))
    width = int(act_space.shape[0])
    for i, (slot, name) in enumerate(slots):
        if slot >= width:
            raise PlantError(f"{env.spec.id}: the action has {width} components, "
                                   f"{name!r} writes component {slot}",
                                   ("plant", "params", "action", i))
    low = np.asarray(act_space.low, dtype=float)
    high = np.asarray(act_space.high, dtype=float)
    zero = np.clip(np.zeros(width), low, high).astype(act_space.dtype)
    return size, zero


def frame(env: Any, size: tuple[int, int] | None) -> np.ndarray:
    """The env's ``rgb_array`` frame, resized to ``size`` (width, height) if given."""
    img = env.render()
    if img is None:
        raise PlantError(f"{env.spec.id} gives no rgb_array frame")
    img = np.asarray(img, dtype=np.uint8)
    if size is not None and (img.shape[1], img.shape[0]) != tuple(size):
        from PIL import Image

        img = np.asarray(Image.fromarray(img).resize((int(size[0]), int(size[1]))),
                         dtype=np.uint8)
    return img


def attribute(env: Any, path: str) -> float | None:
    """A numeric attribute of the unwrapped env by dotted path (None if absent or not a
    number)."""
    value: Any = None if env is None else env.unwrapped
    for part in path.split("."):
        value = getattr(value, part, None)
    if isinstance(value, bool | np.bool_):
        return float(value)
    return float(value) if isinstance(value, int | float | np.number) else None
