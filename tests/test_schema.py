"""spec/schema.json is derived from the loader's models and is never stale."""

from __future__ import annotations

import json

from tests.conftest import PAPER, ROOT
from wallspec.spec.schema import SCHEMA_PATH, render


def test_schema_file_matches_the_models() -> None:
    assert SCHEMA_PATH.read_text(encoding="utf-8") == render(), "run `python -m wallspec.spec.schema`"


def test_specs_point_editors_at_the_schema() -> None:
    for spec in (PAPER, ROOT / "spec" / "current_only.yaml"):
        assert spec.read_text(encoding="utf-8").startswith("# yaml-language-server: $schema=schema.json\n")


def test_schema_forbids_unknown_keys_and_names_the_sections() -> None:
    schema = json.loads(render())
    assert schema["additionalProperties"] is False
    assert {"meta", "sensing", "states", "actions", "table", "counter", "initial", "invalid_input"} <= set(
        schema["required"]
    )
