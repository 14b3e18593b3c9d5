"""The parameters of a controller that a controller one level up may drive.

A drive (``drives: [{target: CONTROLLER.PARAM}]``) routes an upper controller's output to
one of these instead of through the linkage: the bank's ``bias`` and the rate it moves at
(``bias_rate``), its gains ``kp``, ``ki``, ``kd``, and its ``reference``. The config check
(:mod:`hpct.config.semantic`) and the hierarchy (:mod:`hpct.control.hierarchy`) both read
this tuple; the order is the order drives are applied in. No imports, so the config
layer can name them without loading the tick.
"""

from __future__ import annotations

DRIVABLE: tuple[str, ...] = ("bias", "bias_rate", "kp", "ki", "kd", "reference")
