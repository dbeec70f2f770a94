"""No result depends on the current directory: the main commands, run from an unrelated empty
folder, give what they give from the repo root. Defaults (the spec, generated/, build/) come from
the spec's project or the installed package; only the spelling of paths differs (relative to
the repo root there, absolute here)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest

from tests.conftest import FIXTURES, ROOT
from tests.support.cli_server import CliServer
from wallspec.spec import DEFAULT_SPEC
from wallspec.spec.project import build_dir, generated_dir, name_in_project, project_dir

PAPER = str(ROOT / "spec" / "wall_following.yaml")
CURRENT_ONLY = str(ROOT / "spec" / "current_only.yaml")
MIRROR_BROKEN = str(FIXTURES / "broken" / "mirror_broken.yaml")
# Measured, not computed: they differ from run to run wherever they are run.
WALL_CLOCK = re.compile(r"\b\d+\.\d{3}\b")
WALL_CLOCK_KEYS = re.compile(r"seconds|wall_time_s|(median_)?real_time_factor|time_\w+_s|elapsed\w*")

COMMANDS = {
    "check": ("check",),
    "check --json": ("check", "--json"),
    "check a copy with a mirror failure": ("check", MIRROR_BROKEN, "--json"),
    "generate --check": ("generate", "--check"),
    "table": ("table", "--json"),
    "diff": ("diff", PAPER, CURRENT_ONLY, "--json"),
    "sim --world": ("sim", "--world", "simple_room", "--impl", "c", "--max-time", "60", "--json"),
    "review": ("review", PAPER, CURRENT_ONLY, "--rooms", "0", "--worlds", "corners", "--max-time", "60", "--json"),
    "sim --campaign": ("sim", "--campaign", "1", "--impl", "c", "--max-time", "30", "--executor", "local", "--json"),
    "sim --campaign of a spec without its generated tree": (
        "sim", "--campaign", "1", "--impl", "rust", "--spec", CURRENT_ONLY, "--max-time", "30", "--json",
    ),
}
WRITES_OUT = ("review", "--campaign")


def comparable(text: str) -> Any:
    """The output with the repo's paths spelt relative to it and wall-clock figures dropped."""
    text = text.replace(f"{ROOT}/", "").replace(str(ROOT), ".")
    try:
        data = json.loads(text)
    except ValueError:
        return WALL_CLOCK.sub("#", text)
    return without_wall_clock(data)


def without_wall_clock(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: without_wall_clock(v) for k, v in value.items() if not WALL_CLOCK_KEYS.fullmatch(k)}
    if isinstance(value, list):
        return [without_wall_clock(v) for v in value]
    return value


@pytest.mark.parametrize("args", list(COMMANDS.values()), ids=list(COMMANDS))
def test_a_command_gives_the_same_result_from_any_directory(
    args: tuple[str, ...], tmp_path: Path, cli: CliServer
) -> None:
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    outs = [tmp_path / "out-root", tmp_path / "out-elsewhere"]
    extra = [("--out", str(out)) if any(a in WRITES_OUT for a in args) else () for out in outs]
    here = cli.run(*args, *extra[0], cwd=ROOT)
    there = cli.run(*args, *extra[1], cwd=elsewhere)
    assert "Traceback" not in here.stderr + there.stderr
    assert there.returncode == here.returncode, there.stderr
    assert comparable(there.stdout.replace(str(outs[1]), "OUT")) == comparable(here.stdout.replace(str(outs[0]), "OUT"))
    assert comparable(there.stderr) == comparable(here.stderr)
    assert list(elsewhere.iterdir()) == []  # nothing written where it was run


def test_the_defaults_are_the_projects() -> None:
    assert DEFAULT_SPEC == ROOT / "spec" / "wall_following.yaml"
    assert project_dir(DEFAULT_SPEC) == ROOT
    assert (generated_dir(PAPER), build_dir(PAPER)) == (ROOT / "generated", ROOT / "build")
    assert name_in_project(PAPER) == "spec/wall_following.yaml"
    # every spec in the repository belongs to it: the nearest folder holding a generated/ tree
    assert project_dir(MIRROR_BROKEN) == ROOT
    assert name_in_project(MIRROR_BROKEN) == "tests/fixtures/broken/mirror_broken.yaml"


def test_a_spec_with_no_generated_tree_above_it_is_its_folders_or_its_spec_folders(tmp_path: Path) -> None:
    assert project_dir(tmp_path / "my_rules.yaml") == tmp_path
    # read from the installed package's tree, which a report compares it with; generate writes its own
    assert generated_dir(tmp_path / "my_rules.yaml") == ROOT / "generated"
    assert build_dir(tmp_path / "my_rules.yaml") == tmp_path / "build"
    assert project_dir(tmp_path / "spec" / "my_rules.yaml") == tmp_path
    (tmp_path / "robot" / "generated").mkdir(parents=True)
    deep = tmp_path / "robot" / "rules" / "v2" / "my_rules.yaml"
    assert project_dir(deep) == tmp_path / "robot"
    assert name_in_project(deep) == "rules/v2/my_rules.yaml"
