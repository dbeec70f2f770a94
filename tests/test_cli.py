"""The command line's conventions: version, completion, help, one-line errors (also in a
40-column terminal), choices, the spec argument, the JSON envelope and its schema."""

from __future__ import annotations

import fcntl
import json
import os
import pty
import re
import select
import struct
import subprocess
import termios
from pathlib import Path
from typing import Any, get_args

import pytest

from tests.conftest import PAPER, ROOT, WALLSPEC, run_cli
from tests.support.cli_server import CliServer
from wallspec import __version__
from wallspec.codegen.targets import IMPLEMENTATIONS
from wallspec.commands.common import Impl
from wallspec.sim.follower import IMPL as FOLLOWER
from wallspec.sim.world import builtin_world_names

POSITIONED = re.compile(r"^[^\s:]+:\d+:\d+: .+ — .+$")
SCHEMA = json.loads((ROOT / "spec" / "output.schema.json").read_text())
ENVELOPE = SCHEMA["oneOf"][0]


def one_line(stderr: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    return lines[0]


def in_pty(args: list[str], columns: int = 40) -> tuple[int, str]:
    """Run wallspec with stdout and stderr on a terminal ``columns`` wide; its output and exit code."""
    leader, follower = pty.openpty()
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", 24, columns, 0, 0))
    env = {**os.environ, "COLUMNS": str(columns), "TERM": "xterm"}
    proc = subprocess.Popen([*WALLSPEC, *args], cwd=ROOT, stdin=follower, stdout=follower, stderr=follower, env=env)
    os.close(follower)
    chunks = []
    while True:
        ready, _, _ = select.select([leader], [], [], 120)
        if not ready:
            proc.kill()
            break
        try:
            data = os.read(leader, 65536)
        except OSError:  # EIO: the child closed the terminal
            break
        if not data:
            break
        chunks.append(data)
    os.close(leader)
    return proc.wait(timeout=60), b"".join(chunks).decode("utf-8", errors="replace").replace("\r\n", "\n")


def assert_envelope(data: dict[str, Any], spec: str = "spec/wall_following.yaml") -> None:
    assert set(ENVELOPE["required"]) <= set(data)
    assert data["wallspec"] == __version__ and data["spec"] == spec
    assert re.fullmatch(ENVELOPE["properties"]["spec_sha256"]["pattern"], data["spec_sha256"])


def test_version() -> None:
    result = run_cli("--version")
    assert (result.returncode, result.stdout) == (0, f"wallspec {__version__}\n")


def test_no_arguments_prints_help_and_exits_0() -> None:
    result = run_cli()
    assert result.returncode == 0 and result.stdout.startswith("Usage: wallspec") and result.stderr == ""
    for command in ("check", "table", "generate", "diff", "sim", "report"):
        assert f"  {command} " in result.stdout


def test_shell_completion_is_offered() -> None:
    assert "--install-completion" in run_cli("--help").stdout
    # typer detects the shell from the parent process (sh under CI, which it does not support);
    # its documented test switch takes the shell as the option's value instead.
    env = {**os.environ, "_TYPER_COMPLETE_TEST_DISABLE_SHELL_DETECTION": "1"}
    result = subprocess.run(
        [*WALLSPEC, "--show-completion", "bash"], cwd=ROOT, capture_output=True, text=True, env=env, check=False
    )
    assert result.returncode == 0 and "_WALLSPEC_COMPLETE=complete_bash" in result.stdout


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (("check", "--frob"), "No such option: --frob"),
        (("sim", "--seed", "x", "--world", "corners", "--impl", "c"), "Input should be a valid integer"),
        (("frobnicate",), "No such command 'frobnicate'"),
        (("diff", "spec/wall_following.yaml"), "Missing argument 'NEW'"),
    ],
)
def test_usage_errors_are_one_line(cli: CliServer, args: tuple[str, ...], words: str) -> None:
    result = cli.run(*args, cwd=ROOT)
    line = one_line(result.stderr)
    assert result.returncode == 2 and words in line and " — see `wallspec" in line
    assert "╭" not in result.stderr and "Usage:" not in result.stderr


def test_impl_is_a_choice_listed_in_help_and_error(cli: CliServer) -> None:
    assert get_args(Impl) == (*IMPLEMENTATIONS, FOLLOWER)  # the built-in follower is no generated target
    help_text = cli.run("sim", "--help", cwd=ROOT).stdout
    assert "--impl <reference|python|c|rust|follower>" in help_text and "[SPEC]" in help_text
    line = one_line(cli.run("sim", "--world", "corners", "--impl", "java", cwd=ROOT).stderr)
    assert all(f"'{name}'" in line for name in (*IMPLEMENTATIONS, FOLLOWER))


@pytest.mark.parametrize("command", ["replay", "ros"])
def test_replay_and_ros_offer_only_generated_code(cli: CliServer, tmp_path: Path, command: str) -> None:
    help_text = cli.run(command, "--help", cwd=ROOT).stdout
    assert "--impl <reference|python|c|rust>" in help_text, help_text
    args = [str(tmp_path / "run.mcap")] if command == "replay" else []
    result = cli.run(command, *args, "--impl", "follower", "--out" if command == "replay" else "--scan",
                     str(tmp_path / "out") if command == "replay" else "/scan", cwd=ROOT)
    line = one_line(result.stderr)
    assert result.returncode == 2 and "'follower' is not one of" in line, result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "out").exists()


