"""spec/schema.json, derived from the pydantic models (``python -m wallspec.spec.schema`` rewrites it)."""

from __future__ import annotations

import json
from pathlib import Path

from .document import SpecDocument

SCHEMA_PATH = Path(__file__).with_name("schema.json")


def render() -> str:
    schema = SpecDocument.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return json.dumps(schema, indent=2, sort_keys=True) + "\n"


if __name__ == "__main__":
    SCHEMA_PATH.write_text(render(), encoding="utf-8")
    print(f"wrote {SCHEMA_PATH}")
