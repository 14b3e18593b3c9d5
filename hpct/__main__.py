"""The ``hpct`` command (and ``python -m hpct``): one BLAS thread, then the CLI."""

from __future__ import annotations

from hpct.threads import one_blas_thread


def main() -> None:
    one_blas_thread()  # before numpy loads its BLAS: importing the CLI loads numpy
    from hpct.cli import app

    app()


if __name__ == "__main__":
    main()
