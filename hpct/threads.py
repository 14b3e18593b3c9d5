"""One BLAS thread per process unless the user says otherwise.

A run's linear algebra is small (3x3 solves, 12x12 eigenproblems): a multi-threaded BLAS
only adds hand-offs, and on a loaded machine a 3x3 solve then takes milliseconds. The
variables are read when numpy loads its BLAS, so :func:`one_blas_thread` must run before
the first ``import numpy``: the ``hpct`` command (``hpct/__main__.py``) calls it before it
imports the CLI; sweep workers inherit the variables. Importing hpct as a library changes
nothing.
"""

from __future__ import annotations

import os

THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def one_blas_thread() -> None:
    """Set each variable to 1 where the environment does not already set it."""
    for name in THREAD_VARS:
        os.environ.setdefault(name, "1")
