"""Campaign jobs: plots only when asked, one target build and load per worker."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.conftest import PAPER, ROOT, run_cli
from wallspec.codegen.load import load_built
from wallspec.codegen.targets import Target
from wallspec.sim import campaign, jobs
from wallspec.sim.campaign import Faults, campaign_jobs, run_campaign
from wallspec.sim.executor import LocalExecutor
from wallspec.spec import Spec


def test_by_default_failures_are_saved_without_plots(tmp_path: Path) -> None:
    with LocalExecutor(1) as pool:
        result = run_campaign(str(PAPER), ["python"], 2, 5, Faults(), max_time_s=20.0, out_dir=tmp_path, executor=pool)
    assert [r["lap_completed"] for r in result["runs"]] == [False, False]  # 20 s is too short for a lap
    failures = tmp_path / "failures"
    assert sorted(p.name for p in failures.iterdir()) == ["room-5.yaml", "room-6.yaml"]
    assert all("replay" in r for r in result["runs"])


def test_plots_all_draws_laps_too(tmp_path: Path) -> None:
    # Room 1009 is lapped in about 69 s; room 1010 is not lapped within 100 s.
    with LocalExecutor(1) as pool:
        result = run_campaign(
            str(PAPER), ["python"], 2, 1009, Faults(), max_time_s=100.0, out_dir=tmp_path, executor=pool, plots="all"
        )
    laps = {r["seed"]: r["lap_completed"] for r in result["runs"]}
    assert laps == {1009: True, 1010: False}
    assert (tmp_path / "laps" / "room-1009_python_trajectory.png").exists()
    assert (tmp_path / "failures" / "room-1010_python_k.svg").exists()
    assert not (tmp_path / "laps" / "room-1010_python_trajectory.png").exists()
    assert not (tmp_path / "failures" / "room-1009.yaml").exists()


def test_a_worker_builds_and_loads_each_target_once(monkeypatch: pytest.MonkeyPatch, paper: Spec) -> None:
    targets: list[str] = []

    def counted_target(impl: str, *args: Any) -> Target:
        targets.append(impl)
        return load_built(impl, *args)

    monkeypatch.setattr(jobs, "load_built", counted_target)
    monkeypatch.setattr(jobs, "_loaded", type(jobs._loaded)())  # a worker that has loaded nothing yet
    batch = campaign_jobs(paper, ("python", "reference"), 3, 1, Faults(), 3.0, generated=ROOT / "generated",
                          build=ROOT / "build")
    records = [campaign.run_job(job) for job in batch]
    assert targets == ["python", "reference"]
    # Each job still starts from the initial history: the same room gives the same actions.
    by_seed = {(r["seed"], r["impl"]): r["actions_sha256"] for r in records}
    assert sorted(by_seed) == [(s, impl) for s in (1, 2, 3) for impl in ("python", "reference")]
    assert all(by_seed[(s, "python")] == by_seed[(s, "reference")] for s in (1, 2, 3))


def test_a_job_carries_the_generated_code_not_its_path(paper: Spec) -> None:
    """What a worker on another machine needs is in the job: the files of the target, byte for
    byte as generated/ holds them, and no path of this checkout."""
    import pickle

    (job,) = campaign_jobs(paper, ("c",), 1, 0, Faults(), 3.0, generated=ROOT / "generated", build=ROOT / "build")
    assert dict(job.target.files) == {
        rel: (ROOT / "generated" / rel).read_bytes()
        for rel in ("c/examples/WallFollow/WallFollow.ino", "c/library.json", "c/library.properties",
                    "c/wallfollow.c", "c/wallfollow.h")
    }
    assert str(ROOT).encode() not in pickle.dumps(job)


def test_unknown_plots_choice_exits_2(tmp_path: Path) -> None:
    result = run_cli("sim", "--campaign", "1", "--plots", "some", "--out", str(tmp_path))
    assert result.returncode == 2 and "'--plots': 'some' is not one of 'none', 'failed', 'all'" in result.stderr


@pytest.mark.parametrize(
    ("args", "line"),
    [
        (["--campaign", "99999999999999", "--impl", "c"], "--campaign 99999999999999: at most 100000 rooms"),
        (["--campaign", "1", "--all", "--impl", "c"], "--all runs every implementation — drop --impl, or --all"),
        # `sim` and `campaign` are two commands: each refuses the other's options as unknown
        (["--campaign", "2", "--plot", "PLOTS"], "wallspec campaign: No such option: --plot"),
        (["--world", "corners", "--impl", "c", "--plots", "all"], "wallspec sim: No such option: --plots"),
        (["--world", "corners", "--impl", "c", "--executor", "tcp://h:1"], "wallspec sim: No such option: --executor"),
        (["--world", "corners", "--impl", "c", "--out", "OUT"], "wallspec sim: No such option: --out"),
        (["--campaign", "0", "--impl", "c"], "--campaign 0: a campaign needs rooms — use a number of rooms >= 1"),
    ],
)
def test_options_that_do_not_go_together_are_refused(cli: Any, tmp_path: Path, args: list[str], line: str) -> None:
    args = [str(tmp_path / a) if a in ("PLOTS", "OUT") else a for a in args]
    if "--out" not in args and "--world" not in args:
        args += ["--out", str(tmp_path / "out")]
    r = cli.run("sim", *args, cwd=ROOT)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and line in r.stderr, r.stderr
    assert list(tmp_path.iterdir()) == []  # nothing was written, not even an empty folder


def test_bad_outputs_are_refused_before_any_room_runs(cli: Any, tmp_path: Path) -> None:
    dangling = tmp_path / "dangling"
    dangling.symlink_to(tmp_path / "nowhere")
    a_file = tmp_path / "a_file"
    a_file.write_text("kept\n")
    earlier = tmp_path / "earlier"
    (earlier / "failures").mkdir(parents=True)
    (earlier / "campaign.json").write_text("{}\n")
    (earlier / "failures" / "room-3.yaml").write_text("kept\n")
    (earlier / "notes.txt").write_text("mine\n")
    (earlier / "failures" / "why.md").write_text("mine\n")
    cases = {
        dangling: "is a symlink to nothing that exists — point it at a directory, or remove it",
        a_file / "sub": f"{a_file} is not a directory",
        earlier: "holds failures/why.md, notes.txt, which no campaign writes",
    }
    for out, words in cases.items():
        # 100 rooms would take minutes: a refusal that comes at once was made before any ran.
        r = cli.run("sim", "--campaign", "100", "--impl", "c", "--out", str(out), cwd=ROOT, timeout=30)
        assert r.returncode == 2 and words in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert a_file.read_text() == "kept\n" and not (tmp_path / "nowhere").exists()
    assert sorted(p.name for p in earlier.rglob("*")) == ["campaign.json", "failures", "notes.txt", "room-3.yaml",
                                                            "why.md"]


def test_campaign_json_is_the_envelope_with_the_campaign(cli: Any, tmp_path: Path) -> None:
    import json

    from wallspec.commands.common import measured

    r = cli.run("sim", "--campaign", "1", "--impl", "c", "--max-time", "5", "--json", "--out", str(tmp_path / "c"),
                cwd=ROOT)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    written = json.loads((tmp_path / "c" / "campaign.json").read_text())
    assert data["spec_sha256"] == written["spec_sha256"] and data["wallspec"]
    # campaign.json's contents, in the --json precision every command uses
    assert {k: data[k] for k in ("count", "seed", "targets", "runs")} == {
        k: measured(written[k], k) for k in ("count", "seed", "targets", "runs")
    }


def test_an_unreachable_scheduler_is_one_line_and_nothing_is_written(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from wallspec import cli
    from wallspec.sim import executor

    def unreachable(_self: object, _address: str) -> None:
        raise OSError("refused")

    monkeypatch.setattr(executor.DaskExecutor, "__init__", unreachable)
    out = tmp_path / "out"
    monkeypatch.setattr("sys.argv", ["wallspec", "campaign", "--rooms", "1", "--impl", "c", "--executor", "tcp://h:1",
                                     "--out", str(out)])
    with pytest.raises(SystemExit) as stop:
        cli.main()
    assert stop.value.code == 2
    assert capsys.readouterr().err.splitlines() == [
        "--executor tcp://h:1: no Dask scheduler answers (refused) — start one with `dask scheduler`"
    ]
    assert not out.exists()


@pytest.mark.parametrize(
    "args",
    [
        ["campaign", "--rooms", "1", "--impl", "c"],
        ["sim", "--campaign", "1", "--impl", "c"],
        ["review", str(PAPER), str(PAPER), "--rooms", "0", "--worlds", "corners"],
        ["tune", str(PAPER), "--budget", "1"],
    ],
    ids=["campaign", "sim --campaign", "review", "tune"],
)
def test_a_malformed_executor_is_one_line_from_every_command_that_takes_one(
    cli: Any, tmp_path: Path, args: list[str]
) -> None:
    out = tmp_path / "out"
    r = cli.run(*args, "--executor", "ftp://h:1", "--out", str(out), cwd=ROOT)
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().splitlines() == [
        "--executor ftp://h:1: not an executor — use 'local' or a Dask scheduler address such as tcp://HOST:8786"
    ]
    assert not out.exists()


def _refusal(out: Path, capsys: pytest.CaptureFixture[str]) -> str:
    import typer

    from wallspec.commands.campaign import campaign_out_or_exit

    with pytest.raises(typer.Exit) as stop:
        campaign_out_or_exit(out)
    assert stop.value.exit_code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1
    return lines[0]


def test_a_mount_point_or_an_unusable_name_is_refused_before_any_room_runs(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A campaign swaps its whole directory in at the end, which a mount point (a Docker volume)
    cannot take: that, and a name too long for the file system, are refused up front."""
    import os

    volume = tmp_path / "volume"
    volume.mkdir()
    real_ismount = os.path.ismount
    monkeypatch.setattr(os.path, "ismount", lambda p: os.fspath(p) == str(volume) or real_ismount(p))
    assert _refusal(volume, capsys) == (
        f"--out {volume}: {volume} is a mount point, which cannot be swapped for the new tree — "
        "give a directory inside it"
    )
    long = tmp_path / ("a" * 300)
    assert _refusal(long, capsys).startswith(f"--out {long}: cannot use this path (File name too long) — ")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["volume"]


