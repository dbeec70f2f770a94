"""`wallspec review OLD NEW` end to end: real runs of the C target, few worlds, short runs."""

from __future__ import annotations

import json
import shutil
import subprocess
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.conftest import PAPER, ROOT, run_cli
from wallspec.sim.world import builtin_world_names

FEW = ("--rooms", "2", "--max-time", "200")
ROW_2 = "    2: [forward, forward, forward, right, forward, right, fx, fx]"
ROW_1 = "    1: [forward, left, fx, right, left, right, fx, fx]"


def _review(
    old: str, new: str, out: Path, *extra: str, cwd: Path = ROOT
) -> tuple[subprocess.CompletedProcess[str], dict]:  # type: ignore[type-arg]
    proc = run_cli("review", old, new, *FEW, "--out", str(out), *extra, cwd=cwd)
    data = json.loads((out / "review.json").read_text(encoding="utf-8")) if (out / "review.json").exists() else {}
    return proc, data


def test_self_review_is_no_significant_change(tmp_path: Path) -> None:
    proc, data = _review(str(PAPER), str(PAPER), tmp_path / "r")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0].startswith("no significant change:")
    assert (tmp_path / "r" / "review.md").read_text(encoding="utf-8").startswith("# no significant change:")
    assert data["verdict"] == "no significant change" and data["flips"] == [] and data["outcome"]["mcnemar_p"] == 1.0
    assert data["outcome"]["worlds"] == 7  # five built-in worlds and two rooms
    assert all(r["old"]["actions_sha256"] == r["new"]["actions_sha256"] for r in data["runs"])
    fired = [r["world"] for r in data["runs"] if r["new"]["guard_scans"]]
    assert data["outcome"]["old"]["guard_worlds"] == data["outcome"]["new"]["guard_worlds"] == fired
    assert data["outcome"]["new"]["guard_scans"] == sum(r["new"]["guard_scans"] for r in data["runs"])
    md = (tmp_path / "r" / "review.md").read_text(encoding="utf-8")
    if fired:
        line = f"lowered the forward speed in {data['outcome']['new']['guard_scans']} scans, in {len(fired)}/7 worlds"
        assert f"- collision guard, NEW: {line}: {', '.join(fired)}" in md
    else:
        assert "- collision guard, NEW: never fired" in md
    old = sum(c["old_count"] for rows in data["grid"]["directions"].values() for row in rows for c in row["cells"])
    new = sum(c["new_count"] for rows in data["grid"]["directions"].values() for row in rows for c in row["cells"])
    assert old == new > 0


def test_the_review_says_where_each_side_leant_on_the_guard(tmp_path: Path) -> None:
    # the paper's rules fire the guard in the side-vertex world; with the guard off they cannot
    off = tmp_path / "guard_off.yaml"
    off.write_text(PAPER.read_text(encoding="utf-8") + "\nsafety:\n  guard: false\n", encoding="utf-8")
    side = str(ROOT / "tests" / "fixtures" / "worlds" / "side_vertex.yaml")
    out = tmp_path / "r"
    run_cli("review", str(off), str(PAPER), "--rooms", "0", "--worlds", side, "--max-time", "20", "--out", str(out))
    data = json.loads((out / "review.json").read_text(encoding="utf-8"))
    old, new = data["outcome"]["old"], data["outcome"]["new"]
    assert old["guard_worlds"] == [] and old["guard_scans"] == 0
    assert new["guard_worlds"] == [side] and new["guard_scans"] == data["runs"][0]["new"]["guard_scans"] > 0
    line = f"lowered the forward speed in {new['guard_scans']} scans, in 1/1 worlds: {side}"
    assert f"- collision guard, NEW: {line}" in (out / "review.md").read_text(encoding="utf-8")
    assert "- collision guard, OLD: never fired" in (out / "review.md").read_text(encoding="utf-8")
    assert f"Collision guard, NEW: {line}" in (out / "review.html").read_text(encoding="utf-8")


