"""``pushcli predict``: a trial's scripted finger path with a predictor running online, scored."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from pushcli.analysis.metrics import CONTACT_GAP, closest_gap, predict_metrics
from pushcli.config.types import TrialSpec
from pushcli.errors import InputError
from pushcli.log.writer import Keep
from pushcli.robot.base import RobotStack
from pushcli.runner.job import Job, run_job
from pushcli.runner.spread import trial_spread, variation_of
from pushcli.runner.stacks import stack_for
from pushcli.runner.trial import RunStats
from pushcli.summaries import Head, PredictSummary

#: How to give a trial a belief to draw a spread from.
HOW = "give the trial a belief: file that pushcli fit -o wrote from at least 2 pushes (--set belief=FIT.yaml)"


def gap_function(trial: TrialSpec) -> Callable[[np.ndarray], np.ndarray]:
    """``gap(points_O)``: how far finger centres (object frame) are outside the footprint, less the
    finger's radius (m); the contact test of :func:`~pushcli.analysis.metrics.push_metrics`."""
    shape, radius = trial.object.shape, trial.robot.finger.radius

    def gap(points: np.ndarray) -> np.ndarray:
        return np.asarray(shape.closest_boundary_point(points).distance) - radius

    return gap


def contact_warnings(gap: float | None) -> list[str]:
    """What a prediction run's closest finger-object gap (m, :func:`closest_gap`) warns of: nothing
    when the finger touched the object or the streams cannot tell."""
    if gap is None or gap <= CONTACT_GAP:
        return []
    return [
        f"the finger never touched the object (it passed {1000 * gap:.1f} mm from it at the closest): "
        "nothing was pushed, so the errors do not test the prediction"
    ]


def predict(
    trial: TrialSpec,
    out: Path | None,
    seed: int,
    keep: Keep = "full",
    stack: RobotStack | None = None,
    spread: int | None = None,
) -> PredictSummary:
    """Run the trial's ``finger_path`` with its predictor online; write the log; score the prediction.

    ``out`` None runs without a log; ``stack`` runs in place of the trial's own stack. ``spread``
    (a belief that holds a fit's variation) then draws that many final poses of the run's own
    push, open loop from its first camera pose through its fingertip stream, scored against the
    simulator's last true pose (:func:`pushcli.runner.spread.trial_spread`, as ``replay --open-loop
    --spread`` of the log draws them: the same draws from the same ``seed``); the run itself is
    the same to the last bit with or without it.

    A run whose finger never touched the object says so in its summary's ``warnings`` (a list of
    text, there only when it has one): its errors then do not test the prediction.

    Returns
    -------
    PredictSummary
        The summary (docs/summaries.md#predict; also written to ``/summary``), with ``metrics`` of the prediction
        and of the raw camera against the truth.

    Raises
    ------
    InputError
        When the trial has no ``finger_path``; with ``spread``, for fewer than 1 draw or a belief
        without a variation (before the run), or a run without a camera pose.
    SimulationError
        When the simulation diverges; the log is finished first.
    """
    if not trial.finger_path:
        raise InputError(f"{trial.name}: predict needs a finger_path (a list of {{to: [x, y], speed}})")
    if spread is not None:
        variation_of(trial.belief, spread, HOW)  # refused before anything runs
    kind = trial.predictor.type
    # The predictor on the finger path, the trial's program:, or a stack given (pushcli.run(stack=...)).
    robot = stack_for(trial, "predict") if stack is None else stack

    def result(stats: RunStats, head: Head) -> PredictSummary:
        recorded = stats.recorded()
        metrics = predict_metrics(recorded.truth, recorded.prediction, recorded.camera)
        warnings = contact_warnings(closest_gap(recorded.truth, recorded.finger, gap_function(trial)))
        drawn = None
        if spread is not None:
            if not len(recorded.camera):
                raise InputError(f"--spread {spread}: the run recorded no camera pose to predict from")
            # A generator of its own: the run's noise does not depend on whether it draws.
            rng = np.random.default_rng(seed)
            drawn = trial_spread(trial, recorded.fingertip, recorded.camera[0], recorded.truth, spread, rng, HOW)
        return PredictSummary(
            head=head,
            success=None,
            predictor=kind,
            metrics=metrics,
            stop_reason=stats.stop_reason,
            warnings=tuple(warnings),
            predicted_final=drawn,
        )

    opening = f"prediction: the {kind} predictor, belief {trial.belief.kind}"
    return run_job(trial, out, seed, Job("predict", robot, opening, result, {"predictor": kind}), keep)
