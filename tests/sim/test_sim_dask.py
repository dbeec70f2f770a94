"""A campaign on Dask workers that cannot read this checkout gives the local campaign's runs.

The workers are `dask worker` processes started in an empty temporary folder, from the
installed package alone: the wheel of the committed files, unpacked there, with the venv's
other packages on PYTHONPATH but not its site folder (``python -S``: the editable install's
import hook, which maps ``wallspec`` into the checkout, never runs), no current folder on
sys.path (``-P``), and an audit hook that fails any open, listing or dlopen of a path in the
checkout (but in the venv, when it lies there: the interpreter and the third-party packages).
Their temporary and cache folders are their own, so they build every target from the code the
jobs carry. The scheduler is a ``LocalCluster`` without workers of its own: those would be
started by this process, with its sys.path.
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import sysconfig
import textwrap
import time
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from tests.conftest import PAPER, ROOT
from tests.test_wheel import built_wheel
from wallspec.sim import campaign
from wallspec.sim.campaign import Faults, campaign_jobs, run_campaign
from wallspec.sim.executor import DaskExecutor, LocalExecutor
from wallspec.spec import load
from wallspec.spec.errors import Refusal

pytestmark = pytest.mark.slow

IMPLS = ("python", "c")
ROOMS, SEED, MAX_TIME_S = 4, 20, 20.0

# Run by each worker before distributed is imported: the checkout is unreadable from here on.
LAUNCHER = """
import os, sys

CHECKOUT, VENV = sys.argv.pop(1), sys.argv.pop(1)


def under(path, folder):
    return path == folder or path.startswith(folder + os.sep)


def unreadable(event, args):
    if event in ("open", "os.listdir", "os.scandir", "ctypes.dlopen") and args and isinstance(args[0], (str, bytes)):
        path = os.path.abspath(os.fsdecode(args[0]))
        if under(path, CHECKOUT) and not under(path, VENV):
            raise PermissionError(f"this worker may not read the checkout: {path}")


sys.addaudithook(unreadable)
from distributed.cli.dask_worker import main

sys.exit(main())
"""


def _worker_home(tmp_path: Path) -> tuple[Path, dict[str, str]]:
    """The empty folder the workers run in, and their environment."""
    site = tmp_path / "site"
    zipfile.ZipFile(built_wheel(tmp_path / "wheel")).extractall(site)
    home = tmp_path / "worker"
    (home / "tmp").mkdir(parents=True)
    (tmp_path / "launch.py").write_text(textwrap.dedent(LAUNCHER), encoding="utf-8")
    env = {
        "PATH": os.environ["PATH"],
        "HOME": str(home),
        "TMPDIR": str(home / "tmp"),
        "XDG_CACHE_HOME": str(home / "cache"),
        "PYTHONPATH": os.pathsep.join([str(site), sysconfig.get_paths()["purelib"]]),
        "PYTHONSAFEPATH": "1",
    }
    return home, env


@dataclass(frozen=True)
class Cluster:
    address: str
    home: Path  # where the workers run


@pytest.fixture(scope="module")
def cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Cluster]:
    from distributed import Client, LocalCluster

    tmp_path = tmp_path_factory.mktemp("dask")
    home, env = _worker_home(tmp_path)
    with LocalCluster(n_workers=0, host="127.0.0.1", dashboard_address=None) as local:  # type: ignore[no-untyped-call]
        command = [sys.executable, "-S", "-P", str(tmp_path / "launch.py"), str(ROOT), sys.prefix,
                   local.scheduler_address, "--nthreads", "1", "--no-nanny", "--no-dashboard"]
        logs = [tmp_path / f"worker-{i}.log" for i in range(2)]
        workers = [subprocess.Popen(command, cwd=home, env=env, stdout=subprocess.DEVNULL, stderr=log.open("wb"))
                   for log in logs]

        def where_am_i() -> dict[str, Any]:  # sent by value: the workers cannot import the tests
            import wallspec

            return {"cwd": os.getcwd(), "wallspec": wallspec.__file__, "sys_path": list(sys.path)}

        try:
            with Client(local.scheduler_address, set_as_default=False) as client:  # type: ignore[no-untyped-call]
                deadline = time.monotonic() + 60
                while len(client.scheduler_info()["workers"]) < 2:
                    dead = [log.read_text()[-2000:] for w, log in zip(workers, logs, strict=True)
                            if w.poll() is not None]
                    assert not dead and time.monotonic() < deadline, dead
                    time.sleep(0.2)
                where = client.run(where_am_i)
            assert len(where) == 2
            for found in where.values():
                assert found["cwd"] == str(home) and found["wallspec"].startswith(str(tmp_path / "site"))
                assert not [p for p in found["sys_path"] if p.startswith(str(ROOT)) and not p.startswith(sys.prefix)]
            yield Cluster(local.scheduler_address, home)
        finally:
            for w in workers:
                w.terminate()
            for w in workers:
                w.wait(timeout=30)


def test_a_campaign_on_workers_outside_the_checkout_equals_the_local_one(cluster: Cluster, tmp_path: Path) -> None:
    # The spec in a folder of its own, named by an absolute path, as in the trial by hand.
    spec = tmp_path / "elsewhere" / "my.yaml"
    spec.parent.mkdir()
    spec.write_bytes(PAPER.read_bytes())
    jobs = campaign_jobs(load(spec), IMPLS, ROOMS, SEED, Faults(), MAX_TIME_S, generated=ROOT / "generated",
                         build=ROOT / "build")
    assert [str(ROOT).encode() in pickle.dumps(job) for job in jobs] == [False] * len(jobs)

    with DaskExecutor(cluster.address) as pool:
        remote = run_campaign(str(spec), IMPLS, ROOMS, SEED, Faults(), executor=pool, max_time_s=MAX_TIME_S)
    # The workers built the C target themselves, in their own scratch cache, from the jobs' code.
    assert list((cluster.home / "tmp").glob("wallspec-rooms-*/c-*/build/libwallfollow-c-*.so"))
    with LocalExecutor(2) as here:
        local = run_campaign(str(spec), IMPLS, ROOMS, SEED, Faults(), executor=here, max_time_s=MAX_TIME_S)

    def actions(result: dict[str, Any]) -> dict[tuple[int, str], str]:
        return {(r["seed"], r["impl"]): r["actions_sha256"] for r in result["runs"]}

    assert len(actions(remote)) == ROOMS * len(IMPLS)
    assert actions(remote) == actions(local)
    assert remote["identical_actions"] and local["identical_actions"]

    def stable(result: dict[str, Any]) -> list[dict[str, Any]]:
        return [{k: v for k, v in r.items() if k != "real_time_factor"} for r in result["runs"]]

    assert stable(remote) == stable(local)


def test_a_refusal_on_a_worker_reaches_the_cli_as_its_one_line(
    cluster: Cluster, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from wallspec import cli

    def refusing_job(job: Any, **_options: Any) -> dict[str, Any]:  # sent by value: defined here
        raise Refusal(f"room {job.seed} refused on the worker", "do what this line says", file="world.yaml", line=3,
                      col=1)

    monkeypatch.setattr(campaign, "run_job", refusing_job)
    out = tmp_path / "out"
    monkeypatch.setattr("sys.argv", ["wallspec", "sim", "--campaign", "1", "--seed", "7", "--impl", "python",
                                     "--executor", cluster.address, "--out", str(out)])
    with pytest.raises(SystemExit) as stop:
        cli.main()
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.splitlines()[-1] == "world.yaml:3:1: room 7 refused on the worker — do what this line says", err
    assert "Traceback" not in err and not out.exists()
