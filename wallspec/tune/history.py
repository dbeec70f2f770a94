"""DIR/history.jsonl: one JSON line per candidate, appended and synced as soon as it is known.

A tune killed at any moment loses at most the line being written; ``load`` drops such a
torn last line, and the resumed tune replays the search from the lines it finds.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from wallspec.spec.jsonable import finite


class History:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.records: dict[str, dict[str, Any]] = {}  # candidate key -> its line

    def load(self) -> int:
        """Read the lines a previous run wrote (dropping a torn last line); returns how many."""
        if not self.path.exists():
            return 0
        raw = self.path.read_bytes()
        good = 0
        for line in raw.splitlines(keepends=True):
            if not line.endswith(b"\n"):
                break
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                break
            self.records[record["key"]] = record
            good += len(line)
        if good != len(raw):
            with self.path.open("r+b") as f:
                f.truncate(good)
        return len(self.records)

    def append(self, record: dict[str, Any]) -> None:
        record = finite(record)  # kept as written, so a resumed tune reads the same values
        self.records[record["key"]] = record
        line = json.dumps(record, allow_nan=False, separators=(",", ":")) + "\n"
        with self.path.open("a", encoding="utf-8") as f:
            f.write(line)
            f.flush()
            os.fsync(f.fileno())
