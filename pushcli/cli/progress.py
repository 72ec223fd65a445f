"""A sweep's progress on stderr: trials done of all, failures, rate and time left (rich).

On a terminal it is a live bar; elsewhere (a log file, CI) one plain line every twentieth of
the sweep, and the bar once at the end.
"""

from __future__ import annotations

import sys
import time
from typing import Any

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    ProgressColumn,
    Task,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.text import Text


class _Rate(ProgressColumn):
    """Trials per minute, over the last minutes."""

    def render(self, task: Task) -> Text:
        speed = task.speed
        return Text("- trials/min" if not speed else f"{60 * speed:.1f} trials/min", style="progress.data.speed")


class ProgressBar:
    """The :class:`~pushcli.sweep.run.Progress` of the command line."""

    def __init__(self) -> None:
        self._console = Console(stderr=True)
        self._bar = Progress(
            TextColumn("sweep"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[failed]} failed"),
            _Rate(),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=self._console,
            speed_estimate_period=300.0,
        )
        self._task: Any = None
        self._total = self._done = self._failed = 0
        self._started = time.perf_counter()
        self._running = False

    def start(self, total: int, done: int, failed: int) -> None:
        """Show the bar, with the trials already recorded (a resumed sweep)."""
        if done:
            print(f"resuming: {done} of {total} trials recorded already ({failed} failed)", file=sys.stderr)
        self._total, self._done, self._failed = total, done, failed
        self._started = time.perf_counter()
        self._task = self._bar.add_task("sweep", total=total, completed=done, failed=failed)
        self._bar.start()
        self._running = True

    def advance(self, ok: bool) -> None:
        """One more trial recorded."""
        self._done += 1
        self._failed += 0 if ok else 1
        self._bar.update(self._task, advance=1, failed=self._failed)
        step = max(1, self._total // 20)
        if not self._console.is_terminal and (self._done % step == 0 or self._done == self._total):
            elapsed = time.perf_counter() - self._started
            print(f"sweep {self._done}/{self._total}, {self._failed} failed, {elapsed:.0f} s", file=sys.stderr)

    def stop(self) -> None:
        """Leave the bar as it is."""
        if self._running:
            self._bar.stop()
            self._running = False
