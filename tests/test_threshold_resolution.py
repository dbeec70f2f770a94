"""A threshold is compared with whole-millimetre range codes: one that rounds to 0 mm (a
subnormal 1e-310, or anything under 0.5 mm) is refused where it is written, and every threshold
that loads renders C that compiles under -Werror (no `r < 0u`, always false)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.conftest import PAPER
from wallspec.codegen.build import C_FLAGS
from wallspec.codegen.c import emit
from wallspec.codegen.view import build
from wallspec.spec import SpecError, load
from wallspec.spec.semantics import milli

WRITTEN = "  threshold_m: 0.7 "
LINE = 1 + PAPER.read_text(encoding="utf-8").splitlines().index(
    next(line for line in PAPER.read_text(encoding="utf-8").splitlines() if line.startswith(WRITTEN))
)


def _with_threshold(path: Path, value: str) -> Path:
    text = PAPER.read_text(encoding="utf-8")
    assert WRITTEN in text
    path.write_text(text.replace(WRITTEN, f"  threshold_m: {value} ", 1), encoding="utf-8")
    return path


@settings(max_examples=40, deadline=None)
@given(st.floats(min_value=5e-324, max_value=0.01, allow_subnormal=True))
def test_a_threshold_loads_only_when_it_is_at_least_one_millimetre(tmp_path_factory: pytest.TempPathFactory,
                                                                   value: float) -> None:
    path = _with_threshold(tmp_path_factory.mktemp("t") / "spec.yaml", repr(value))
    try:
        spec = load(path)
    except SpecError as e:
        assert value * 1000 < 0.5
        assert [(p.location.line, "threshold_m" in p.what) for p in e.problems] == [(LINE, True)]
        return
    assert value * 1000 >= 0.5 and milli(spec.threshold_m) >= 1  # half up, as the range codes round


@pytest.mark.parametrize("value", ["0.0005", "0.001"])
def test_the_smallest_thresholds_render_c_that_compiles(tmp_path: Path, value: str) -> None:
    files = emit(build(load(_with_threshold(tmp_path / "spec.yaml", value))))
    for name, text in files.items():
        (tmp_path / Path(name).name).write_text(text, encoding="utf-8")
    source = tmp_path / "wallfollow.c"
    assert "r < 0u" not in source.read_text(encoding="utf-8")
    build_ = subprocess.run(
        ["gcc", *C_FLAGS, "-Wtype-limits", "-c", "-o", str(tmp_path / "w.o"), str(source)],
        capture_output=True,
        text=True,
    )
    assert build_.returncode == 0, build_.stderr
