"""`make fuzz`: the mutation fuzzing of tests/test_fuzz_loader.py, for as long as asked.

    .venv/bin/python tests/fuzz/run.py [--seconds 300] [--target all|spec|world] [--keep-going]
    .venv/bin/python tests/fuzz/run.py --replay build/fuzz/spec-0123456789ab.yaml

Runs batches of Hypothesis examples, each batch with a fresh seed, until the time is up,
and prints progress after every batch. On a failure Hypothesis shrinks it; the smallest
failing file is saved under build/fuzz/ (named spec-* or world-*, which --replay reads)
and the run stops with exit 1 (with --keep-going, at the end).
"""

from __future__ import annotations

import argparse
import hashlib
import random
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.fuzz.mutations import (  # noqa: E402
    WORLDS,
    Tally,
    check_spec_file,
    check_world_file,
    spec_mutations,
    world_mutations,
)

BATCH = 40  # examples per seed: a few seconds, so progress shows often
FAILURES = ROOT / "build" / "fuzz"


class Target:
    """One kind of input: its mutations, its property and what it has seen so far."""

    def __init__(self, name: str, strategy: st.SearchStrategy[bytes], check: Callable[[Path, Tally], None]) -> None:
        self.name = name
        self.strategy = strategy
        self.check = check
        self.tally = Tally()
        self.examples = 0

    def batch(self, scratch: Path, seed_value: int) -> bytes | None:
        """Run one batch; the shrunk failing input, or None when every example passed."""
        path = scratch / f"{self.name}.yaml"
        last: list[bytes] = []

        @seed(seed_value)
        @settings(max_examples=BATCH, deadline=None, database=None, suppress_health_check=list(HealthCheck))
        @given(self.strategy)
        def run(content: bytes) -> None:
            self.examples += 1
            last[:] = [content]
            path.write_bytes(content)
            self.check(path, self.tally)

        try:
            run()
        except Exception:  # Hypothesis re-raises the shrunk failure last, after replaying it
            return last[0] if last else b""
        return None

    def progress(self) -> str:
        t = self.tally
        return f"{self.name}: {self.examples} examples, {t.accepted} accepted, {t.refused} refused"


def _save(target: Target, content: bytes) -> Path:
    FAILURES.mkdir(parents=True, exist_ok=True)
    path = FAILURES / f"{target.name}-{hashlib.sha256(content).hexdigest()[:12]}.yaml"
    path.write_bytes(content)
    return path


def _targets(which: str) -> list[Target]:
    targets = []
    if which in ("all", "spec"):
        targets.append(Target("spec", spec_mutations(), check_spec_file))
    if which in ("all", "world"):
        try:
            import wallspec.sim.world  # noqa: F401
        except ImportError:
            print("world: wallspec.sim.world is not importable, skipping world files")
        else:
            if WORLDS.is_dir():
                targets.append(Target("world", world_mutations(), check_world_file))
    return targets


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=300, help="how long to fuzz (default 300)")
    parser.add_argument("--target", choices=["all", "spec", "world"], default="all")
    parser.add_argument("--seed", type=int, default=None, help="first seed (default: random)")
    parser.add_argument("--keep-going", action="store_true", help="after a failure, save it and go on")
    parser.add_argument("--replay", type=Path, help="run the property once on this file, showing the traceback")
    args = parser.parse_args(argv)
    if args.replay is not None:
        if args.replay.name.startswith("world"):
            check_world_file(args.replay)
        else:
            check_spec_file(args.replay)
        print(f"{args.replay}: passes")
        return 0
    targets = _targets(args.target)
    if not targets:
        print("nothing to fuzz")
        return 2
    rng = random.Random(args.seed)
    start = time.monotonic()
    failures: list[Path] = []
    with tempfile.TemporaryDirectory(prefix="wallspec-fuzz-") as tmp:
        while time.monotonic() - start < args.seconds and not (failures and not args.keep_going):
            for target in targets:
                seed_value = rng.randrange(2**32)
                failure = target.batch(Path(tmp), seed_value)
                if failure is not None:
                    failures.append(_save(target, failure))
                    print(f"FAIL {target.name} (seed {seed_value}): smallest failing input saved to {failures[-1]}")
            elapsed = time.monotonic() - start
            print(f"{elapsed:7.1f}s  " + "  |  ".join(t.progress() for t in targets), flush=True)
    for target in targets:
        common = sorted(target.tally.kinds.items(), key=lambda kv: -kv[1])[:8]
        if common:
            print(f"{target.name}: most frequent problems: " + "; ".join(f"{k} ({n})" for k, n in common))
    if failures:
        print(f"{len(failures)} failing inputs; replay one with: .venv/bin/python tests/fuzz/run.py --replay FILE")
        return 1
    print("no failures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
