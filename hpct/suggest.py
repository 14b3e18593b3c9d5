""""Did you mean": the closest known name to a mistyped one, for error messages.

The one place hpct suggests a name; every message that says "(did you mean 'x'?)" calls
:func:`did_you_mean`. Standard library only, so any module, from the control core to the
command line, can import it.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` for the closest of ``choices``, or ``""`` if none is close
    (difflib's ratio below 0.6)."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""
