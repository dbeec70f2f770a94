"""Write a review: review.md (verdict first, fits a CI job summary), review.html
(self-contained), review.json, review.lcov, the two reviewed specs and the flipped worlds'
files and figures, all together into one directory."""

from __future__ import annotations

import base64
import json
from pathlib import Path
from typing import Any

import jinja2

from wallspec.codegen.writer import write_tree
from wallspec.spec.jsonable import finite

from .cells import lcov
from .collect import Review

_LOADER = jinja2.FileSystemLoader(Path(__file__).parent)
_MD = jinja2.Environment(loader=_LOADER, trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)
_HTML = jinja2.Environment(loader=_LOADER, trim_blocks=True, lstrip_blocks=True, autoescape=True)


def _pct(value: Any) -> str:
    return "—" if value is None else f"{100 * value:.1f}%"


for _env in (_MD, _HTML):
    _env.filters.update(pct=_pct)


def verdict_line(review: Review) -> str:
    d = review.data
    o = d["outcome"]
    return (
        f"{d['verdict']}: strict laps {o['old']['laps']}/{o['worlds']} -> {o['new']['laps']}/{o['worlds']}; "
        + "; ".join(d["reasons"])
    )


def review_json(review: Review) -> dict[str, Any]:
    data: dict[str, Any] = finite(review.data)
    return data


def _source(label: str) -> str:
    """The spec's path in the work tree: PATH of REV:PATH, else the file as given."""
    return label if Path(label).exists() else label.partition(":")[2] or label


def write(review: Review, out: Path) -> list[Path]:
    data = review_json(review)
    line = verdict_line(review)
    images = {name: base64.b64encode(png).decode() for name, png in review.figures.items() if name.endswith(".png")}
    context = {"d": data, "verdict_line": line, "images": images}
    old, new = review.specs
    files = {
        "review.md": _MD.get_template("review.md.j2").render(context).encode(),
        "review.html": _HTML.get_template("review.html.j2").render(context).encode(),
        "review.json": (json.dumps(data, indent=2, allow_nan=False, default=str) + "\n").encode(),
        "review.lcov": lcov(new, review.counts[1], _source(review.labels[1]), "review").encode(),
        "specs/old.yaml": Path(old.path).read_bytes(),
        "specs/new.yaml": Path(new.path).read_bytes(),
        **review.figures,
    }
    write_tree(out, files)
    return [out / name for name in ("review.md", "review.html", "review.json", "review.lcov")]
