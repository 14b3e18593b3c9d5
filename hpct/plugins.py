"""Plug-ins found through entry points, loaded once per group: plants (``hpct.plants``),
terrain kinds (``hpct.terrains``), gait patterns (``hpct.gait_patterns``).

Each registry keeps one :class:`EntryPoints` for its group. A plug-in that fails to load
or to register is recorded with the reason (a broken plug-in must not break hpct) and
named in the registry's "unknown name" messages. Standard library only.
"""

from __future__ import annotations

import importlib.metadata
from collections.abc import Callable


class EntryPoints:
    """One group's entry points, each handed to ``add`` the first time any is asked for."""

    def __init__(self, group: str, add: Callable[[importlib.metadata.EntryPoint], object]
                 ) -> None:
        self.group = group
        self.add = add
        self.broken: dict[str, str] = {}  # entry point -> why it was not registered
        self.loaded = False

    def discover(self) -> None:
        """Register the group's entry points (once); record the ones that fail."""
        if self.loaded:
            return
        self.loaded = True
        for ep in importlib.metadata.entry_points(group=self.group):
            try:
                self.add(ep)
            except Exception as exc:  # a broken plug-in must not break hpct
                self.broken[ep.name] = f"{ep.value}: {type(exc).__name__}: {exc}"