def test_a_missing_compiler_is_a_build_error_with_its_fix(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    from wallspec.codegen.build import BuildError, compile_library

    monkeypatch.setenv("CC", str(tmp_path / "no-cc"))
    source = tmp_path / "x.c"
    source.write_text("int x;\n")
    with pytest.raises(BuildError) as caught:
        compile_library([source], tmp_path / "libx.so", ["-shared"])
    assert str(caught.value) == (
        f"{tmp_path / 'no-cc'}: cannot run it (No such file or directory) — install it (scripts/setup-system), "
        "or set CC to a C compiler"
    )
    assert not (tmp_path / "libx.so").exists()


def test_the_local_pool_keeps_a_few_jobs_in_flight_and_the_order() -> None:
    """A huge batch is not queued whole: a Ctrl-C then finds only a few jobs to cancel."""
    from wallspec.sim.executor import LocalExecutor

    taken = 0

    def items() -> Any:
        nonlocal taken
        for i in range(1000):
            taken += 1
            yield i

    with LocalExecutor(2) as pool:
        results = pool.map(abs, items())
        assert next(results) == 0
        assert taken <= 4 * 2 + 1
        assert list(results) == list(range(1, 1000))


def test_the_campaign_table_names_the_rooms_the_guard_fired_in() -> None:
    from wallspec.commands.campaign import guard_fired_text

    assert guard_fired_text([], 0) == "never"
    assert guard_fired_text([1000003], 38) == "1 room (1000003), 38 scans"
    many = list(range(1000000, 1000007))
    assert guard_fired_text(many, 90) == "7 rooms (1000000, 1000001, 1000002, 1000003, 1000004, …), 90 scans"
