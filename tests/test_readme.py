"""Every command the README and the docs (docs/*.md) show with its output (a fenced block starting
`$ wallspec`) prints exactly that today. `...` in a block stands for any number of lines. Every
relative link in them leads to a file and heading that exist, and the README stays a landing page."""

from __future__ import annotations

import re
import shlex
import shutil
import textwrap
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.support.cli_server import CliServer

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
TEXTS = {page: page.read_text(encoding="utf-8") for page in PAGES}
README = "\n".join(TEXTS.values())  # the README and its docs, searched as one text
BLOCKS = list(
    dict.fromkeys(  # a block shown on two pages runs once
        textwrap.dedent(m.group(2))
        for text in TEXTS.values()
        for m in re.finditer(r"(?m)^( *)```\n(\1\$ wallspec .*?\n)\1```", text, re.S)
    )
)
PAPER_ROW_3 = "    3: [fx, left, fx, right, left, right, fx, fx]\n"
SPEC_LINES = (ROOT / "spec" / "wall_following.yaml").read_text(encoding="utf-8").splitlines(keepends=True)
# where the failing edit's cell (row 3, k1 = 2) sits: the README's failing check must name it
ROW_3_CELL = f"my_rules.yaml:{SPEC_LINES.index(PAPER_ROW_3) + 1}:{PAPER_ROW_3.index('left') + 1}:"


def my_rules(edit_row_3: bool) -> str:
    """``my_rules.yaml`` as "Editing a rule" makes it: row 1 as its step 1 shows it, and for
    the failing check, row 3 with forward into the wall ahead (`3: [fx, forward, fx, ...]`)."""
    row_1 = re.search(r"# row 1 of `table`(?::| becomes) +(1: \[.*\])", README)
    assert row_1 is not None
    text = (ROOT / "spec" / "wall_following.yaml").read_text(encoding="utf-8")
    text = re.sub(r"(?m)^    1: \[.*\]$", "    " + row_1.group(1), text, count=1)
    return text.replace(PAPER_ROW_3, PAPER_ROW_3.replace("[fx, left,", "[fx, forward,")) if edit_row_3 else text


def pattern(expected: list[str]) -> re.Pattern[str]:
    parts = ["(?:.*\n)*?" if line == "..." else re.escape(line) + "\n" for line in expected]
    return re.compile("".join(parts))


def test_the_readme_shows_commands_with_output() -> None:
    assert len(BLOCKS) >= 5


def test_the_readme_is_a_landing_page_with_the_docs_beside_it() -> None:
    readme = TEXTS[ROOT / "README.md"]
    assert len(readme.splitlines()) <= 250
    for page in ("spec", "cli", "abi", "simulation", "tuning", "benchmarks"):
        assert f"](docs/{page}.md)" in readme


