"""The ``hpct`` command line (:data:`app`). Each module holds one command family and only
parses options, calls the library and prints; :mod:`hpct.cli.app` registers them and
:mod:`hpct.cli.common` holds what they share (consoles, exit codes, one-line refusals).
Exit codes: 0 ok; 1 an expectation failed or a run failed; 2 bad input; 130 interrupted."""

from __future__ import annotations

from hpct.cli.app import app

__all__ = ["app"]
