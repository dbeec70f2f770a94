"""One refusal type, rendered once: whichever layer refuses (a world file, a bag, an executor
address, a build, a tune's settings, the ROS node), the user gets one line on stderr, exit 2 and
no traceback, and with --json the envelope's error with the message and the fix apart. A
Refusal crosses process and Dask workers by pickle with its fields."""

from __future__ import annotations

import importlib
import json
import os
import pickle
import shutil
import socket
import subprocess
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.conftest import PAPER, ROOT, WALLSPEC
from tests.support.cli_server import CliServer
from wallspec.spec.errors import MAX_FIX, MAX_WHAT, Location, Problem, Refusal, SpecError, first_error_line

# Every module that defines a Refusal subclass, so that __subclasses__ sees them all.
DEFINING = (
    "wallspec.codegen.writer",
    "wallspec.review.source",
    "wallspec.ros.graph",
    "wallspec.ros.node",
    "wallspec.ros.robot",
    "wallspec.sim.campaign",
    "wallspec.sim.executor",
    "wallspec.sim.mount",
    "wallspec.sim.replay",
    "wallspec.sim.rosbag_io",
    "wallspec.sim.world",
    "wallspec.tune.run",
    "wallspec.verify.firmware.runner",
    "wallspec.codegen.build",
)
# Refusals no quick CLI run reaches: a bag of 65536 beams, a tilted lidar's bag, a minute with no
# ROS controller, and the firmware (which report records as a failed stage, not a refusal). Each
# is raised in its own layer's tests (tests/sim/test_replay.py, tests/test_firmware_harness.py).
NOT_VIA_A_QUICK_RUN = {"ReplayError", "MountError", "RosTimeout", "FirmwareError"}


def ros_missing() -> bool:
    from wallspec.ros import missing

    return missing() is not None


@dataclass(frozen=True)
class Case:
    """A real command line that some layer refuses, and the error the user must get.
    ``message`` ending in "..." is a prefix (the rest is the system's own words)."""

    refusal: str  # the class raised
    args: Callable[[Path, int], list[str]]  # (scratch directory, a port that closes every connection)
    file: Callable[[Path], str | None]
    line: int | None
    message: str
    fix: str
    json: bool = True  # the command takes --json
    env: dict[str, str] | None = None  # run as a subprocess with these variables


def _bad_world(tmp: Path) -> Path:
    world = tmp / "room.yaml"
    world.write_text("name: room\nwalls: [[[0, 0], [4, 0], [4, 4]]]\n")
    return world


def _not_a_bag(tmp: Path) -> Path:
    junk = tmp / "run.mcap"
    junk.write_text("no bag at all\n")
    return junk


def _paper_copy(tmp: Path) -> Path:
    """The paper's spec in a project of its own: its targets are built in tmp/build."""
    spec = tmp / "project" / "wall_following.yaml"
    spec.parent.mkdir()
    shutil.copyfile(PAPER, spec)
    return spec


