"""The Jinja2 environment shared by the emitters: strict, deterministic, with the filters
templates need. Templates live next to the emitter that fills them."""

from __future__ import annotations

from pathlib import Path

import jinja2

from .view import comment_text


def environment(template_dir: Path) -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(template_dir),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )
    env.filters["comment"] = comment_text
    return env
