"""What every command shares: the SPEC argument, loading a spec or refusing it in one line,
the JSON envelope, writing an output tree, and checks run as a user's interrupt allows."""

from __future__ import annotations

import functools
import json
import math
import os
import stat
import sys
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, NoReturn, ParamSpec, TypeVar

import typer
from typer._click.globals import get_current_context  # typer's own click

from wallspec import __version__
from wallspec.console import problem
from wallspec.spec import DEFAULT_SPEC, Spec, SpecError, load
from wallspec.spec.errors import Problem, Refusal
from wallspec.spec.model import Direction

if TYPE_CHECKING:
    from wallspec.verify.checks import CheckResult

# IMPLEMENTATIONS (the generated code: what replay and ros run) and, for sim and campaign, the
# built-in wall follower (sim.follower, not generated), as choices typer lists and checks
TargetImpl = Literal["reference", "python", "c", "rust"]
Impl = Literal[TargetImpl, "follower"]
SpecArg = Annotated[Path, typer.Argument(help="the spec file", show_default=True, metavar="SPEC")]
JsonOpt = Annotated[bool, typer.Option("--json", help="machine-readable output on stdout")]
DEFAULT_SPEC_PATH = Path(DEFAULT_SPEC)
MAX_PROBLEMS = 20  # printed; the rest are counted


def json_mode() -> bool:
    """Whether the running command was given --json (its errors then go to stdout as JSON)."""
    ctx = get_current_context(silent=True)
    return bool(ctx is not None and ctx.params.get("as_json"))


def error_json(file: str | None, line: int | None, col: int | None, message: str, fix: str) -> dict[str, Any]:
    return {"file": file, "line": line, "col": col, "message": message, "fix": fix}


def refuse_problems(problems: Sequence[Problem | tuple[dict[str, Any], str]], omitted: int = 0) -> NoReturn:
    """Bad input: one line per problem on stderr (and the JSON error on stdout with --json); exit 2.
    ``omitted``: problems past the loader's cap, counted but not collected."""
    shown = list(problems[:MAX_PROBLEMS])
    errors = []
    for p in shown:
        if isinstance(p, Problem):
            loc = p.location
            errors.append(error_json(loc.file, loc.line, loc.col, p.what, p.fix))
            problem(str(p))
        else:
            errors.append(p[0])
            problem(p[1])
    more = len(problems) - len(shown) + omitted
    if more > 0:
        first = errors[0]["file"] or "input"
        problem(f"{first}: {more} more problems not shown — fix the ones above first")
    if json_mode():
        emit({"error": errors[0], "errors": errors})
    raise typer.Exit(2)


def render(refusal: Refusal) -> NoReturn:
    """The one way a refusal reaches the user: ``[where: ]what — fix`` on stderr, with --json also
    the envelope's ``error`` (``file``, ``line``, ``col``, ``message``, ``fix``) on stdout; exit 2."""
    error = error_json(refusal.file, refusal.line, refusal.col, refusal.what, refusal.fix)
    refuse_problems([(error, str(refusal))])


def refuse(
    what: str, fix: str, *, file: str | None = None, line: int | None = None, col: int | None = None
) -> NoReturn:
    """A command's own refusal of bad input: ``[file:line:col: ]what — fix``, exit 2."""
    render(Refusal(what, fix, file=file, line=line, col=col))


P = ParamSpec("P")
R = TypeVar("R")


def rendering_refusals(command: Callable[P, R]) -> Callable[P, R]:
    """``command`` with every Refusal a layer below it raises rendered (``render``), so the
    command itself lets them propagate; wallspec.cli registers each command this way. A spec
    that a layer loads itself (a worker's job) is refused as load_or_exit refuses it."""

    @functools.wraps(command)
    def run(*args: P.args, **kwargs: P.kwargs) -> R:
        try:
            return command(*args, **kwargs)
        except Refusal as e:
            render(e)
        except SpecError as e:
            refuse_problems(e.problems, e.omitted)

    return run


@contextmanager
def building(impl: str | None = None) -> Iterator[None]:
    """A block that builds generated targets: a BuildError from it says which target, as
    ``IMPL: cannot build the generated target: ...`` (``cannot build a generated target`` when
    the block builds several)."""
    from wallspec.codegen.build import BuildError

    try:
        yield
    except BuildError as e:
        target = f"{impl}: cannot build the generated target" if impl else "cannot build a generated target"
        raise e.within(target) from e


def readable_file_or_exit(path: Path, what: str = "a spec YAML file") -> None:
    """Refuse, at 1:1 as the loader would, a path that is not a regular file: a FIFO would
    block the read, a device never end, a symlink loop raise."""
    try:
        mode = os.stat(path).st_mode
    except OSError as e:
        refuse(f"cannot read the file ({e.strerror})", "check the path and its permissions", file=str(path), line=1,
               col=1)
    if not stat.S_ISREG(mode):
        refuse("not a regular file", f"give the path of {what}", file=str(path), line=1, col=1)


def load_or_exit(path: Path) -> Spec:
    """Load a spec; on failure print one line per problem and exit 2."""
    readable_file_or_exit(path)
    try:
        return load(path)
    except SpecError as e:
        refuse_problems(e.problems, e.omitted)