CASES = [
    Case(
        "WorldError",
        lambda tmp, _port: ["sim", "--world", str(_bad_world(tmp)), "--impl", "python"],
        lambda tmp: str(tmp / "room.yaml"),
        1,
        "missing key 'start' in the document",
        "add `start:` (required keys here: name, walls, segments, start)",
    ),
    Case(
        "BagError",
        lambda tmp, _port: ["replay", str(_not_a_bag(tmp)), "--out", str(tmp / "out")],
        lambda tmp: str(tmp / "run.mcap"),
        None,
        "not a bag (neither an MCAP nor a ROS 1 bag file)",
        "give a ROS 2 bag directory, a .mcap or a ROS 1 .bag file",
    ),
    Case(
        "ExecutorUnreachable",
        lambda tmp, port: ["sim", "--campaign", "1", "--impl", "python", "--executor", f"tcp://127.0.0.1:{port}",
                           "--out", str(tmp / "out")],
        lambda _tmp: None,
        None,
        "--executor tcp://127.0.0.1:{port}: no Dask scheduler answers (...",
        "start one with `dask scheduler`",
    ),
    Case(
        "Refusal",
        lambda tmp, _port: ["sim", "--campaign", "1", "--executor", "tcp:/nowhere", "--out", str(tmp / "out")],
        lambda _tmp: None,
        None,
        "--executor tcp:/nowhere: not an executor",
        "use 'local' or a Dask scheduler address such as tcp://HOST:8786",
    ),
    Case(
        "FaultError",
        lambda tmp, _port: ["sim", "--campaign", "1", "--noise", "0.2", "--out", str(tmp / "out")],
        lambda _tmp: None,
        None,
        "--noise 0.2 m",
        "use 0 to 0.05 m (sigma)",
    ),
    Case(
        "SourceError",
        lambda tmp, _port: ["review", str(tmp / "gone.yaml"), str(PAPER), "--out", str(tmp / "out")],
        lambda tmp: str(tmp / "gone.yaml"),
        None,
        "no such spec file",
        "give a spec path or REV:PATH from git",
    ),
    Case(
        "BuildError",
        lambda tmp, _port: ["sim", str(_paper_copy(tmp)), "--world", "corners", "--impl", "c"],
        lambda _tmp: None,
        None,
        "c: cannot build the generated target: /nonexistent/cc: cannot run it (No such file or directory)",
        "install it (scripts/setup-system), or set CC to a C compiler",
        env={"CC": "/nonexistent/cc"},
    ),
    Case(
        "Refused",
        lambda _tmp, _port: ["generate", "--out", "/"],
        lambda _tmp: "--out /",
        None,
        "/ is a file system root",
        "choose a directory below it; nothing was written",
        json=False,
    ),
    Case(
        "TuneError",
        lambda tmp, _port: ["tune", str(PAPER), "--rooms", "2", "--holdout-rooms", "2", "--holdout-seed", "1",
                            "--budget", "1", "--out", str(tmp / "tune")],
        lambda _tmp: None,
        None,
        "the held-out rooms (seeds 1..2) overlap the training rooms (seeds 0..1)",
        "give --holdout-seed 2 or more, or at most -2",
        json=False,
    ),
    Case(
        "GraphError",
        lambda _tmp, _port: ["ros", str(PAPER), "--impl", "python", "--ros-args", "--bogus"],
        lambda _tmp: None,
        None,
        "cannot join the ROS 2 graph: unknown ROS arguments ['--bogus']",
        "check the arguments after --ros-args (-p name:=value, -r from:=to) and ROS_DOMAIN_ID (a number from 0 to 232)",
        json=False,
    ),
    Case(
        "NodeError",
        lambda _tmp, _port: ["ros", str(PAPER), "--impl", "python", "--scan", "bad topic"],
        lambda _tmp: None,
        None,
        "Invalid topic name: ...",
        "give a ROS topic name such as /scan",
        json=False,
    ),
]


@pytest.fixture(scope="module")
def closing_port() -> Iterator[int]:
    """A port that accepts and at once closes every connection: no Dask scheduler, refused fast."""
    server = socket.create_server(("127.0.0.1", 0))
    stop = threading.Event()

    def serve() -> None:
        while not stop.is_set():
            try:
                connection, _ = server.accept()
            except OSError:
                return
            connection.close()

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    yield server.getsockname()[1]
    stop.set()
    server.close()


def _run(case: Case, args: list[str], cli: CliServer) -> subprocess.CompletedProcess[str]:
    if case.env is None:
        return cli.run(*args, cwd=ROOT, timeout=120)
    env = {**os.environ, **case.env}
    return subprocess.run([*WALLSPEC, *args], cwd=ROOT, env=env, capture_output=True, text=True, timeout=120,
                          check=False)


def _matches(text: str, expected: str) -> bool:
    return text.startswith(expected[:-3]) if expected.endswith("...") else text == expected


@pytest.mark.parametrize("case", CASES, ids=[c.refusal for c in CASES])
def test_a_refusal_from_any_layer_is_one_line_exit_2_and_the_json_error(
    case: Case, cli: CliServer, tmp_path: Path, closing_port: int
) -> None:
    if case.refusal in ("GraphError", "NodeError") and ros_missing():
        pytest.skip("ROS 2 (the ros extra) is not installed")
    args = case.args(tmp_path, closing_port) + (["--json"] if case.json else [])
    result = _run(case, args, cli)
    message = case.message.replace("{port}", str(closing_port))
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    line = lines[0]
    file = case.file(tmp_path)
    place = "" if file is None else f"{file}:{case.line}:1: " if case.line is not None else f"{file}: "
    what, _, fix = line.removeprefix(place).rpartition(" — ")
    assert line.startswith(place) and _matches(what, message) and fix == case.fix, line
    if case.json:
        data = json.loads(result.stdout)
        error = data["error"]
        assert set(data) == {"wallspec", "error", "errors"} and data["errors"] == [error]
        assert (error["file"], error["line"], error["fix"]) == (file, case.line, case.fix), error
        assert error["col"] == (None if case.line is None else 1)
        assert _matches(error["message"], message) and " — " not in error["message"], error


def _refusal_classes() -> dict[str, type[Refusal]]:
    for module in DEFINING:
        importlib.import_module(module)
    found: dict[str, type[Refusal]] = {"Refusal": Refusal}
    todo = [Refusal]
    while todo:
        for sub in todo.pop().__subclasses__():
            found[sub.__name__] = sub
            todo.append(sub)
    return found


@pytest.mark.skipif(ros_missing(), reason="ROS 2 (the ros extra) is not installed: its refusals do not import")
def test_every_refusal_class_has_a_cli_case_or_is_named_as_having_none() -> None:
    assert set(_refusal_classes()) == {c.refusal for c in CASES} | NOT_VIA_A_QUICK_RUN


