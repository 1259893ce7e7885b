"""Progress and ctrl+c for long commands (`record`, and `sweep` after it).

    with LongRun(frames, "recording") as run:
        for ...:
            ...
            run.advance()
    if run.interrupted:
        ...say what was kept...

The bar is Rich's, on stderr, and only appears once the work has taken longer
than `delay` seconds (a short command stays quiet) and only when stderr is a
terminal (a log file or a pipe gets no control codes). ctrl+c inside the
`with` block ends it cleanly: the bar goes, `interrupted` is set, and the
caller says what it kept.
"""

from __future__ import annotations

import sys
import time

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

__all__ = ["LongRun", "INTERRUPTED_STATUS"]

INTERRUPTED_STATUS = 130  # what a shell reports for a command ended by ctrl+c


class LongRun:
    """Counts `done` out of `total`; shows a bar when the work turns out long."""

    def __init__(self, total: int, description: str, *, delay: float = 1.0,
                 console: Console | None = None) -> None:
        self.total = total
        self.description = description
        self.delay = delay
        # The real stderr, bound now: Textual swaps sys.stderr while an app runs.
        self.console = console if console is not None else Console(file=sys.stderr)
        self._shows = self.console.is_terminal
        self.done = 0
        self.interrupted = False
        self._started = 0.0
        self._progress: Progress | None = None
        self._task = None

    def __enter__(self) -> LongRun:
        self._started = time.monotonic()
        return self

    def advance(self, count: int = 1) -> None:
        self.done += count
        if self._progress is None:
            if not self._shows or time.monotonic() - self._started < self.delay:
                return
            self._start_bar()
        self._progress.update(self._task, completed=self.done)

    def _start_bar(self) -> None:
        self._progress = Progress(
            TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
            TimeRemainingColumn(), TextColumn("ctrl+c stops"),
            console=self.console, transient=True,
        )
        self._task = self._progress.add_task(self.description, total=self.total, completed=self.done)
        self._progress.start()

    def __exit__(self, kind, error, traceback) -> bool:
        if self._progress is not None:
            self._progress.stop()
        if kind is KeyboardInterrupt:
            self.interrupted = True
            return True
        return False
