"""``hpct tune``: search a config's parameters for the best worst case over variants and
seeds (Optuna), every run through the sweep executors and store."""