PLACES = st.one_of(
    st.tuples(st.none(), st.none(), st.none()),
    st.tuples(st.text(min_size=1), st.none(), st.none()),
    st.tuples(st.text(min_size=1), st.integers(1, 10**6), st.integers(1, 10**4)),
)


@pytest.mark.skipif(ros_missing(), reason="ROS 2 (the ros extra) is not installed: its refusals do not import")
@pytest.mark.parametrize("name", sorted({c.refusal for c in CASES} | NOT_VIA_A_QUICK_RUN))
@given(what=st.text(), fix=st.text(), place=PLACES)
def test_a_refusal_pickles_with_its_fields(name: str, what: str, fix: str, place: tuple[Any, Any, Any]) -> None:
    """As a worker sends it back: the same class and fields, on one capped line."""
    cls = _refusal_classes()[name]
    file, line, col = place
    sent = cls(what, fix, file=file, line=line, col=col)
    back = pickle.loads(pickle.dumps(sent))
    assert type(back) is cls
    assert (back.what, back.fix, back.file, back.line, back.col) == (sent.what, sent.fix, file, line, col)
    assert str(back) == str(sent) and len(str(back).splitlines()) <= 1
    assert len(back.what) <= MAX_WHAT and len(back.fix) <= MAX_FIX


def _load_a_bad_world(path: str) -> None:
    from wallspec.sim.world import load_world

    load_world(path)


def test_a_refusal_raised_in_a_worker_arrives_with_its_class_and_fields(tmp_path: Path) -> None:
    from wallspec.sim.executor import LocalExecutor
    from wallspec.sim.world import WorldError

    world = _bad_world(tmp_path)
    with LocalExecutor(workers=1) as pool, pytest.raises(WorldError) as caught:
        list(pool.map(_load_a_bad_world, [str(world)]))
    e = caught.value
    assert (e.file, e.line, e.col, e.what) == (str(world), 1, 1, "missing key 'start' in the document")
    assert e.fix == "add `start:` (required keys here: name, walls, segments, start)"


def test_a_spec_error_pickles_with_its_problems() -> None:
    problems = [Problem(Location("b.yaml", 7, 3), "unknown action 'forwrd'", "use one of forward or stop"),
                Problem(Location("b.yaml", 2, 1), "missing key 'name'", "add `name:`")]
    back = pickle.loads(pickle.dumps(SpecError(problems, omitted=4)))
    assert back.problems == sorted(problems, key=lambda p: p.location.line) and back.omitted == 4
    assert str(back).startswith("b.yaml:2:1: missing key 'name' — add `name:`\n")


def test_a_spec_a_layer_loads_itself_is_refused_as_the_loader_refuses_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """As a worker's job that names a spec the worker cannot read: one line, exit 2."""
    import typer

    from wallspec.commands.common import rendering_refusals
    from wallspec.spec import load

    gone = tmp_path / "my.yaml"
    with pytest.raises(typer.Exit) as stop:
        rendering_refusals(load)(gone)
    assert stop.value.exit_code == 2
    assert capsys.readouterr().err == (
        f"{gone}:1:1: cannot read the file (No such file or directory) — check the path and its permissions\n"
    )


def test_within_adds_the_context_and_a_place_it_lacked() -> None:
    from wallspec.sim.rosbag_io import BagError

    bare = BagError("no topic /scan", "pick one with --topic")
    wider = bare.within("replay", file="run.mcap")
    assert type(wider) is BagError and str(wider) == "run.mcap: replay: no topic /scan — pick one with --topic"
    placed = BagError("x", "y", file="own.mcap", line=3, col=4).within(file="other.mcap")
    assert (placed.file, placed.line, placed.col) == ("own.mcap", 3, 4)


@pytest.mark.parametrize(
    "output,line",
    [
        ("", "no output"),
        ("In function 'f':\n/tmp/b/wf.c:3:1: error: expected ';'\n/tmp/b/wf.c:9:1: error: later\n",
         "wf.c:3:1: error: expected ';'"),
        ("warning: unused\n   Compiling wf v0.1.0\nfailed to get `x` as a dependency\n",
         "failed to get `x` as a dependency"),
        ("error[E0425]: cannot find value `k1` in this scope\n", "error[E0425]: cannot find value `k1` in this scope"),
        ("/tmp/compile_error/h.c: In function 'main':\n/tmp/compile_error/h.c:5:8: error: no member named 'k1'\n",
         "h.c:5:8: error: no member named 'k1'"),
    ],
    ids=["empty", "gcc", "no error line", "rustc", "error in the path"],
)
def test_the_first_error_line_of_a_tool_is_quoted(output: str, line: str) -> None:
    assert first_error_line(output) == line
