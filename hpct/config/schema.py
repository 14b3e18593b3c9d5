"""The JSON Schema of experiment files (for editors: `# yaml-language-server: $schema=`)."""

from __future__ import annotations

import json
from typing import Any

from hpct.config.models import ExperimentConfig

SCHEMA_PATH = "schema/hpct.schema.json"


def schema() -> dict[str, object]:
    data = ExperimentConfig.model_json_schema()
    data["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    data["title"] = "hpct experiment"
    _add_extends(data)
    return data


def _add_extends(data: dict[str, Any]) -> None:
    """The loader's own keys (:mod:`hpct.config.extends`); a file with ``extends`` needs
    none of the required keys (its base has them)."""
    data["properties"]["extends"] = {
        "type": "string", "title": "Extends",
        "description": "the base config: a path relative to this file or a packaged "
                       "config's name; this file's keys are merged over it"}
    data["properties"]["remove"] = {
        "type": "array", "items": {"type": "string"}, "title": "Remove",
        "description": "paths (as for --set) of keys or list items of the base to delete"}
    data["anyOf"] = [{"required": ["extends"]}, {"required": data.pop("required")}]


def schema_text() -> str:
    return json.dumps(schema(), indent=2, sort_keys=True) + "\n"