def test_unknown_world_lists_the_builtin_worlds(cli: CliServer) -> None:
    result = cli.run("sim", "--world", "nope", "--impl", "c", cwd=ROOT)
    line = one_line(result.stderr)
    assert result.returncode == 2 and line.startswith("--world nope: ")
    assert all(name in line for name in builtin_world_names())
    assert all(name in " ".join(cli.run("sim", "--help", cwd=ROOT).stdout.split()) for name in builtin_world_names())


def test_spec_is_positional_in_sim_with_spec_kept_as_alias(cli: CliServer) -> None:
    runs = [
        cli.run("sim", *first, "--world", "corners", "--impl", "python", "--max-time", "3", "--json", cwd=ROOT)
        for first in (("spec/current_only.yaml",), ("--spec", "spec/current_only.yaml"))
    ]
    for result in runs:
        assert result.returncode == 1, result.stderr  # no lap in 3 s
        assert json.loads(result.stdout)["spec"] == "spec/current_only.yaml"
    first, second = (json.loads(r.stdout)["runs"][0] for r in runs)
    assert first["actions_sha256"] == second["actions_sha256"] and first["steps"] == second["steps"]


@pytest.mark.parametrize(
    "args",
    [
        ("check", "--json"),
        ("table", "--json"),
        ("diff", "spec/current_only.yaml", "spec/wall_following.yaml", "--json"),
        ("sim", "--world", "simple_room", "--impl", "c", "--max-time", "5", "--json"),
    ],
)
def test_every_json_output_has_the_envelope(cli: CliServer, args: tuple[str, ...]) -> None:
    data = json.loads(cli.run(*args, cwd=ROOT).stdout)
    assert_envelope(data)


def test_sim_json_floats_are_rounded_to_their_precision(cli: CliServer) -> None:
    text = cli.run("sim", "--world", "simple_room", "--impl", "c", "--max-time", "5", "--json", cwd=ROOT).stdout
    decimals = [len(m) for m in re.findall(r"\d\.(\d+)", text)]
    assert decimals and max(decimals) <= 4, text
    run = json.loads(text)["runs"][0]
    assert run["path_length_m"] == round(run["path_length_m"], 3) and run["sim_time_s"] == round(run["sim_time_s"], 3)


@pytest.mark.parametrize(
    "args", [("check",), ("table",), ("diff", "spec/wall_following.yaml"), ("sim", "--world", "corners", "--impl", "c")]
)
def test_bad_input_with_json_prints_the_error_object(cli: CliServer, args: tuple[str, ...]) -> None:
    bad = "tests/fixtures/invalid/unknown_action.yaml" if args[0] != "sim" else "tests/fixtures/invalid/short_row.yaml"
    result = cli.run(*args, bad, "--json", cwd=ROOT)
    assert result.returncode == 2
    error = json.loads(result.stdout)["error"]
    assert set(error) == set(SCHEMA["$defs"]["error"]["required"])
    assert error["file"] == bad and isinstance(error["line"], int) and isinstance(error["col"], int)
    assert result.stderr.startswith(f"{bad}:{error['line']}:{error['col']}: {error['message']} — {error['fix']}")


def test_usage_error_with_json_prints_the_error_object(cli: CliServer) -> None:
    result = cli.run("check", "--json", "--frob", cwd=ROOT)
    assert result.returncode == 2 and "--frob" in json.loads(result.stdout)["error"]["message"]


def test_check_table_has_one_verdict_column_and_the_counterexample(cli: CliServer) -> None:
    result = cli.run("check", "tests/fixtures/broken/mirror_broken.yaml", cwd=ROOT)
    header = next(line for line in result.stdout.splitlines() if "check" in line and "seconds" in line)
    assert re.findall(r"\w+", header) == ["check", "verdict", "seconds", "counterexample"]
    mirror = next(line for line in result.stdout.splitlines() if line.strip("│┃ ").startswith("mirror"))
    assert "failed" in mirror and '"k1"' in mirror and "proved" not in mirror


def test_an_error_line_is_not_wrapped_in_a_40_column_terminal(tmp_path: Path) -> None:
    spec = tmp_path / "a_rather_long_file_name_for_a_narrow_terminal.yaml"
    spec.write_text(PAPER.read_text(encoding="utf-8").replace("1: [forward,", "1: [forwrd,", 1))
    code, text = in_pty(["check", str(spec)])
    assert code == 2
    lines = [line for line in text.splitlines() if "forwrd" in line]
    assert len(lines) == 1 and len(lines[0]) > 40 and POSITIONED.match(lines[0].strip()), text


def test_a_usage_error_is_one_line_in_a_40_column_terminal() -> None:
    code, text = in_pty(["sim", "--world", "corners", "--impl", "java"])
    assert code == 2 and len(text.strip().splitlines()) == 1, text
