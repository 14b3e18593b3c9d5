"""Count the gait options set across the shipped configs (issue 26, acceptance 6): every
field of a `gait:` block other than the pattern or offsets, in each config as resolved
(its `extends:` chain applied), and the configs that set each.

    python docs/scripts/gait_options.py            # one line per option, then the count
"""

from __future__ import annotations

import collections
import sys
from pathlib import Path

import yaml

from hpct.config.loader import resolved_yaml

ROOT = Path(__file__).resolve().parents[2]


def options(configs: Path = ROOT / "configs") -> dict[str, list[str]]:
    """Each gait option set by a shipped config, with the names of the configs setting it."""
    used: dict[str, list[str]] = collections.defaultdict(list)
    for path in sorted(configs.glob("*.yaml")):
        data = yaml.safe_load(resolved_yaml(path))
        for level in data.get("levels", []):
            for name in sorted(set(level.get("gait") or {}) - {"pattern", "offsets"}):
                used[name].append(path.stem)
    return dict(sorted(used.items()))


def main() -> int:
    used = options()
    for name, configs in used.items():
        print(f"{name:15s} {len(configs):2d}  {' '.join(configs)}")
    print(f"{len(used)} distinct gait options")
    return 0


if __name__ == "__main__":
    sys.exit(main())
