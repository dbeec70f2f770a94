"""The ``wallspec`` command. Exit codes: 0 ok, 1 a property or lap failed, 2 bad input,
130 interrupted. Each command lives in its own module under ``wallspec.commands``."""

from __future__ import annotations

import ctypes
import sys
from collections.abc import Callable
from typing import Annotated, Any

import typer
from typer._click.exceptions import ClickException, UsageError  # typer's own click

from wallspec import __version__
from wallspec.commands import campaign, check, diff, generate, replay, report, review, ros, sim, table, tune, world
from wallspec.commands.common import emit, error_json, rendering_refusals
from wallspec.console import problem

# Adding a command is one line here: its name and the function typer turns into it.
COMMANDS: dict[str, Callable[..., Any]] = {
    "check": check.check,
    "table": table.table,
    "generate": generate.generate,
    "diff": diff.diff,
    "sim": sim.sim,
    "campaign": campaign.campaign,
    "report": report.report,
    "replay": replay.replay,
    "review": review.review,
    "tune": tune.tune,
    "ros": ros.ros,
    "world": world.world,
}

app = typer.Typer(
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    help="Keep a wall-following rule base in one checked YAML spec; prove it, "
    "generate C, Python and Rust from it, and simulate it.",
)
for name, command in COMMANDS.items():
    app.command(name)(rendering_refusals(command))  # a Refusal from any layer: one line, exit 2


def _version(value: bool) -> None:
    if value:
        sys.stdout.write(f"wallspec {__version__}\n")
        raise typer.Exit(0)


@app.callback(invoke_without_command=True)
def _root(
    ctx: typer.Context,
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="print the version and exit")
    ] = False,
) -> None:
    if ctx.invoked_subcommand is None:  # no arguments: the help, and success
        sys.stdout.write(ctx.get_help() + "\n")
        raise typer.Exit(0)


def _interrupted(exc: BaseException | None) -> bool:
    """Whether ``exc`` is, or was raised while handling, a user's Ctrl-C (ctypes wraps it)."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt | typer.Abort):
            return True
        if isinstance(exc, ctypes.ArgumentError) and "KeyboardInterrupt" in str(exc):  # raised in a conversion
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def _usage_error(e: UsageError, args: list[str]) -> int:
    command = e.ctx.command_path if e.ctx is not None else "wallspec"
    what = " ".join(e.format_message().replace("Value error, ", "").split())
    fix = f"see `{command} --help`"
    problem(f"{command}: {what} — {fix}")
    if "--json" in args:
        emit({"error": error_json(None, None, None, what, fix)})
    return 2


def _aliased(args: list[str]) -> list[str]:
    """`wallspec sim --campaign N ...` is `wallspec campaign ...`, the room count given as --campaign."""
    flag = campaign.ALIAS
    if args[:1] == ["sim"] and any(a == flag or a.startswith(f"{flag}=") for a in args):
        return ["campaign", *args[1:]]
    return args


def main() -> None:
    args = _aliased(sys.argv[1:])
    command = typer.main.get_command(app)
    ros_args: list[str] = []  # `wallspec ros ... --ros-args ...`, as a launch file runs it: rclpy's
    if args[:1] == ["ros"] and "--ros-args" in args:
        args, ros_args = args[: args.index("--ros-args")], args[args.index("--ros-args") :]
    try:
        code = command.main(args=args, prog_name="wallspec", standalone_mode=False, obj=ros_args)
    except UsageError as e:
        code = _usage_error(e, args)
    except ClickException as e:
        problem(f"wallspec: {' '.join(e.format_message().split())} — see `wallspec --help`")
        code = 2
    except BaseException as e:
        if not _interrupted(e):
            raise
        code = 130
    if code == 130:  # typer turns a KeyboardInterrupt into exit 130; no command exits so itself
        again = "run it again with --resume to go on" if args[:1] == ["tune"] else "run the command again to finish"
        problem(f"wallspec: interrupted — earlier output is unchanged; {again}")
        # Objects a Ctrl-C cut off half-built (z3's, in a check) fail in their finalizers at exit;
        # that noise would follow the one line above.
        sys.unraisablehook = lambda _unraisable: None
    sys.exit(code if isinstance(code, int) else 0)
