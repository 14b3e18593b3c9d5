"""The JSON Schema of experiment files (for editors: `# yaml-language-server: $schema=`)."""

from __future__ import annotations

import json

from hpct.config.models import ExperimentConfig

SCHEMA_PATH = "schema/hpct.schema.json"


def schema() -> dict[str, object]:
    data = ExperimentConfig.model_json_schema()
    data["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    data["title"] = "hpct experiment"
    return data


def schema_text() -> str:
    return json.dumps(schema(), indent=2, sort_keys=True) + "\n"
