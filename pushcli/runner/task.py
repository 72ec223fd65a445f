"""One run of a task in the simulator, the same for every command that runs one: the log opened,
the trial loop run with the task's robot stack, the summary made and written.

Each command says what differs in a :class:`Task`: its robot stack, its first event, the keys of
its summary (DESIGN §6). The commands' own modules (``simulate``, ``predict``, ``push``,
``explore``) build their task and call :func:`run_task`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pushcli.config.types import TrialSpec
from pushcli.log.writer import Keep, LogWriter
from pushcli.robot.base import RobotStack
from pushcli.runner.trial import RunStats, TrialLoop
from pushcli.streams import NS


@dataclass
class Task:
    """What one command runs.

    Parameters
    ----------
    command : str
        The command's name (the log's metadata and the summary's ``command``).
    robot : RobotStack
        The robot side of the run.
    opening : str
        The run's first event.
    result : callable
        ``result(stats) -> dict``: the summary's keys after its times (``success``, ``metrics``,
        ``stop_reason`` and the command's own), from what the run recorded.
    header : dict
        The command's own keys right after ``command``, ``trial``, ``seed`` and ``log``.
    """

    command: str
    robot: RobotStack
    opening: str
    result: Callable[[RunStats], dict[str, Any]]
    header: dict[str, Any] = field(default_factory=dict)


def run_task(trial: TrialSpec, out: Path, seed: int, task: Task, keep: Keep = "full") -> dict[str, Any]:
    """Run ``task`` on ``trial``: the log at ``out`` (keeping what ``keep`` says), the sensors' noise
    from ``seed``; return the summary (also the log's ``/summary``).

    Raises
    ------
    SimulationError
        When the simulation diverges; the log is finished first, with the error as an event and
        the summary so far.
    """
    summary: dict[str, Any] = {"command": task.command, "trial": trial.name, "seed": seed, "log": str(out)}
    summary.update(task.header)
    with LogWriter(out, task.command, seed, trial.resolved_yaml, keep=keep) as log:
        loop = TrialLoop(trial, task.robot, log, seed)
        loop.event(0, task.opening)
        stats = loop.run_recorded(summary)
        t = loop.clock.ns(stats.steps)
        summary.update(sim_time_s=t / NS, wall_time_s=stats.wall_time)
        summary.update(task.result(stats))
        log.write("/summary", t, summary)
    return summary