def slug(heading: str) -> str:
    """A heading's anchor as GitHub makes it."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def anchors(text: str) -> set[str]:
    outside_code = re.sub(r"(?ms)^ *```.*?^ *```", "", text)
    return {slug(m.group(1)) for m in re.finditer(r"(?m)^#+ (.*)$", outside_code)}


LINKS = [
    (page, m.group(1))
    for page, text in TEXTS.items()
    for m in re.finditer(r"\]\(([^)\s]+)\)", re.sub(r"(?ms)^ *```.*?^ *```", "", text))
    if not re.match(r"[a-z]+:", m.group(1))
]


@pytest.mark.parametrize("page,link", LINKS, ids=[f"{p.name}:{link}" for p, link in LINKS])
def test_a_link_leads_to_a_file_and_heading_that_exist(page: Path, link: str) -> None:
    path, _, anchor = link.partition("#")
    target = (page.parent / path).resolve() if path else page
    assert target.exists(), f"{page.name}: {link} names no file"
    if anchor:
        assert anchor in anchors(target.read_text(encoding="utf-8")), f"{page.name}: {link} names no heading"


@pytest.mark.parametrize("block", BLOCKS, ids=[b.splitlines()[0] for b in BLOCKS])
def test_a_readme_example_prints_what_it_shows(block: str, tmp_path: Path, cli: CliServer) -> None:
    command, *expected = block.splitlines()
    args = shlex.split(command.removeprefix("$ "))[1:]
    for folder in ("spec", "tests/fixtures"):
        shutil.copytree(ROOT / folder, tmp_path / folder, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    if "my_rules.yaml" in args:
        failing = ROW_3_CELL in block
        (tmp_path / "my_rules.yaml").write_text(my_rules(edit_row_3=failing), encoding="utf-8")
    if args[0] == "replay":  # replays the recording the README makes just before
        record = re.search(r"(?m)^\$ (wallspec sim .*--record run\.mcap)$", README)
        assert record is not None
        assert cli.run(*shlex.split(record.group(1))[1:], cwd=tmp_path).returncode == 0
    result = cli.run(*args, cwd=tmp_path, timeout=600)  # a review of 10 rooms takes a minute on a busy machine
    assert "Traceback" not in result.stderr
    wanted = pattern(expected)
    outputs = (result.stdout, result.stderr, result.stdout + result.stderr)
    assert any(wanted.fullmatch(text) for text in outputs), f"{command}\n{result.stdout}{result.stderr}"


def test_the_ros_2_node_runs_on_the_generated_python_api(monkeypatch: pytest.MonkeyPatch) -> None:
    """The README's node, with stand-ins for the ROS 2 modules: one scan with a wall close on
    the left gives the twist the generated perception, step and command give: forward,
    steered away from the wall (the declared motion alone would drive straight)."""
    import math
    import sys
    import types

    from wallspec.codegen.python.target import load_python
    from wallspec.spec import load

    wallfollow = load_python(load(ROOT / "spec" / "wall_following.yaml"), ROOT / "generated")
    section = README[README.index("### In a ROS 2 node (Python)") :]  # docs/abi.md
    source = section[section.index("```python\n") + len("```python\n") : section.index("\n```\n")]
    published: list[object] = []

    class Node:
        def __init__(self, name: str) -> None:
            self.name = name

        def create_publisher(self, _type: object, _topic: str, _depth: int) -> types.SimpleNamespace:
            return types.SimpleNamespace(publish=published.append)

        def create_subscription(self, *_args: object) -> None:
            return None

        def get_logger(self) -> types.SimpleNamespace:
            return types.SimpleNamespace(debug=lambda _text: None)

    def twist() -> types.SimpleNamespace:
        return types.SimpleNamespace(linear=types.SimpleNamespace(x=0.0), angular=types.SimpleNamespace(z=0.0))

    fakes = {
        "rclpy": types.SimpleNamespace(init=lambda: None, spin=lambda _node: None),
        "rclpy.node": types.SimpleNamespace(Node=Node),
        "geometry_msgs.msg": types.SimpleNamespace(Twist=twist),
        "sensor_msgs.msg": types.SimpleNamespace(LaserScan=object),
        "wallfollow": wallfollow,
    }
    for name, module in fakes.items():
        monkeypatch.setitem(sys.modules, name, module)
    namespace: dict[str, object] = {"__name__": "readme_node"}
    exec(compile(source, "README.md", "exec"), namespace)
    node = namespace["WallFollower"]()  # type: ignore[operator]
    ranges = [5.0] * 360
    ranges[90] = 0.6  # a wall on the left, nearer than the 0.7 m to keep
    scan = types.SimpleNamespace(ranges=ranges, angle_min=0.0, angle_increment=2 * math.pi / 360)
    node.on_scan(scan)
    ctl = wallfollow.Controller()
    percept = wallfollow.perceive_ex(ranges, 0.0, 2 * math.pi / 360)
    expected = wallfollow.command(ctl, ctl.step(percept.k), percept)
    (sent,) = published
    assert (sent.linear.x, sent.angular.z) == expected  # type: ignore[attr-defined]
    assert expected[0] == wallfollow.MOTION[wallfollow.FORWARD][0] and expected[1] < 0  # forward, turning right


def test_the_documented_version_is_the_one_generated() -> None:
    """docs/abi.md names the paper's rule base's package version; it follows the spec's hash."""
    properties = (ROOT / "generated" / "c" / "library.properties").read_text(encoding="utf-8")
    version = next(line.split("=", 1)[1] for line in properties.splitlines() if line.startswith("version="))
    assert f"(`{version}` for\nthe paper's rule base)" in (ROOT / "docs" / "abi.md").read_text(encoding="utf-8")


def test_the_abi_page_counts_the_committed_vectors() -> None:
    import json

    vectors = json.loads((ROOT / "generated" / "vectors.json").read_text(encoding="utf-8"))
    abi = " ".join(TEXTS[ROOT / "docs" / "abi.md"].split())
    assert f"({len(vectors['percept_fields'])} fields): {len(vectors['perceive'])} scans" in abi
    assert f"`: {len(vectors['command'])} cases" in abi
    header = (ROOT / "generated" / "c" / "wallfollow.h").read_text(encoding="utf-8")
    struct = header[: header.index("} wf_percept_t;")].rpartition("typedef struct {")[2]
    pinned = abi[: abi.index("} wf_percept_t;")].rpartition("typedef struct {")[2]
    members, shown = (re.findall(r"\b(\w+);", re.sub(r"/\*.*?\*/", "", text)) for text in (struct, pinned))
    assert members == shown  # the pinned struct is the header's, member for member
