"""Run ``wallspec`` many times without paying its start-up each time.

Importing the CLI (typer, rich, pydantic, ruamel, z3) takes about 0.3 s, which dominates a
run that rejects a bad spec. This server imports it once, then forks a fresh child per
request. The child is a real process with its own stdout, stderr and exit status: it runs
the console script's ``main()`` exactly as the installed entry point does, and reports an
uncaught exception the way the interpreter would (traceback on stderr, exit 1).

Protocol: one JSON object per line on stdin (``{"args": [...], "cwd": "...", "timeout": s,
"kill_after": s or null, "kill_when": [directory, name prefix] or null}``),
one JSON object per line on stdout (``{"returncode": n, "stdout": "...", "stderr": "..."}``).
"""

from __future__ import annotations

import importlib
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import IO, Any


def _child(args: list[str], cwd: str, timeout: float, out: int, err: int) -> None:
    """In the forked child: become ``wallspec ARGS`` run from ``cwd``; never returns."""
    code = 1
    try:
        devnull = os.open(os.devnull, os.O_RDONLY)
        os.dup2(devnull, 0)
        os.dup2(out, 1)
        os.dup2(err, 2)
        signal.alarm(max(1, int(timeout)))  # a hung child dies with SIGALRM
        os.chdir(cwd)
        sys.argv = ["wallspec", *args]
        from wallspec.cli import main

        main()
        code = 0
    except SystemExit as e:
        if e.code is None or isinstance(e.code, int):
            code = e.code or 0
        else:  # as the interpreter does for sys.exit("message")
            print(e.code, file=sys.stderr)
    except BaseException:
        traceback.print_exc()
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)


def _entries(directory: str, prefix: str) -> set[str]:
    return {entry.name for entry in os.scandir(directory) if entry.name.startswith(prefix)}


def _await_new_entry(pid: int, directory: str, prefix: str, before: set[str]) -> None:
    """Wait until an entry ``prefix*`` not in ``before`` appears in ``directory``, or the child exits."""
    while not _entries(directory, prefix) - before:
        if os.waitid(os.P_PID, pid, os.WEXITED | os.WNOHANG | os.WNOWAIT) is not None:
            return  # exited without creating one; left unreaped for the caller
        time.sleep(0.00002)


def _handle(request: dict[str, Any]) -> dict[str, Any]:
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        when = request.get("kill_when")
        before = _entries(*when) if when else set()  # e.g. leftovers of an earlier killed run
        sys.stdout.flush()
        pid = os.fork()
        if pid == 0:
            _child(request["args"], request["cwd"], request.get("timeout", 60), out.fileno(), err.fileno())
        if request.get("kill_after") is not None:
            if when:
                _await_new_entry(pid, when[0], when[1], before)
            time.sleep(request["kill_after"])
            os.kill(pid, signal.SIGKILL)  # a child that already exited is a zombie until reaped: no error
        _, status = os.waitpid(pid, 0)
        texts = []
        for f in (out, err):
            f.seek(0)
            texts.append(f.read().decode("utf-8", errors="replace"))
    return {"returncode": os.waitstatus_to_exitcode(status), "stdout": texts[0], "stderr": texts[1]}


# Imported once, before any fork (the point of the server): the CLI and what its commands
# import lazily.
PRELOAD = (
    "wallspec.cli",
    "wallspec.verify.checks",
    "wallspec.verify.verdict",
    "wallspec.codegen.generate",
    "wallspec.codegen.writer",
)


def serve() -> None:
    for module in PRELOAD:
        importlib.import_module(module)

    for line in sys.stdin:
        sys.stdout.write(json.dumps(_handle(json.loads(line))) + "\n")
        sys.stdout.flush()


class CliServer:
    """The client side: ``run`` mirrors ``tests.conftest.run_cli``."""

    def __init__(self) -> None:
        self._proc = subprocess.Popen(
            [sys.executable, str(Path(__file__).resolve())],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )

    def _pipes(self) -> tuple[IO[str], IO[str]]:
        assert self._proc.stdin is not None and self._proc.stdout is not None
        return self._proc.stdin, self._proc.stdout

    def run(
        self,
        *args: str,
        cwd: Path,
        timeout: float = 60,
        kill_after: float | None = None,
        kill_when: Path | None = None,
    ) -> subprocess.CompletedProcess[str]:
        """Run ``wallspec ARGS`` in ``cwd``. With ``kill_after``, SIGKILL it that many seconds
        after it starts or, with ``kill_when``, after a new entry whose name starts with
        ``kill_when.name`` appears beside it (the return code is then -9, unless it had
        finished)."""
        to_server, from_server = self._pipes()
        when = None if kill_when is None else [str(kill_when.parent), kill_when.name]
        request = {"args": list(args), "cwd": str(cwd), "timeout": timeout, "kill_after": kill_after, "kill_when": when}
        to_server.write(json.dumps(request) + "\n")
        to_server.flush()
        reply = json.loads(from_server.readline())
        return subprocess.CompletedProcess(
            ["wallspec", *args], reply["returncode"], stdout=reply["stdout"], stderr=reply["stderr"]
        )

    def close(self) -> None:
        to_server, _ = self._pipes()
        to_server.close()
        self._proc.wait(timeout=10)


if __name__ == "__main__":
    serve()
