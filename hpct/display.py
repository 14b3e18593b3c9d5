"""How hpct objects show in a notebook: ``_repr_html_`` asks the viz layer for the HTML.

The pictures (trace plots, hierarchy diagrams) are drawn by :mod:`hpct.viz.notebook`,
above the layers of the objects shown; as the plant registry names each plant's module
by a string and imports it only to run, this names the viz module and imports it only when
a notebook asks for a picture.
"""

from __future__ import annotations

import importlib
from typing import Any

PROVIDER = "hpct.viz.notebook"


def html(kind: str, obj: Any) -> str:
    """``kind`` (``result``, ``config``) as HTML, from :data:`PROVIDER`'s ``KIND_html``."""
    return str(getattr(importlib.import_module(PROVIDER), f"{kind}_html")(obj))
