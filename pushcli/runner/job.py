"""One command's run of a trial, the same for every command that runs one: the log opened (if any), the
source of the robot's streams (the simulator, or a recorded run played back) run with the job's
robot stack and its record (:mod:`pushcli.runner.record`), the summary made and written.

Each command says what differs in a :class:`Job`: its robot stack, its first event, the keys of
its summary (docs/summaries.md#keys-of-every-run). The commands' own modules (``simulate``, ``predict``, ``push``,
``explore``, ``replay``) build their job and call :func:`run_job`. ("Task" is only ever a trial's
``task:``, explore, predict or push.)
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, Protocol, TypeVar

from pushcli.config.types import TrialSpec
from pushcli.log.writer import Keep, LogWriter
from pushcli.paths import portable
from pushcli.robot.base import RobotStack
from pushcli.runner.record import Recorder
from pushcli.runner.trial import RunStats, TrialLoop
from pushcli.streams import NS
from pushcli.summaries import Head, RunSummary

S = TypeVar("S", bound=RunSummary)


class Source(Protocol):
    """What a job runs in, the source of the robot's streams: :class:`~pushcli.runner.trial.TrialLoop`
    (the simulator) or :class:`~pushcli.runner.playback.Playback` (a recording)."""

    def event(self, t: int, message: str) -> None:
        """Record a message about the run."""

    def run_recorded(self, summary: dict[str, Any]) -> RunStats:
        """Run to the end; if the run ends early, record ``summary`` with the error first."""
        ...


@dataclass
class Job(Generic[S]):
    """What one command runs.

    Parameters
    ----------
    command : str
        The command's name (the log's metadata and the summary's ``command``).
    robot : RobotStack
        The robot side of the run.
    opening : str or None
        The run's first event (none for a playback: the recorded run's events are its own).
    result : callable
        ``result(stats, head) -> summary``: the command's typed summary (:mod:`pushcli.summaries`)
        with ``head``, from what the run recorded.
    header : dict
        The command's own keys right after ``command``, ``trial``, ``seed`` and ``log``, as the
        summary of a run that stops early records them.
    """

    command: str
    robot: RobotStack
    opening: str | None
    result: Callable[[RunStats, Head], S]
    header: dict[str, Any] = field(default_factory=dict)


def run_job(
    trial: TrialSpec,
    out: Path | None,
    seed: int,
    job: Job[S],
    keep: Keep = "full",
    source: Callable[[RobotStack, Recorder], Source] | None = None,
) -> S:
    """Run ``job`` on ``trial``: the log at ``out`` (keeping what ``keep`` says; with ``out`` None,
    no log: the record is kept in memory only and the summary's ``log`` is None), in the simulator
    with the sensors' noise from ``seed`` unless ``source(robot, record)`` makes another source;
    return the summary (also the log's ``/summary``). With or without a log the run is the same
    to the last bit.

    Raises
    ------
    SimulationError
        When the simulation diverges; the log is finished first, with the error as an event and
        the summary so far.
    """
    log_path = portable(out) if out is not None else None
    # What the summary holds before the run: a run that stops early records it with its error.
    summary: dict[str, Any] = {"command": job.command, "trial": trial.name, "seed": seed, "log": log_path}
    summary.update(job.header)
    writer = LogWriter(out, job.command, seed, trial.resolved_yaml, keep=keep) if out is not None else None
    with writer if writer is not None else contextlib.nullcontext():
        record = Recorder(writer)
        loop = TrialLoop(trial, job.robot, record, seed) if source is None else source(job.robot, record)
        if job.opening is not None:
            loop.event(0, job.opening)
        stats = loop.run_recorded(summary)
        t = stats.end
        result = job.result(stats, Head(job.command, trial.name, seed, log_path, t / NS, stats.wall_time))
        record.summary(t, result.to_json())
    return result
