"""The record of a run: every stream a source hands on, written to the log and kept in memory.

The simulator loop (:class:`~pushcli.runner.trial.TrialLoop`) and playback
(:class:`~pushcli.runner.playback.Playback`) both hand what they feed the robot, what it
publishes and the truth to one :class:`Recorder`: it writes each message to the run's log, if it
has one, and keeps what the metrics and the figure read (:class:`~pushcli.analysis.recorded.Recorded`),
with times as the log has them (integer ns) divided by 10^9, as a log's reader divides them.
"""

from __future__ import annotations

from typing import Any

from pushcli import topics
from pushcli.analysis.recorded import Recorded
from pushcli.log import scene
from pushcli.log.writer import LogWriter
from pushcli.streams import NS, ControlCommand, Fingertip, JointState, Output, Pose2D, PredictedPose


class Recorder:
    """What a run records, to its log (if any) and in memory.

    Parameters
    ----------
    log : LogWriter or None
        The run's log; without one the record is kept in memory only.
    """

    def __init__(self, log: LogWriter | None = None) -> None:
        self.log = log
        self.events: list[tuple[int, str]] = []  # (t ns, text): the run's and its robot stack's
        self._truth: list[tuple[float, float, float, float]] = []
        self._finger: list[tuple[float, float, float]] = []
        self._fingertip: list[tuple[float, float, float, float, float]] = []
        self._camera: list[tuple[float, float, float, float]] = []  # capture time
        self._prediction: list[tuple[float, float, float, float]] = []
        self._phases: list[tuple[float, str]] = []

    def keeps(self, topic: str) -> bool:
        """Whether the run's log records ``topic`` (never, without a log)."""
        return self.log is not None and self.log.keeps(topic)

    def fingertip(self, msg: Fingertip) -> None:
        """A fingertip sample (``/sensors/fingertip``)."""
        if self.log is not None:
            self.log.write_fingertip(msg.t, msg.x, msg.y, msg.fx, msg.fy)
        self._fingertip.append((msg.t / NS, msg.x, msg.y, msg.fx, msg.fy))

    def joints(self, msg: JointState) -> None:
        """The arm's joint state (``/arm/joints``; the log's only)."""
        if self.log is not None:
            self.log.write_joints(msg.t, msg.q, msg.qd)

    def camera(self, msg: Pose2D) -> None:
        """A camera pose as the robot received it, at its capture time (``/sensors/camera``)."""
        if self.log is not None:
            self.log.write_pose(topics.CAMERA, msg.t, msg.x, msg.y, msg.theta)
        self._camera.append((msg.t / NS, msg.x, msg.y, msg.theta))

    def truth_object(self, t: int, x: float, y: float, theta: float) -> None:
        """The object's true pose (``/truth/object``)."""
        if self.log is not None:
            self.log.write_pose(topics.TRUTH_OBJECT, t, x, y, theta)
        self._truth.append((t / NS, x, y, theta))

    def truth_finger(self, t: int, x: float, y: float) -> None:
        """The finger centre's true position (``/truth/finger``, theta 0)."""
        if self.log is not None:
            self.log.write_pose(topics.TRUTH_FINGER, t, x, y, 0.0)
        self._finger.append((t / NS, x, y))

    def output(self, output: Output) -> None:
        """A message the robot stack published (its topic's)."""
        if self.log is not None:
            self.log.write_output(output)
        if isinstance(output, PredictedPose):
            self._prediction.append((output.t / NS, float(output.x), float(output.y), float(output.theta)))
        elif isinstance(output, ControlCommand):
            self._phases.append((output.t / NS, output.phase))

    def event(self, t: int, message: str, level: int = scene.INFO, logged: bool = True) -> None:
        """An event of the run (``/events`` at ``level``, if ``logged``; kept either way)."""
        self.events.append((t, message))
        if logged and self.log is not None:
            self.log.write(topics.EVENTS, t, scene.event(t, message, level))

    def summary(self, t: int, summary: dict[str, Any]) -> None:
        """The run's summary (``/summary``, at its last time)."""
        if self.log is not None:
            self.log.write(topics.SUMMARY, t, summary)

    def stopped(self, t: int, wall_time: float, error: BaseException, summary: dict[str, Any]) -> None:
        """A run that ends early in any way (an error, Ctrl-C, SIGTERM): why, as an error event, and
        ``summary`` with the time so far and the ``error``."""
        self.event(t, f"run stopped: {error or type(error).__name__}", scene.ERROR)
        summary.update(sim_time_s=t / NS, wall_time_s=wall_time, success=None, error=str(error))
        self.summary(t, summary)

    def recorded(self) -> Recorded:
        """The streams kept so far, as the metrics and the figure read them."""
        events = [(t / NS, text) for t, text in self.events]
        return Recorded.of(
            self._truth, self._finger, self._fingertip, self._camera, self._prediction, self._phases, events
        )
