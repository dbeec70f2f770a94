"""The review of SPEC against best.yaml on the held-out rooms under one fault setting, written
into DIR/review/SETTING/: the same `wallspec review` a pull request gets (review.md,
review.html, review.json, review.lcov), run on the tune's executor."""

from __future__ import annotations

from pathlib import Path

from wallspec.codegen.build import cache_dir
from wallspec.review.collect import collect
from wallspec.review.render import write
from wallspec.sim.campaign import Faults
from wallspec.sim.executor import Executor
from wallspec.sim.jobs import Place
from wallspec.spec import load
from wallspec.spec.project import generated_dir


def review(
    spec_path: Path,
    best_path: Path,
    seeds: tuple[int, ...],
    faults: Faults,
    max_time_s: float,
    executor: Executor,
    out: Path,
) -> Path:
    """``out``/review.md (and its siblings) for the held-out rooms ``seeds``."""
    specs = (load(spec_path), load(best_path))
    result = collect(
        specs,
        (str(spec_path), str(best_path)),
        [Place(room=s) for s in seeds],
        list(seeds),
        impl="c",
        faults=faults,
        max_time_s=max_time_s,
        out_dir=out,
        generated=generated_dir(spec_path),
        build=cache_dir(spec_path),
        executor=executor,
    )
    return write(result, out)[0]
