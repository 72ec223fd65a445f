"""``pushcli predict``: a trial's scripted finger path with a predictor running online, scored."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pushcli.analysis.metrics import predict_metrics
from pushcli.config.types import TrialSpec
from pushcli.errors import InputError
from pushcli.log.writer import Keep, LogWriter
from pushcli.robot.predict.fused import FusedPredictor
from pushcli.robot.predict.paper import PaperPredictor
from pushcli.robot.tasks.script import ScriptedPath
from pushcli.runner.trial import TrialLoop
from pushcli.streams import NS, FingerCommand, Fingertip, JointState, Pose2D


class Predicting:
    """A robot stack that follows a scripted path and runs a predictor on the same messages.

    The predictor's pose goes to ``/predict/object`` at every fingertip sample (once a camera pose
    has arrived); changes of what it believes the finger does go to ``/events``.
    """

    def __init__(self, path: ScriptedPath, predictor: PaperPredictor | FusedPredictor, log: LogWriter) -> None:
        self._path, self.predictor, self._log = path, predictor, log
        self.predictions: list[tuple[float, float, float, float]] = []  # t s, x, y, theta
        self.beliefs: list[tuple[float, bool, bool]] = []  # t s, the finger pushes, it slips
        self._events: list[tuple[int, str]] = []
        self._state = (False, False)

    @property
    def done(self) -> bool:
        """The scripted path is done."""
        return self._path.done

    def on_joints(self, msg: JointState) -> None:
        """To the path (its own kinematics)."""
        self._path.on_joints(msg)

    def on_camera(self, msg: Pose2D) -> None:
        """To the predictor."""
        self.predictor.on_camera(msg)

    def on_fingertip(self, msg: Fingertip) -> None:
        """To the predictor; record its pose."""
        self.predictor.on_fingertip(msg)
        estimate = record_prediction(self._log, msg.t, self.predictor)
        if estimate is not None:
            self.predictions.append((msg.t / NS, *estimate))
        state = (self.predictor.pushing, self.predictor.slipping)
        self.beliefs.append((msg.t / NS, *state))
        if state != self._state:
            pushing, slipping = state
            text = "pushes" if pushing else "does not push"
            if pushing:
                text += ", slipping" if slipping else ", sticking"
            self._events.append((msg.t, f"prediction: the finger {text}"))
            self._state = state

    def command(self, t: int) -> FingerCommand:
        """The scripted path's command."""
        return self._path.command(t)

    def pop_events(self) -> list[tuple[int, str]]:
        """The predictor's belief changes since the last call."""
        events, self._events = self._events, []
        return events


def record_prediction(
    log: LogWriter, t: int, predictor: PaperPredictor | FusedPredictor
) -> tuple[float, float, float] | None:
    """Write the predictor's pose to ``/predict/object`` (and a fused filter's covariance to
    ``/predict/covariance``) at time ``t`` (ns); return the pose, None before the first camera pose."""
    estimate = predictor.estimate
    if estimate is not None:
        log.write_pose("/predict/object", t, *estimate)
        if isinstance(predictor, FusedPredictor):
            log.write_covariance(t, predictor.pose_covariance.ravel().tolist())
    return estimate


def predictor_for(trial: TrialSpec) -> PaperPredictor | FusedPredictor:
    """The trial's predictor, with its belief about the object (and the camera's specification)."""
    model, radius = trial.belief.model(trial.object), trial.belief.finger_radius(trial.robot.finger.radius)
    contact = trial.predictor.contact
    if trial.predictor.type == "fused":
        camera = trial.robot.sensors.camera
        return FusedPredictor(model, radius, (camera.position_noise, camera.angle_noise), contact)
    return PaperPredictor(model, radius, contact)


def predict(trial: TrialSpec, out: Path, seed: int, keep: Keep = "full") -> dict[str, Any]:
    """Run the trial's ``finger_path`` with its predictor online; write the log; score the prediction.

    Returns
    -------
    dict
        The summary of DESIGN §6 (also written to ``/summary``), with ``metrics`` of the prediction
        and of the raw camera against the truth.

    Raises
    ------
    InputError
        When the trial has no ``finger_path``.
    SimulationError
        When the simulation diverges; the log is finished first.
    """
    if not trial.finger_path:
        raise InputError(f"{trial.name}: predict needs a finger_path (a list of {{to: [x, y], speed}})")
    kind = trial.predictor.type
    arm = trial.robot.arm.geometry
    waypoints = [(w.to[0], w.to[1], w.speed) for w in trial.finger_path]
    path = ScriptedPath(waypoints, arm, 1.0 / trial.robot.sensors.fingertip.rate)
    predictor = predictor_for(trial)
    summary: dict[str, Any] = {
        "command": "predict",
        "trial": trial.name,
        "seed": seed,
        "log": str(out),
        "predictor": kind,
    }
    with LogWriter(out, "predict", seed, trial.resolved_yaml, keep=keep) as log:
        robot = Predicting(path, predictor, log)
        loop = TrialLoop(trial, robot, log, seed)
        loop.event(0, f"prediction: the {kind} predictor, belief {trial.belief.kind}")
        stats = loop.run_recorded(summary)
        t = loop.clock.ns(stats.steps)
        truth = np.column_stack([np.asarray(stats.truth_time) / NS, np.asarray(stats.truth_object).reshape(-1, 3)])
        summary.update(
            sim_time_s=t / NS,
            wall_time_s=stats.wall_time,
            success=None,
            metrics=predict_metrics(truth, robot.predictions, stats.camera),
            stop_reason=stats.stop_reason,
        )
        log.write("/summary", t, summary)
    return summary
