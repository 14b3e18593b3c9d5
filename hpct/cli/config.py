"""``hpct config``: the resolved config, its bases merged and the overrides applied."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from hpct.cli.common import CONFIG_HELP, SetOpt, report, resolve
from hpct.config.errors import ConfigError


def config(
    config: Annotated[Path, typer.Argument(help=CONFIG_HELP)],
    set_: SetOpt = None,
) -> None:
    """Print the config as it runs (`extends:` bases merged, --set applied), as YAML."""
    from hpct.config.loader import resolved_yaml

    try:
        text = resolved_yaml(resolve(config), set_ or [])
    except ConfigError as exc:
        raise report(exc) from None
    sys.stdout.write(text)
