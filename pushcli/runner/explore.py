"""``pushcli explore``: the exploration program in the simulator, its estimates, and their file."""

from __future__ import annotations

import math
from pathlib import Path

from pushcli.config.types import TrialSpec
from pushcli.errors import LogWriteError
from pushcli.log.writer import Keep
from pushcli.model.params import Estimate
from pushcli.paths import portable
from pushcli.robot.estimators import SYSTEMATIC, combine
from pushcli.robot.programs.explore_record import PARAMETERS, ExploreRecord
from pushcli.runner.job import Job, run_job
from pushcli.runner.stacks import explorer_for
from pushcli.runner.trial import RunStats
from pushcli.summaries import ExploreSummary, FailedAction, Head


def estimates_of(record: ExploreRecord) -> dict[str, Estimate]:
    """Each parameter over the repetitions that measured it: robust mean, its standard error, count,
    spread (:func:`~pushcli.robot.estimators.combine`)."""
    found: dict[str, list[Estimate]] = {name: [] for name in PARAMETERS}
    for repetition in record.repetitions:
        for name, estimate in repetition.estimates().items():
            found[name].append(estimate)
    return {name: combine(found[name], systematic=SYSTEMATIC[name]) for name in PARAMETERS if found[name]}


def truth_of(trial: TrialSpec) -> dict[str, float]:
    """The simulated object's true parameters (for evaluation only: the robot never sees them)."""
    obj = trial.object
    return {
        "mass": obj.mass,
        "table_static": obj.table.static,
        "table_kinetic": obj.table.kinetic,
        "finger_static": obj.finger.static,
        "finger_kinetic": obj.finger.kinetic,
    }


def default_estimates_path(log: Path) -> Path:
    """``<log without .mcap>.estimates.yaml``, next to the log."""
    name = log.name[: -len(".mcap")] if log.name.endswith(".mcap") else log.name
    return log.with_name(f"{name}.estimates.yaml")


def explore(
    trial: TrialSpec, out: Path | None, seed: int, estimates_out: Path | None = None, keep: Keep = "full"
) -> ExploreSummary:
    """Run exploration on the trial's object, write the log and (if every action worked) the estimates.

    Returns
    -------
    ExploreSummary
        The summary (docs/summaries.md#explore; also written to ``/summary``): ``estimates`` (only the
        parameters that were measured), ``truth``, ``success`` (every action gave its
        measurement), and on failure ``failure`` (which action, which repetition, why).

    Raises
    ------
    SimulationError
        When the simulation diverges; the log is finished first.
    """
    robot = explorer_for(trial)
    # The estimates file: where asked, else beside the log; a run without a log and not asked writes none.
    path = estimates_out or (default_estimates_path(out) if out is not None else None)

    def result(stats: RunStats, head: Head) -> ExploreSummary:
        record = robot.record
        found = estimates_of(record)
        failure = None
        if record.failure is None and not robot.done:
            failure_text = f"the time limit ({trial.time_limit:g} s) ended exploration"
            failure = FailedAction("time", len(record.repetitions), failure_text)
        elif record.failure is not None:
            failure = FailedAction(record.failure.action, record.failure.repetition, record.failure.reason)
        moved = [r.moved for r in record.repetitions if not math.isnan(r.moved)]
        warnings = list(record.warnings)
        if trial.task != "explore":
            warnings.insert(
                0,
                f"the trial's task is {trial.task}: explored its object and robot from its start pose "
                f"({trial.repetitions} repetitions); its {trial.task} settings are unused",
            )
        success = failure is None and len(found) == len(PARAMETERS)
        return ExploreSummary(
            head=head,
            success=success,
            estimates=found,
            truth=truth_of(trial),
            repetitions=len(record.repetitions),
            retried=tuple(FailedAction(f.action, f.repetition, f.reason) for f in record.retried),
            warnings=tuple(warnings),
            force_noise_n=record.noise,
            object_moved_max_m=max(moved) if moved else None,
            stop_reason=stats.stop_reason,
            failure=failure,
            estimates_file=portable(path) if success and path is not None else None,
        )

    opening = f"exploration: {trial.repetitions} repetitions of touch, push, speed-up, finger slide"
    summary = run_job(trial, out, seed, Job("explore", robot, opening, result), keep)
    if summary.success and path is not None:  # once the log it names is finished
        found = estimates_of(robot.record)
        logged = {"log": portable(out)} if out is not None else {}
        source: dict[str, str | int | float] = {"trial": trial.name, **logged, "seed": seed}
        from pushcli.config import estimates_text  # the loader (pydantic, yaml): only when writing

        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(estimates_text(trial.object, found, source))
        except OSError as exc:
            raise LogWriteError(f"cannot write the estimates file {path}: {exc.strerror or exc}") from None
    return summary
