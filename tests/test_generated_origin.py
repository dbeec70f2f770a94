"""Generated code names its spec relative to the project holding it, or by file name outside
one: the same spec generates byte-identical trees whatever path it is given by, from whatever
working directory, in whatever checkout."""

from __future__ import annotations

import shutil
from pathlib import Path

from tests.conftest import PAPER, ROOT
from tests.support.cli_server import CliServer
from wallspec.spec.project import name_in_project


def _tree(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def _generate(cli: CliServer, spec: str, out: Path, cwd: Path) -> dict[str, bytes]:
    result = cli.run("generate", spec, "--out", str(out), cwd=cwd)
    assert result.returncode == 0, result.stderr
    return _tree(out)


def test_the_paper_spec_by_any_path_generates_the_committed_bytes(cli: CliServer, tmp_path: Path) -> None:
    relative = _generate(cli, "spec/wall_following.yaml", tmp_path / "relative", ROOT)
    absolute = _generate(cli, str(PAPER), tmp_path / "absolute", tmp_path)
    dotted = _generate(cli, "../spec/./wall_following.yaml", tmp_path / "dotted", ROOT / "tests")
    assert relative == absolute == dotted
    committed = {name: data for name, data in _tree(ROOT / "generated").items() if name in relative}
    assert committed == relative


def test_two_checkouts_at_different_paths_generate_the_same_bytes(cli: CliServer, tmp_path: Path) -> None:
    trees = []
    for checkout in (tmp_path / "a", tmp_path / "deeper" / "b"):
        (checkout / "spec").mkdir(parents=True)
        (checkout / "pyproject.toml").write_text("", encoding="utf-8")
        shutil.copy(PAPER, checkout / "spec" / "rules.yaml")
        trees.append(_generate(cli, str(checkout / "spec" / "rules.yaml"), checkout / "generated", tmp_path))
    assert trees[0] == trees[1]
    assert b"from spec/rules.yaml" in trees[0]["MANIFEST"]


def test_a_spec_outside_any_project_is_named_by_its_file_name(cli: CliServer, tmp_path: Path) -> None:
    trees = []
    for home in (tmp_path / "one", tmp_path / "two" / "three"):
        home.mkdir(parents=True)
        shutil.copy(PAPER, home / "rules.yaml")
        trees.append(_generate(cli, str(home / "rules.yaml"), tmp_path / "out" / home.name, home))
    assert trees[0] == trees[1]
    assert name_in_project(str(tmp_path / "one" / "rules.yaml")) == "rules.yaml"
    assert str(tmp_path).encode() not in b"".join(trees[0].values())
