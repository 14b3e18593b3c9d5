"""Parameter sweeps: axes expanded into runs, executed locally or on Ray, stored in SQLite.

Modules: :mod:`~hpct.sweep.axes` (parse and expand axes), :mod:`~hpct.sweep.plan`
(sweep files, run ids), :mod:`~hpct.sweep.store` (SQLite), :mod:`~hpct.sweep.executors`
(supervised spawn pool, Ray), :mod:`~hpct.sweep.runner` (resume and record),
:mod:`~hpct.sweep.summary` (tables, export, plots); the commands are in :mod:`hpct.cli.sweep`.
"""