def run_checks(
    spec: Spec, only: set[str] | None = None, edited: frozenset[tuple[int, int, Direction]] = frozenset()
) -> list[CheckResult]:
    """The z3 checks, with z3's own Ctrl-C handling off: an interrupt is the user's, not a verdict.
    ``edited`` cells come first in the checks' messages."""
    import z3

    from wallspec.verify.checks import run_checks as run

    z3.set_param("ctrl_c", False)
    return run(spec, only, edited)


def check_problems(spec: Spec, results: Sequence[CheckResult]) -> list[tuple[dict[str, Any], str]]:
    """Failed checks as (JSON error, one line) pairs, at the first spec location involved."""
    from wallspec.verify.checks import fix_of

    found = []
    for r in results:
        if r.passed or r.skipped:
            continue
        file, line, col = _location(r.location[0]) if r.location else (spec.path, None, None)
        message = f"{r.name} {r.status}: {r.message}"
        where = f"{r.location[0]}: " if r.location else f"{spec.path}: "
        fix = fix_of(r.name)
        found.append((error_json(file, line, col, message, fix), f"{where}{message} — {fix}"))
    return found


def _location(text: str) -> tuple[str, int | None, int | None]:
    file, _, rest = text.rpartition(":")
    head, _, line = file.rpartition(":")
    if head and line.isdigit() and rest.isdigit():
        return head, int(line), int(rest)
    return text, None, None


def wellformed_or_exit(specs: Sequence[Spec]) -> None:
    """Refuse (exit 2) a spec whose tables are not well-formed."""
    from wallspec.verify.checks import WELL_FORMEDNESS

    broken = [p for spec in specs for p in check_problems(spec, run_checks(spec, set(WELL_FORMEDNESS)))]
    if broken:
        refuse_problems(broken)


def measured(value: Any, key: str = "") -> Any:
    """Floats rounded to the precision they are measured with: seconds to the millisecond,
    metres to the millimetre, speed-ups to 0.1, ratios and everything else to 4 decimals;
    non-finite is null."""
    if isinstance(value, dict):
        return {k: measured(v, k) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [measured(v, key) for v in value]
    if isinstance(value, float):
        if not math.isfinite(value):
            return None
        if key.endswith("_factor"):
            return round(value, 1)
        return round(value, 3 if key.endswith(("_s", "_m", "seconds")) else 4)
    return value


def envelope(spec: Spec, **data: Any) -> dict[str, Any]:
    """Every --json output: ``{"wallspec", "spec", "spec_sha256", ...}``."""
    return {"wallspec": __version__, "spec": spec.path, "spec_sha256": spec.sha256, **data}


def emit(data: dict[str, Any]) -> None:
    payload = data if "wallspec" in data else {"wallspec": __version__, **data}
    sys.stdout.write(json.dumps(measured(payload), indent=2, ensure_ascii=False, allow_nan=False) + "\n")
    sys.stdout.flush()


def out_dir_or_exit(out_dir: Path, *, swapped: bool = True, option: str = "--out") -> None:
    """Refuse, before any work, an ``--out`` (or ``option``) the command could not write: one
    line, exit 2. ``swapped``: the command stages the whole tree beside the directory and swaps
    it in (write_tree), so the folder holding it must be writable; else it writes into the
    directory itself, which must then be writable when it exists."""
    from wallspec.codegen.writer import Refused, check_replaceable

    where = f"{option} {out_dir}"
    try:
        target = check_replaceable(out_dir) if swapped else out_dir.absolute()
        if target.exists() and not target.is_dir():
            refuse("exists and is not a directory", "choose a directory", file=where)
        folder = target if not swapped and target.is_dir() else target.parent
        while not folder.exists() and not folder.is_symlink():
            folder = folder.parent
        if not folder.is_dir():
            refuse(f"{folder} is not a directory", "choose a path whose folders are directories", file=where)
        if os.statvfs(folder).f_flag & os.ST_RDONLY:
            refuse(f"cannot write into {folder}: a read-only file system", "choose a directory on a writable one",
                   file=where)
        if not os.access(folder, os.W_OK | os.X_OK):
            refuse(f"cannot write into {folder}", "choose a directory you can write to", file=where)
        try:  # what access() cannot tell: root in /sys, a full disk, a file system that refuses
            tempfile.TemporaryDirectory(dir=folder, prefix=".wallspec-probe-").cleanup()
        except OSError as e:
            refuse(f"cannot write into {folder} ({e.strerror})", "choose a directory you can write to", file=where)
    except Refused as e:
        refuse(e.what, e.fix, file=where)
    except OSError as e:  # e.g. a name too long for the file system
        refuse(f"cannot use this path ({e.strerror})", "choose a shorter or plainer directory path", file=where)


@contextmanager
def writes_or_exit(out_dir: Path) -> Iterator[None]:
    """Writing an output tree: a refused or failed write is one line and exit 2."""
    from wallspec.codegen.writer import Refused

    try:
        yield
    except Refused as e:
        refuse(e.what, f"{e.fix}; nothing was written", file=f"--out {out_dir}")
    except OSError as e:
        refuse(f"cannot write ({e.strerror})", "check the directory and its permissions; nothing was written",
               file=f"--out {out_dir}")
