"""``pushcli push``: approach, push the object to the trial's goal (and recover), score the outcome."""

from __future__ import annotations

import math
from pathlib import Path

from pushcli.analysis.metrics import PushMetrics, push_metrics
from pushcli.config.types import TrialSpec
from pushcli.errors import InputError
from pushcli.log.writer import Keep
from pushcli.robot.base import RobotStack
from pushcli.robot.programs.push import Pusher, PushRecord
from pushcli.runner.job import Job, run_job
from pushcli.runner.predict import gap_function
from pushcli.runner.stacks import stack_for
from pushcli.runner.trial import RunStats
from pushcli.summaries import Head, PushSummary

#: The trial counts as a success when the object ends this close to the goal (m, rad): Control issue.
SUCCESS = (0.01, math.radians(5.0))


def push_success(metrics: PushMetrics) -> bool:
    """Whether a push's metrics (:func:`~pushcli.analysis.metrics.push_metrics`) are within ``SUCCESS``."""
    position, angle = metrics.final_position_error_m, metrics.final_angle_error_rad
    return bool(position is not None and angle is not None and position <= SUCCESS[0] and angle <= SUCCESS[1])


def push(
    trial: TrialSpec, out: Path | None, seed: int, keep: Keep = "full", stack: RobotStack | None = None
) -> PushSummary:
    """Approach and push the trial's object to its goal; write the log; score the outcome.

    ``out`` None runs without a log; ``stack`` runs in place of the trial's own stack.

    Returns
    -------
    PushSummary
        The summary (docs/summaries.md#push; also written to ``/summary``): push ``metrics``, ``success``
        (the object ends within 1 cm and 5 deg of the goal, by the truth), ``stop_reason`` (how the
        program ended), ``approaches`` and ``pushes`` (how each push ended).

    Raises
    ------
    InputError
        When the trial has no goal (nothing is run; the config checks that a goal lies on the table
        and that the arm can reach around the object there).
    SimulationError
        When the simulation diverges; the log is finished first.
    """
    if trial.goal is None:  # a push trial has one (the config checks); a trial of another task may not
        where = f"{trial.source}: goal" if trial.source is not None else "goal"
        raise InputError(f"{where}: a push trial needs a goal pose [x, y, theta]")
    goal = trial.goal
    # The pushing program, the trial's program:, or a stack given (pushcli.run(stack=...)).
    pusher = stack_for(trial, "push") if stack is None else stack

    def result(stats: RunStats, head: Head) -> PushSummary:
        recorded = stats.recorded()
        metrics = push_metrics(recorded.truth, recorded.finger, recorded.phases, goal, gap_function(trial))
        record = pusher.record if isinstance(pusher, Pusher) else PushRecord()  # a program: its own
        return PushSummary(
            head=head,
            success=push_success(metrics),
            metrics=metrics,
            stop_reason=record.outcome or stats.stop_reason,
            approaches=record.approaches,
            pushes=tuple(record.pushes),
        )

    opening = (
        f"push: goal ({goal[0]:.3f}, {goal[1]:.3f}) m, {math.degrees(goal[2]):.1f} deg; belief {trial.belief.kind}"
    )
    return run_job(trial, out, seed, Job("push", pusher, opening, result), keep)