def test_a_lap_breaking_edit_is_worse_and_lists_the_broken_rooms(
    tmp_path: Path, edited_spec: Callable[..., Path]
) -> None:
    broken = edited_spec((ROW_2, "    2: [right, right, right, right, right, right, fx, fx]"))
    proc, data = _review(str(PAPER), str(broken), tmp_path / "r")
    assert proc.returncode == 1, proc.stderr
    assert proc.stdout.startswith("worse:")
    assert data["verdict"] == "worse" and data["outcome"]["broken"]
    md = (tmp_path / "r" / "review.md").read_text(encoding="utf-8")
    assert f"broken by NEW: {', '.join(data['outcome']['broken'])}" in md
    for flip in data["flips"]:
        assert (tmp_path / "r" / flip["figures"][0]).stat().st_size > 1000
        assert "--spec" in flip["replay"]["new"]
    reasons = {r["new"]["failure"]["reason"] for r in data["runs"] if r["new"]["failure"]}
    assert reasons and reasons <= {
        "collision",
        "timeout",
        "spinning",
        "dithering",
        "stuck",
        "never_back",
        "wrong_heading",
        "incomplete_coverage",
    }


def test_an_edit_that_never_fires_cannot_be_judged(tmp_path: Path, edited_spec: Callable[..., Path]) -> None:
    # k = 8 (dead end) after k1 = 2 and k1 = 4: the robot never meets a dead end right after a wall
    edit = edited_spec(
        ("    8: [fx, right, fx, left, right, left, fx, fx]", "    8: [fx, left, fx, right, right, left, fx, fx]")
    )
    proc, data = _review(str(PAPER), str(edit), tmp_path / "r", "--rooms", "0", "--worlds", "corners")
    assert proc.returncode == 3, proc.stderr
    assert data["verdict"] == "not exercised" and proc.stdout.startswith("not exercised: ")
    assert data["reasons"][0].startswith("cannot judge: ")
    html = (tmp_path / "r" / "review.html").read_text(encoding="utf-8")
    assert 'class="v-unjudged">not exercised:' in html and "The review cannot judge these entries" in html
    silent = {(c["k"], c["k1"], c["direction"]) for c in data["not_exercised"]}
    changed = {(c["k"], c["k1"], c["direction"]) for c in data["diff"]["changes"]}
    assert silent and silent <= changed
    counts = {
        (c["k"], c["k1"], way): c["old_count"] + c["new_count"]
        for way, rows in data["grid"]["directions"].items()
        for row in rows
        for c in row["cells"]
    }
    assert all(counts[cell] == 0 for cell in silent)
    md = (tmp_path / "r" / "review.md").read_text(encoding="utf-8")
    assert md.startswith("# not exercised: ") and "this edit is not exercised by any simulated room" in md


def test_an_invalid_input_edit_is_never_exercised(tmp_path: Path, edited_spec: Callable[..., Path]) -> None:
    edit = edited_spec(("  history: keep", "  history: reset"))
    proc, data = _review(str(PAPER), str(edit), tmp_path / "r", "--rooms", "0", "--worlds", "corners")
    assert proc.returncode == 3, proc.stderr
    assert [p["name"] for p in data["not_exercised_parameters"]] == ["invalid_input.history"]
    assert "`invalid_input.history` took effect in no run" in (tmp_path / "r" / "review.md").read_text(encoding="utf-8")


def test_a_motion_edit_is_in_the_semantic_diff_and_exercised(tmp_path: Path, edited_spec: Callable[..., Path]) -> None:
    edit = edited_spec(("  follow_distance_m: 0.7", "  follow_distance_m: 0.5"))
    proc, data = _review(str(PAPER), str(edit), tmp_path / "r", "--rooms", "0", "--worlds", "corners")
    assert proc.returncode in (0, 1), proc.stderr
    assert "  motion.follow_distance_m: 0.7 -> 0.5" in data["diff_text"]
    assert data["not_exercised_parameters"] == [] and data["verdict"] != "not exercised"


