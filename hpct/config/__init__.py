"""Experiment files: pydantic models, a loader with file:line errors, overrides."""
