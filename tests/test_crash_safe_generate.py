"""`wallspec generate` killed with SIGKILL at any moment leaves its output directory holding
exactly the complete old tree or exactly the complete new one, and the next run recovers.

Real timing, no patching: each trial forks a real `wallspec generate` (through the fork
server, so a trial does not pay the CLI's start-up) and kills it. Some kills come at fixed
very early moments (before and while the spec is proved), some at random moments of the
whole run, and most a few milliseconds after the writer's staging directory appears:
writing is a few percent of a run, so that is where kills must land to test anything. Those
home in on the swap, learning its moment from the kills so far, because just before it the
writer carries the files it does not own over into the new tree.
"""

from __future__ import annotations

import random
import shutil
import time
from pathlib import Path

import pytest

from tests.conftest import PAPER, ROOT
from tests.support.cli_server import CliServer

GENERATED = ROOT / "generated"
BUDGET_S = 12.0  # for the kill trials; a final rerun follows
MIN_TRIALS = 24
EARLY_DELAYS = (0.0, 0.001, 0.005, 0.02, 0.08)  # seconds after the start
RANDOM_TRIALS = 5  # at a random moment of the whole run
MID_WRITE_S = 0.01  # first guess of when, after its staging directory appears, the writer swaps
# Build outputs, caches and objects the generator does not own: the writer carries them over.
FOREIGN = {
    "rust/target/release/libwallfollow.rlib": b"\x7fELF build output",
    "python/.mypy_cache/x.json": b"{}",
    **{f"c/wallfollow-{i:03d}.o": bytes([i]) * 64 for i in range(160)},
}

Tree = dict[str, bytes | None]  # relative path -> content, None for a directory


def snapshot(root: Path) -> Tree:
    """Every file and directory under ``root``, nothing ignored."""
    return {p.relative_to(root).as_posix(): (None if p.is_dir() else p.read_bytes()) for p in sorted(root.rglob("*"))}


def fresh_copy(out: Path) -> Tree:
    """``out`` as a copy of generated/ without its caches, plus a few foreign files."""
    shutil.rmtree(out, ignore_errors=True)
    shutil.copytree(GENERATED, out, ignore=shutil.ignore_patterns("target", ".mypy_cache", "__pycache__", "build"))
    for rel, data in FOREIGN.items():
        (out / rel).parent.mkdir(parents=True, exist_ok=True)
        (out / rel).write_bytes(data)
    return snapshot(out)


def mixed(tree: Tree, old: Tree, new: Tree) -> str:
    """How ``tree`` differs from both ``old`` and ``new``, in a few words."""
    parts = []
    for label, other in (("old", old), ("new", new)):
        missing = sorted(set(other) - set(tree))
        extra = sorted(set(tree) - set(other))
        changed = sorted(p for p in set(tree) & set(other) if tree[p] != other[p])
        parts.append(f"vs {label}: missing {missing[:4]}, extra {extra[:4]}, changed {changed[:4]}")
    return "; ".join(parts)


def staging(out: Path) -> list[Path]:
    return sorted(out.parent.glob(f".{out.name}.staging-*"))


@pytest.mark.slow
def test_killed_generate_leaves_old_or_new_tree(cli: CliServer, tmp_path: Path) -> None:
    base = PAPER.read_text(encoding="utf-8")
    specs = {}
    for name, threshold in (("a", "0.5"), ("b", "0.6")):  # two edits, so every run changes the tree
        specs[name] = tmp_path / f"{name}.yaml"
        specs[name].write_text(base.replace("threshold_m: 0.7", f"threshold_m: {threshold}", 1), encoding="utf-8")
    out = tmp_path / "work" / "generated"
    original = fresh_copy(out)

    def generate(spec: str, kill_after: float | None = None, kill_when: Path | None = None) -> int:
        args = ("generate", str(specs[spec]), "--out", str(out))
        return cli.run(*args, cwd=ROOT, kill_after=kill_after, kill_when=kill_when).returncode

    # The complete tree each spec produces, from an uninterrupted run on a fresh copy.
    expected: dict[str, Tree] = {}
    durations = []
    for name in specs:
        assert fresh_copy(out) == original
        started = time.monotonic()
        assert generate(name) == 0
        durations.append(time.monotonic() - started)
        expected[name] = snapshot(out)
        assert expected[name] != original and staging(out) == []
        assert all(expected[name][rel] == data for rel, data in FOREIGN.items())  # carried over
    assert expected["a"] != expected["b"]

    # From the original tree, kill runs that move it towards a, b, a, ...
    assert fresh_copy(out) == original
    state, rng, duration, reach = original, random.Random(2020), max(durations), MID_WRITE_S
    seen = {"early": 0, "random": 0, "before the swap": 0, "after the swap": 0}
    trials, deadline = 0, time.monotonic() + BUDGET_S
    while trials < MIN_TRIALS or (
        time.monotonic() < deadline and not (seen["before the swap"] and seen["after the swap"])
    ):
        spec = "b" if state == expected["a"] else "a"
        if trials < len(EARLY_DELAYS):
            kind, delay, when = "early", EARLY_DELAYS[trials], None
        elif trials < len(EARLY_DELAYS) + RANDOM_TRIALS:
            kind, delay, when = "random", rng.uniform(0, duration * 1.1), None
        else:  # mostly around the swap, where foreign files are carried over; sometimes earlier
            share = rng.uniform(0.85, 1.15) if trials % 4 else rng.random()
            kind, delay, when = "mid-write", reach * share, out.parent / f".{out.name}.staging-"
        generate(spec, kill_after=delay, kill_when=when)
        trials += 1
        after = snapshot(out)
        assert after in (state, expected[spec]), (
            f"trial {trials}: {kind} kill at {delay:.4f} s left a mixed tree: {mixed(after, state, expected[spec])}"
        )
        if kind == "mid-write":
            kind = "before the swap" if after == state else "after the swap"
            reach *= 1.2 if after == state else 0.85  # settles at the swap: half the kills land past it
        seen[kind] += 1
        state = after
        if trials % 5 == 0:  # a run to the end recovers from whatever the kills left
            spec = "b" if state == expected["a"] else "a"
            assert generate(spec) == 0
            state = snapshot(out)
            assert state == expected[spec] and staging(out) == []
    assert seen["before the swap"] and seen["after the swap"], f"{trials} trials: {seen}"

    assert generate("a") == 0
    assert snapshot(out) == expected["a"]
    assert staging(out) == []
    assert sorted(p.name for p in out.parent.iterdir()) == [out.name]  # nothing else left beside it