def test_lcov_counts_the_table_rows_of_the_spec(tmp_path: Path) -> None:
    proc, _ = _review(str(PAPER), str(PAPER), tmp_path / "r", "--rooms", "0", "--worlds", "corners")
    assert proc.returncode == 0, proc.stderr
    text = (tmp_path / "r" / "review.lcov").read_text(encoding="utf-8")
    assert text.startswith("TN:review\nSF:") and text.rstrip().endswith("end_of_record")
    lines = PAPER.read_text(encoding="utf-8").splitlines()
    row2 = next(i for i, line in enumerate(lines, start=1) if line == ROW_2)
    da = {int(a): int(b) for a, b in (line[3:].split(",") for line in text.splitlines() if line.startswith("DA:"))}
    assert da[row2] > 0  # following the left wall of corners
    assert sum(line.startswith(f"BRDA:{row2},0,") for line in text.splitlines()) == 16


def _git(repo: Path, *args: str) -> None:
    subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True)


def test_rev_path_from_a_real_git_repository(tmp_path: Path, edited_spec: Callable[..., Path]) -> None:
    repo = tmp_path / "repo"
    (repo / "spec").mkdir(parents=True)
    shutil.copy(PAPER, repo / "spec" / "rules.yaml")
    _git(repo, "init", "-q", "-b", "main")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "add", ".")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "paper")
    edit = edited_spec((ROW_1, "    1: [forward, left, fx, right, forward, forward, fx, fx]"))
    shutil.copy(edit, repo / "spec" / "rules.yaml")
    out = tmp_path / "r"
    proc = run_cli(
        "review", "main:spec/rules.yaml", "spec/rules.yaml", "--rooms", "0", "--worlds", "corners",
        "--max-time", "200", "--out", str(out), cwd=repo,
    )  # fmt: skip
    assert proc.returncode in (0, 1, 3), proc.stderr  # 3: not every changed cell fires in corners
    data = json.loads((out / "review.json").read_text(encoding="utf-8"))
    assert data["old"]["spec"] == "main:spec/rules.yaml"
    assert len(data["diff"]["changes"]) == 4
    assert (out / "specs" / "old.yaml").read_bytes() == PAPER.read_bytes()


@pytest.mark.parametrize(
    ("old", "needle"),
    [
        ("nosuchrev:spec/rules.yaml", "nosuchrev:spec/rules.yaml: "),
        ("main:spec/nothere.yaml", "main:spec/nothere.yaml: "),
        ("HEAD~99:spec/rules.yaml", "HEAD~99:spec/rules.yaml: invalid object name 'HEAD~99' — "),
    ],
)
def test_a_bad_revision_or_path_is_one_line_and_exit_2(tmp_path: Path, old: str, needle: str) -> None:
    repo = tmp_path / "repo"
    (repo / "spec").mkdir(parents=True)
    shutil.copy(PAPER, repo / "spec" / "rules.yaml")
    _git(repo, "init", "-q", "-b", "main")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "add", ".")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "paper")
    proc = run_cli("review", old, "spec/rules.yaml", "--out", str(tmp_path / "r"), cwd=repo)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(needle) and " — " in lines[0]
    assert ". — " not in lines[0]  # git's own full stop is not kept before the fix
    assert not (tmp_path / "r").exists()


def test_a_directory_as_spec_is_not_a_regular_file_as_check_says(tmp_path: Path) -> None:
    folder = tmp_path / "somedir.yaml"
    folder.mkdir()
    checked = run_cli("check", str(folder))
    reviewed = run_cli("review", str(PAPER), str(folder), "--out", str(tmp_path / "r"))
    assert checked.returncode == reviewed.returncode == 2
    assert f"{folder}:1:1: not a regular file" in checked.stderr
    assert reviewed.stderr.startswith(f"{folder}: not a regular file — "), reviewed.stderr
    assert not (tmp_path / "r").exists()


def test_an_unknown_world_is_one_line_and_exit_2(tmp_path: Path) -> None:
    proc = run_cli("review", str(PAPER), str(PAPER), "--worlds", "nowhere", "--out", str(tmp_path / "r"))
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "nowhere" in proc.stderr
    assert proc.stderr.startswith("--worlds nowhere: ")
    assert all(name in proc.stderr for name in builtin_world_names())  # as `sim --world` lists them
    assert not (tmp_path / "r").exists()
