"""Experiment files: pydantic models, a loader with file:line errors, overrides."""

# configs built in code get the loader's messages: build hooks itself into the models
from hpct.config import build as _build  # noqa: F401
