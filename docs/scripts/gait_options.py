"""The gait options set across the shipped configs (issue 26, acceptance 6): each option
written in a ``gait:`` block of ``configs/*.yaml``, with the configs that write it.

    python docs/scripts/gait_options.py [--without CONFIG ...]
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]


def options(without: set[str]) -> dict[str, list[str]]:
    """Each gait option written in a shipped config, and the configs (sorted) writing it."""
    found: dict[str, set[str]] = defaultdict(set)
    for path in sorted((ROOT / "configs").glob("*.yaml")):
        if path.stem in without:
            continue
        for level in yaml.safe_load(path.read_text()).get("levels") or []:
            for name in (level.get("gait") or {}) if isinstance(level, dict) else {}:
                found[name].add(path.stem)
    return {name: sorted(found[name]) for name in sorted(found)}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--without", nargs="*", default=[])
    found = options(set(ap.parse_args().without))
    for name, configs in found.items():
        print(f"{name}: {', '.join(configs)}")
    print(f"{len(found)} distinct gait options")
    return 0


if __name__ == "__main__":
    sys.exit(main())
