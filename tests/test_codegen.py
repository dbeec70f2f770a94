"""The generator: deterministic, traceable, gated by the checker, atomic on disk."""

from __future__ import annotations

import difflib
import re
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.conftest import FIXTURES, PAPER, ROOT, run_cli
from wallspec.codegen import GENERATOR
from wallspec.codegen.generate import render_all
from wallspec.codegen.writer import MANIFEST, write_tree
from wallspec.spec import Spec, load

SOURCES = ["c/wallfollow.h", "c/wallfollow.c", "python/wallfollow/__init__.py", "rust/src/lib.rs"]


def tree(path: Path) -> dict[str, bytes]:
    return {p.relative_to(path).as_posix(): p.read_bytes() for p in sorted(path.rglob("*")) if p.is_file()}


def test_rendering_is_deterministic(paper: Spec) -> None:
    assert render_all(paper) == render_all(load(PAPER))


def test_committed_generated_tree_is_fresh() -> None:
    result = run_cli("generate", "--check")
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("path", [*SOURCES, "python/pyproject.toml", "rust/Cargo.toml", "rust/src/conformance.rs"])
def test_every_file_starts_with_a_do_not_edit_header(paper: Spec, path: str) -> None:
    head = "\n".join(render_all(paper)[path].decode().splitlines()[:6])
    assert GENERATOR in head and "spec/wall_following.yaml" in head and paper.sha256 in head
    assert "DO NOT EDIT" in head


@pytest.mark.parametrize("path", SOURCES)
def test_the_guard_comment_names_its_origin_without_nested_parentheses(paper: Spec, path: str) -> None:
    text = render_all(paper)[path].decode()
    said = [line for line in text.splitlines() if re.search(r"(?i)guard \(spec/", line)]
    assert said and all(re.search(r"(?i)guard \(spec/wall_following\.yaml, no safety block: the defaults\):", line)
                        for line in said), said


@pytest.mark.parametrize("path", SOURCES[1:])
def test_every_table_row_names_its_spec_line(paper: Spec, path: str) -> None:
    text = render_all(paper)[path].decode()
    for k in paper.state_ids:
        line = paper.table_rows[k].line
        assert re.search(rf"k={k} {paper.state(k).name}: spec/wall_following\.yaml:{line} \(Table 1 row {k}\)", text)
    spec_lines = PAPER.read_text(encoding="utf-8").splitlines()
    for ref in re.findall(r"spec/wall_following\.yaml:(\d+) \(Table 1 row (\d+)\)", text):
        assert spec_lines[int(ref[0]) - 1].strip().startswith(f"{ref[1]}: ["), ref


def test_vectors_carry_the_spec_hash(paper: Spec) -> None:
    assert f'"sha256": "{paper.sha256}"' in render_all(paper)["vectors.json"].decode()


def test_generate_writes_a_fresh_tree_and_is_idempotent(tmp_path: Path, paper: Spec) -> None:
    out = tmp_path / "gen"
    first = run_cli("generate", "--out", str(out))
    assert first.returncode == 0, first.stderr
    assert tree(out) == render_all(paper)
    before = tree(out)
    again = run_cli("generate", "--out", str(out))
    assert again.returncode == 0 and "0 of" in again.stdout
    assert tree(out) == before


