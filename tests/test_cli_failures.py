"""Hostile paths and misuse: positions never become emoji, every problem is one line,
odd paths are refused in one line, --out may be a symlink, and Ctrl-C is never a verdict."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from tests.conftest import PAPER, ROOT, WALLSPEC
from tests.support.cli_server import CliServer
from tests.test_cli import POSITIONED, in_pty, one_line

ROW_1 = "    1: [forward, left, fx, right, left, right, fx, fx]\n"


def typo_at_line(tmp_path: Path, line: int) -> Path:
    """The paper spec with an unknown action in Table 1 row 1, moved down to ``line``."""
    text = PAPER.read_text(encoding="utf-8")
    at = text[: text.index(ROW_1)].count("\n") + 1
    spec = tmp_path / f"error_at_line_{line}.yaml"
    spec.write_text("#\n" * (line - at) + text.replace(ROW_1, ROW_1.replace("[forward,", "[forwrd,")))
    return spec


@pytest.mark.parametrize("line", [100, 1234])
def test_line_numbers_are_not_emoji(tmp_path: Path, cli: CliServer, line: int) -> None:
    spec = typo_at_line(tmp_path, line)
    for stderr in (cli.run("check", str(spec), cwd=ROOT).stderr, in_pty(["check", str(spec)])[1]):
        shown = one_line(stderr)
        assert shown.startswith(f"{spec}:{line}:9: unknown action 'forwrd'"), shown
        assert "💯" not in stderr and "🔢" not in stderr


def test_shortcodes_in_values_are_quoted_as_written(tmp_path: Path, cli: CliServer) -> None:
    spec = tmp_path / "shortcode.yaml"
    spec.write_text(PAPER.read_text(encoding="utf-8").replace(ROW_1, ROW_1.replace("[forward,", "[':smile: :100:',")))
    for stderr in (cli.run("check", str(spec), cwd=ROOT).stderr, in_pty(["check", str(spec)])[1]):
        assert "':smile: :100:'" in one_line(stderr) and "😄" not in stderr


def test_each_problem_is_one_positioned_line_whatever_its_length(tmp_path: Path, cli: CliServer) -> None:
    spec = tmp_path / ("x" * 150 + ".yaml")
    text = PAPER.read_text(encoding="utf-8")
    long_name = "f" * 150
    for row in ("    2: [", "    4: ["):
        text = text.replace(f"{row}forward,", f"{row}{long_name},")
    spec.write_text(text)
    for stderr in (cli.run("check", str(spec), cwd=ROOT).stderr, in_pty(["check", str(spec)], columns=40)[1]):
        lines = stderr.strip().splitlines()
        assert len(lines) == 2 and all(POSITIONED.match(line) for line in lines), stderr
        assert max(len(line) for line in lines) > 200


def test_a_refused_generate_has_no_unpositioned_line(tmp_path: Path, cli: CliServer) -> None:
    out = tmp_path / "gen"
    result = cli.run("generate", "tests/fixtures/broken/mirror_broken.yaml", "--out", str(out), cwd=ROOT)
    assert result.returncode == 1 and not out.exists()
    lines = result.stderr.strip().splitlines()
    assert lines and all(POSITIONED.match(line) for line in lines), result.stderr
    assert all(f"{out}: nothing written (or --allow-failed-proofs)" in line for line in lines)


def test_generate_out_root_is_refused(cli: CliServer) -> None:
    result = cli.run("generate", "--out", "/", cwd=ROOT)
    assert result.returncode == 2 and "file system root" in one_line(result.stderr)


def test_a_symlink_loop_as_spec_is_refused(tmp_path: Path, cli: CliServer) -> None:
    loop = tmp_path / "loop.yaml"
    loop.symlink_to(loop)
    for command in ("check", "generate", "table", "report"):
        result = cli.run(command, str(loop), cwd=ROOT)
        line = one_line(result.stderr)
        assert result.returncode == 2 and line.startswith(f"{loop}:1:1: cannot read the file ("), result.stderr


def test_a_fifo_as_spec_is_refused_without_blocking(tmp_path: Path, cli: CliServer) -> None:
    fifo = tmp_path / "spec.yaml"
    os.mkfifo(fifo)
    result = cli.run("check", str(fifo), cwd=ROOT, timeout=20)
    expected = f"{fifo}:1:1: not a regular file — give the path of a spec YAML file"
    assert result.returncode == 2 and one_line(result.stderr) == expected


def test_a_directory_as_world_is_refused(tmp_path: Path, cli: CliServer) -> None:
    result = cli.run("sim", "--world", str(tmp_path), "--impl", "python", cwd=ROOT)
    assert result.returncode == 2 and "not a regular file" in one_line(result.stderr)


@pytest.mark.parametrize("kind", ["file", "foreign"])
def test_campaign_output_is_checked_before_any_room_runs(tmp_path: Path, cli: CliServer, kind: str) -> None:
    out = tmp_path / "campaign"
    if kind == "file":
        out.write_text("not a directory\n")
    else:
        out.mkdir()
        (out / "notes.txt").write_text("mine\n")
    start = time.monotonic()
    result = cli.run("sim", "--campaign", "1", "--impl", "python", "--out", str(out), cwd=ROOT)
    assert result.returncode == 2 and one_line(result.stderr).startswith(f"--out {out}: "), result.stderr
    assert "Traceback" not in result.stderr and time.monotonic() - start < 20  # refused before any run
    assert (out.read_text() if kind == "file" else (out / "notes.txt").read_text()) in ("not a directory\n", "mine\n")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_campaign_into_a_read_only_directory_is_refused(tmp_path: Path, cli: CliServer) -> None:
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    result = cli.run("sim", "--campaign", "1", "--impl", "python", "--out", str(locked / "c"), cwd=ROOT)
    assert result.returncode == 2 and "cannot write into" in one_line(result.stderr)


def test_out_as_a_symlink_to_a_generated_tree_swaps_the_target(tmp_path: Path, cli: CliServer) -> None:
    real = tmp_path / "real_gen"
    link = tmp_path / "gen"
    assert cli.run("generate", "spec/current_only.yaml", "--out", str(real), cwd=ROOT).returncode == 0
    link.symlink_to(real)
    result = cli.run("generate", "--out", str(link), cwd=ROOT)
    assert result.returncode == 0, result.stderr
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert "spec/wall_following.yaml" in (real / "MANIFEST").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gen", "real_gen"]  # no staging entry left
    assert cli.run("generate", "--out", str(link), "--check", cwd=ROOT).returncode == 0


def test_out_as_a_dangling_symlink_is_refused(tmp_path: Path, cli: CliServer) -> None:
    link = tmp_path / "gen"
    link.symlink_to(tmp_path / "nowhere")
    result = cli.run("generate", "--out", str(link), cwd=ROOT)
    assert result.returncode == 2 and "symlink to nothing" in one_line(result.stderr)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gen"]


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt(args: list[str], after: float | str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    """Run wallspec in its own process group and Ctrl-C the group (as a terminal does)
    ``after`` seconds, or once ``after`` appears on stderr."""
    proc = subprocess.Popen(
        [*WALLSPEC, *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        # As from a terminal: a suite started in the background (`cmd &` in a script) hands
        # its children SIGINT ignored, and Python then never raises KeyboardInterrupt.
        preexec_fn=_default_sigint,
    )
    assert proc.stderr is not None
    if isinstance(after, str):
        seen = ""
        while after not in seen:
            char = proc.stderr.read(1)
            assert char, f"exited before {after!r}: {seen}"
            seen += char
    else:
        time.sleep(after)
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=timeout)
    return subprocess.CompletedProcess(args, proc.returncode, out, err)


INTERRUPTED = "wallspec: interrupted — earlier output is unchanged; run the command again to finish"


def test_ctrl_c_during_check_exits_130_with_one_line(tmp_path: Path) -> None:
    from tests.support.specgen import synthetic, write

    spec = write(synthetic(7), tmp_path / "seven.yaml")  # 128 states: loading and proving take seconds
    result = interrupt(["check", str(spec)], after=1.5)  # past start-up, before the proofs end
    assert (result.returncode, result.stderr.strip()) == (130, INTERRUPTED), result.stderr


def test_ctrl_c_during_report_keeps_the_previous_report(tmp_path: Path) -> None:
    out = tmp_path / "reports"
    out.mkdir()
    before = {"report.md": b"previous\n", "report.json": b"{}\n"}
    for name, data in before.items():
        (out / name).write_bytes(data)
    result = interrupt(["report", "--out", str(out), "--worlds", "corners"], after="report: ")  # under way
    assert result.returncode == 130 and result.stderr.strip().splitlines()[-1] == INTERRUPTED, result.stderr
    assert "Traceback" not in result.stderr
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["reports"]


def test_ctrl_c_during_a_campaign_keeps_the_previous_campaign(tmp_path: Path) -> None:
    out = tmp_path / "campaign"
    out.mkdir()
    (out / "campaign.json").write_text('{"previous": true}\n')
    result = interrupt(["sim", "--campaign", "400", "--impl", "python", "--out", str(out)], after=3.0)  # ~1 min
    assert result.returncode == 130 and result.stderr.strip().splitlines()[-1] == INTERRUPTED, result.stderr
    assert "Traceback" not in result.stderr
    assert [p.name for p in out.iterdir()] == ["campaign.json"]
    assert (out / "campaign.json").read_text() == '{"previous": true}\n'


def test_ctrl_c_stops_the_largest_campaign_at_once(tmp_path: Path) -> None:
    """300000 jobs: the pool keeps only a few in flight, so an interrupt finds little to cancel
    (with the whole batch queued up front, the workers ran on after the message)."""
    result = interrupt(["sim", "--campaign", "100000", "--out", str(tmp_path / "big")], after=4.0, timeout=20)
    assert result.returncode == 130 and result.stderr.strip().splitlines()[-1] == INTERRUPTED, result.stderr
    assert list(tmp_path.iterdir()) == []


def test_an_interrupt_wrapped_by_ctypes_or_raised_while_handling_one_counts() -> None:
    import ctypes

    from wallspec.cli import _interrupted

    assert _interrupted(ctypes.ArgumentError("argument 1: KeyboardInterrupt: "))
    assert not _interrupted(ctypes.ArgumentError("argument 1: TypeError: wrong type"))
    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise RuntimeError("cleanup failed") from None
    except RuntimeError as during:
        assert _interrupted(during)  # __cause__ is suppressed, __context__ still holds the interrupt
    assert not _interrupted(ValueError("a bug"))
