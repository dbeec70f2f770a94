"""The one progress bar the long commands (sim, campaign, review) show on stderr."""

from __future__ import annotations

import io
import sys

import pytest
from rich.progress import TextColumn

from wallspec import console


class Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize("terminal", [False, True])
@pytest.mark.parametrize("quiet", [False, True])
def test_json_hides_the_bar_only_when_stderr_is_no_terminal(
    quiet: bool, terminal: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(sys, "stderr", Tty() if terminal else io.StringIO())
    bar = console.progress_bar("campaign", "{task.completed}/{task.total} runs", quiet=quiet)
    assert bar.disable == (quiet and not terminal)
    assert bar.console is console.err


def test_the_bar_shows_its_label_count_and_time() -> None:
    bar = console.progress_bar("review", "{task.completed}/{task.total} worlds x 2 specs", quiet=False)
    task = bar.add_task("review", total=15)
    bar.update(task, completed=4)
    rendered = " ".join(str(column.render(bar.tasks[0])) for column in bar.columns if isinstance(column, TextColumn))
    assert rendered == "review 4/15 worlds x 2 specs"
