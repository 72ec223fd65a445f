"""Prediction as a task: a predictor running on the messages, beside a scripted finger path online
(``pushcli predict``) or alone on a recorded run's messages (``pushcli replay``).

The predictor's pose (and a fused filter's covariance) is published at every fingertip sample,
once a camera pose has arrived; changes of what it believes the finger does become events.
"""

from __future__ import annotations

from pushcli.robot.base import Predictor
from pushcli.robot.programs.script import ScriptedPath
from pushcli.streams import NS, FingerCommand, Fingertip, JointState, Output, Pose2D


class Predicting:
    """A robot stack that runs a predictor on its messages and follows ``path`` (a scripted path; with
    ``None`` it commands nothing and is done: the finger's motion is a recording's)."""

    def __init__(self, path: ScriptedPath | None, predictor: Predictor) -> None:
        self._path, self.predictor = path, predictor
        self.beliefs: list[tuple[float, bool, bool]] = []  # t s, the finger pushes, it slips
        self._events: list[tuple[int, str]] = []
        self._outputs: list[Output] = []
        self._state = (False, False)

    @property
    def done(self) -> bool:
        """The scripted path is done (at once without one)."""
        return self._path is None or self._path.done

    def on_joints(self, msg: JointState) -> None:
        """To the path (its own kinematics)."""
        if self._path is not None:
            self._path.on_joints(msg)

    def on_camera(self, msg: Pose2D) -> None:
        """To the predictor."""
        self.predictor.on_camera(msg)

    def on_fingertip(self, msg: Fingertip) -> None:
        """To the predictor; publish its prediction, and say when its belief about the finger changes."""
        self.predictor.on_fingertip(msg)
        self._outputs.extend(self.predictor.outputs(msg.t))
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
        """The scripted path's command (a standstill without one)."""
        return FingerCommand(t, 0.0, 0.0) if self._path is None else self._path.command(t)

    def pop_events(self) -> list[tuple[int, str]]:
        """The predictor's belief changes since the last call."""
        events, self._events = self._events, []
        return events

    def pop_outputs(self) -> list[Output]:
        """The predictions since the last call."""
        outputs, self._outputs = self._outputs, []
        return outputs
