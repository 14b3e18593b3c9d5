"""The ``hpct`` command (and ``python -m hpct``): one BLAS thread, then the CLI."""

from __future__ import annotations

import sys

from hpct.threads import one_blas_thread

INTERRUPTED = 130  # the exit code of a command stopped by Ctrl-C (128 + SIGINT)


def main() -> None:
    try:
        one_blas_thread()  # before numpy loads its BLAS: importing the CLI loads numpy
        from hpct.cli import app
    except KeyboardInterrupt:  # Ctrl-C while starting up: nothing has run yet
        print("hpct: interrupted before the command started", file=sys.stderr)
        raise SystemExit(INTERRUPTED) from None
    app()


if __name__ == "__main__":
    main()
