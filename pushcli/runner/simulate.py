"""``pushcli simulate``: a trial's scripted finger path in the simulator, recorded."""

from __future__ import annotations

import datetime
from pathlib import Path

from pushcli.analysis.metrics import simulate_metrics
from pushcli.config.types import TrialSpec
from pushcli.errors import InputError
from pushcli.model.arm import fingertip
from pushcli.runner.job import Job, run_job
from pushcli.runner.stacks import scripted_for
from pushcli.runner.trial import RunStats
from pushcli.summaries import Head, SimulateSummary


def default_log_path(trial: TrialSpec, folder: Path = Path("logs")) -> Path:
    """``logs/<trial>-<timestamp>.mcap`` (docs/commands.md#runs-in-the-simulator)."""
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S-%f")
    return folder / f"{trial.name}-{stamp}.mcap"


def simulate(trial: TrialSpec, out: Path | None, seed: int) -> SimulateSummary:
    """Run the trial's ``finger_path`` with no robot-side stack and write the log.

    Returns
    -------
    SimulateSummary
        The summary (docs/summaries.md#simulate; also written to ``/summary``).

    Raises
    ------
    InputError
        When the trial has no ``finger_path``.
    SimulationError
        When the simulation diverges; the log is finished first, with the error as an event.
    """
    if not trial.finger_path:
        raise InputError(f"{trial.name}: simulate needs a finger_path (a list of {{to: [x, y], speed}})")
    arm = trial.robot.arm.geometry
    home = fingertip(arm, trial.robot.arm.home)
    robot = scripted_for(trial)

    def result(stats: RunStats, head: Head) -> SimulateSummary:
        recorded = stats.recorded()
        metrics = simulate_metrics(recorded.truth[:, 1:], recorded.force[:, 1:])
        return SimulateSummary(head=head, success=None, metrics=metrics, stop_reason=stats.stop_reason)

    opening = f"finger path from the home fingertip ({home[0]:.3f}, {home[1]:.3f}) m"
    return run_job(trial, out, seed, Job("simulate", robot, opening, result))
