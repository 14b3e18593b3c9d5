"""Physics backends behind one plant contract (see :mod:`hpct.backends.base`)."""
