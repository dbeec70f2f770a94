"""Every command with ``--out`` (or ``--plot``) refuses an output it could not write before any
work: one line, exit 2, no simulation, build or tune started (each of those prints its progress on
stderr first, so one line is the proof), and the path left as it was."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest
import typer

from tests.conftest import PAPER, ROOT
from tests.support.cli_server import CliServer
from tests.test_cli import one_line
from wallspec.commands.common import out_dir_or_exit

COMMANDS: dict[str, Callable[[Path, Path], list[str]]] = {
    "review": lambda out, tmp: ["review", str(PAPER), str(PAPER), "--rooms", "1", "--out", str(out)],
    "report": lambda out, tmp: ["report", "--out", str(out)],
    "tune": lambda out, tmp: ["tune", str(PAPER), "--budget", "1", "--rooms", "1", "--out", str(out)],
    "replay": lambda out, tmp: ["replay", str(tmp / "no_bag_needed"), "--out", str(out)],
    "campaign": lambda out, tmp: ["sim", "--campaign", "1", "--impl", "python", "--out", str(out)],
}


def _a_file(tmp: Path) -> tuple[Path, str]:
    (tmp / "taken").write_text("mine\n")
    return tmp / "taken", "exists and is not a directory"


def _below_a_file(tmp: Path) -> tuple[Path, str]:
    (tmp / "taken").write_text("mine\n")
    return tmp / "taken" / "out", f"{tmp / 'taken'} is not a directory"


def _unwritable_parent(tmp: Path) -> tuple[Path, str]:
    # nobody, root included, may create entries in /proc/sys
    return Path("/proc/sys/wallspec-out"), "cannot write into /proc/sys"


def _sysfs(tmp: Path) -> tuple[Path, str]:
    # access() says yes to root here, yet nobody may create a directory in /sys
    return Path("/sys/wallspec-out"), "cannot write into /sys"


LINUX = pytest.mark.skipif(not Path("/proc/sys").is_dir() or not Path("/sys").is_dir(),
                           reason="needs Linux's /proc/sys and /sys")
BAD_OUTS = {"a file": _a_file, "below a file": _below_a_file, "unwritable parent": _unwritable_parent,
            "sysfs": _sysfs}


@LINUX
@pytest.mark.parametrize("bad", sorted(BAD_OUTS))
@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_a_bad_out_is_refused_before_any_work(tmp_path: Path, cli: CliServer, command: str, bad: str) -> None:
    out, why = BAD_OUTS[bad](tmp_path)
    result = cli.run(*COMMANDS[command](out, tmp_path), cwd=ROOT, timeout=60)
    line = one_line(result.stderr)
    assert result.returncode == 2, result.stderr
    assert line.startswith(f"--out {out}: {why}") and " — " in line, line
    assert "Errno" not in line
    if (tmp_path / "taken").exists():
        assert (tmp_path / "taken").read_text() == "mine\n"


PLOT_COMMANDS: dict[str, Callable[[Path], list[str]]] = {
    "world": lambda plot: ["world", "simple_room", "--plot", str(plot)],
    "sim": lambda plot: ["sim", "--world", "simple_room", "--impl", "c", "--plot", str(plot)],
}


@LINUX
@pytest.mark.parametrize("bad", sorted(BAD_OUTS))
@pytest.mark.parametrize("command", sorted(PLOT_COMMANDS))
def test_a_bad_plot_dir_is_refused_before_any_work(tmp_path: Path, cli: CliServer, command: str, bad: str) -> None:
    plot, why = BAD_OUTS[bad](tmp_path)
    result = cli.run(*PLOT_COMMANDS[command](plot), cwd=ROOT, timeout=60)
    line = one_line(result.stderr)
    assert result.returncode == 2, result.stderr
    assert line.startswith(f"--plot {plot}: {why}") and " — " in line, line
    assert result.stdout == ""  # no lap table: nothing was run
    if (tmp_path / "taken").exists():
        assert (tmp_path / "taken").read_text() == "mine\n"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_tune_into_a_read_only_directory_is_one_plain_line(tmp_path: Path, cli: CliServer) -> None:
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    result = cli.run(*COMMANDS["tune"](locked, tmp_path), cwd=ROOT)
    assert result.returncode == 2 and one_line(result.stderr) == (
        f"--out {locked}: cannot write into {locked} — choose a directory you can write to"
    )


def test_a_read_only_file_system_is_named(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    real = os.statvfs

    class ReadOnly:
        def __init__(self, path: str) -> None:
            self.f_flag = real(path).f_flag | os.ST_RDONLY

    monkeypatch.setattr(os, "statvfs", ReadOnly)
    with pytest.raises(typer.Exit) as stop:
        out_dir_or_exit(tmp_path / "out")
    assert stop.value.exit_code == 2
    assert capsys.readouterr().err.strip() == (
        f"--out {tmp_path / 'out'}: cannot write into {tmp_path}: a read-only file system — "
        "choose a directory on a writable one"
    )