@pytest.mark.parametrize(
    "fixture", ["invalid/unknown_action", "invalid/python_tag", "broken/completeness_missing_tiebreak"]
)
def test_invalid_spec_exits_2_and_writes_nothing(tmp_path: Path, fixture: str) -> None:
    out = tmp_path / "gen"
    shutil.copytree(ROOT / "generated", out)
    before = tree(out)
    result = run_cli("generate", str(FIXTURES / f"{fixture}.yaml"), "--out", str(out))
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert tree(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gen"]  # no staging left behind


def test_failed_proof_exits_1_unless_allowed(tmp_path: Path) -> None:
    out = tmp_path / "gen"
    broken = str(FIXTURES / "broken" / "mirror_broken.yaml")
    refused = run_cli("generate", broken, "--out", str(out))
    assert refused.returncode == 1 and not out.exists()
    assert "--allow-failed-proofs" in refused.stderr
    allowed = run_cli("generate", broken, "--out", str(out), "--allow-failed-proofs")
    assert allowed.returncode == 0 and (out / "c" / "wallfollow.c").exists()
    warning = "WARNING: PROOFS FAILED (mirror, examples): generated with --allow-failed-proofs"
    for path in [*SOURCES, "rust/src/conformance.rs", "MANIFEST"]:
        head = (out / path).read_text(encoding="utf-8").splitlines()[:8]
        assert any(warning in line for line in head), (path, head)


def test_code_from_proved_specs_carries_no_failed_proofs_warning(paper: Spec) -> None:
    assert not any(b"PROOFS FAILED" in text for text in render_all(paper).values())


def test_check_lists_stale_files_and_exits_1(tmp_path: Path) -> None:
    out = tmp_path / "gen"
    shutil.copytree(ROOT / "generated", out)
    (out / "c" / "wallfollow.c").write_text("/* hand edit */\n")
    (out / "python" / "wallfollow" / "__init__.py").unlink()
    result = run_cli("generate", "--check", "--out", str(out))
    assert result.returncode == 1
    assert "c/wallfollow.c: stale" in result.stderr and "python/wallfollow/__init__.py: stale" in result.stderr
    assert (out / "c" / "wallfollow.c").read_text() == "/* hand edit */\n"  # --check writes nothing


def test_foreign_files_survive_and_obsolete_owned_files_go(tmp_path: Path, paper: Spec) -> None:
    out = tmp_path / "gen"
    files = render_all(paper)
    write_tree(out, {**files, "old/obsolete.txt": b"x", MANIFEST: files[MANIFEST] + b"0  old/obsolete.txt\n"})
    (out / "rust" / "target").mkdir()
    (out / "rust" / "target" / "cache.bin").write_bytes(b"build output")
    write_tree(out, files)
    assert (out / "rust" / "target" / "cache.bin").read_bytes() == b"build output"
    assert not (out / "old" / "obsolete.txt").exists()
    assert tree(out) == {**files, "rust/target/cache.bin": b"build output"}


def test_unwritable_output_is_a_clear_error(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    result = run_cli("generate", "--out", str(blocker / "gen"))
    assert result.returncode == 2 and "cannot write" in result.stderr and "Traceback" not in result.stderr


def _regenerated_diff(tmp_path: Path, edit: tuple[str, str]) -> dict[str, list[str]]:
    """Generate the paper spec and an edited copy at the same relative path; diff each source."""
    trees = []
    for name, edits in (("old", ()), ("new", (edit,))):
        project = tmp_path / name
        (project / "spec").mkdir(parents=True)
        text = PAPER.read_text(encoding="utf-8")
        for old, new in edits:
            text = text.replace(old, new)
        (project / "spec" / "wall_following.yaml").write_text(text, encoding="utf-8")
        result = run_cli(
            "generate", "spec/wall_following.yaml", "--out", "generated", "--allow-failed-proofs", cwd=project
        )
        assert result.returncode == 0, result.stderr
        trees.append(tree(project / "generated"))
    changed: dict[str, list[str]] = {}
    for path in SOURCES:
        before, after = (t[path].decode().splitlines() for t in trees)
        lines = [
            d
            for d in difflib.unified_diff(before, after, lineterm="", n=0)
            if d[:1] in "+-" and not d.startswith(("+++", "---")) and "sha256" not in d.lower()
            and "PROOFS FAILED" not in d  # an edit that breaks a proof is generated with a warning line
        ]
        changed[path] = lines
    return changed


def test_a_rule_edit_regenerates_only_that_cells_lines(tmp_path: Path) -> None:
    # Table 1 cell (k=1, k1=2): left -> right; invariants still hold (nothing blocked on the right).
    changed = _regenerated_diff(
        tmp_path,
        (
            "    1: [forward, left, fx, right, left, right, fx, fx]",
            "    1: [forward, right, fx, right, left, right, fx, fx]",
        ),
    )
    assert changed["c/wallfollow.h"] == []
    # The C holds the row twice: wf_rules (nibbles, also on the MCU) and the batch step's wf_pairs.
    tables = {"c/wallfollow.c": 2, "python/wallfollow/__init__.py": 1, "rust/src/lib.rs": 1}
    for path, rows in tables.items():
        assert len(changed[path]) == 2 * rows, changed[path]
        for old, new in zip(changed[path][::2], changed[path][1::2], strict=True):
            assert old.startswith("-") and new.startswith("+"), changed[path]
            assert "LEFT, LEFT" in old and "RIGHT, RIGHT" in new  # the (cw, ccw) pair of that one cell
            assert old.replace("LEFT, LEFT", "RIGHT, RIGHT", 1)[1:] == new[1:]


def test_editing_in_a_copy_keeps_generated_untouched(
    edited_spec: Callable[..., Path], tmp_path: Path, paper: Spec
) -> None:
    owned = set(render_all(paper))  # other tests may leave caches beside the generated files
    before = {p: v for p, v in tree(ROOT / "generated").items() if p in owned}
    spec = edited_spec(
        (
            "    1: [forward, left, fx, right, left, right, fx, fx]",
            "    1: [forward, right, fx, right, left, right, fx, fx]",
        )
    )
    result = run_cli("generate", str(spec), "--out", str(tmp_path / "gen"), "--allow-failed-proofs")
    assert result.returncode == 0
    assert {p: v for p, v in tree(ROOT / "generated").items() if p in owned} == before


def test_generate_refuses_to_replace_a_file(tmp_path: Path) -> None:
    target = tmp_path / "notes.txt"
    target.write_text("keep me")
    result = run_cli("generate", "--out", str(target))
    assert result.returncode == 2 and "is not a directory" in result.stderr
    assert target.read_text() == "keep me"


def test_generate_refuses_a_directory_that_is_not_a_generated_tree(tmp_path: Path) -> None:
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "main.c").write_text("int main(void) { return 0; }\n")
    result = run_cli("generate", "--out", str(tmp_path / "src"))
    assert result.returncode == 2 and "not a generated tree" in result.stderr
    assert sorted(p.name for p in (tmp_path / "src").iterdir()) == ["main.c"]


def test_a_generated_tree_is_readable_by_others(tmp_path: Path) -> None:
    assert run_cli("generate", "--out", str(tmp_path / "gen")).returncode == 0
    assert (tmp_path / "gen").stat().st_mode & 0o055 == 0o055  # not the private mode of a temp dir
