"""The robot stack a Gymnasium environment drives: the agent's fingertip velocity, the latest messages
for the observation, and the expert (the pushing program) fed the same messages."""

from __future__ import annotations

from pushcli.robot.base import RobotStack
from pushcli.streams import FingerCommand, Fingertip, JointState, Output, Pose2D


class ActionStack:
    """A :class:`~pushcli.robot.base.RobotStack` that commands the velocity it is set to.

    It keeps the latest fingertip sample and camera pose (what the environment observes) and hands
    every message on to ``expert``, a robot stack of its own whose command the environment asks for
    at each control step (``info["expert_action"]``). The expert's outputs and events go to the run's
    record (its predictions are in an episode's log); its command is never followed unless the agent
    takes it.

    Parameters
    ----------
    expert : RobotStack or None
        The stack fed beside it (the pushing program), or None.
    """

    def __init__(self, expert: RobotStack | None = None) -> None:
        self.expert = expert
        self.velocity = (0.0, 0.0)  # m/s, table frame: what command() returns until it is set again
        self.tip: Fingertip | None = None
        self.pose: Pose2D | None = None  # the latest camera pose to arrive (t: its capture time)

    def on_fingertip(self, msg: Fingertip) -> None:
        self.tip = msg
        if self.expert is not None:
            self.expert.on_fingertip(msg)

    def on_camera(self, msg: Pose2D) -> None:
        self.pose = msg
        if self.expert is not None:
            self.expert.on_camera(msg)

    def on_joints(self, msg: JointState) -> None:
        if self.expert is not None:
            self.expert.on_joints(msg)

    def command(self, t: int) -> FingerCommand:
        return FingerCommand(t, self.velocity[0], self.velocity[1])

    @property
    def done(self) -> bool:
        """Never: the environment's episode ends by its own rules."""
        return False

    def pop_events(self) -> list[tuple[int, str]]:
        return [] if self.expert is None else self.expert.pop_events()

    def pop_outputs(self) -> list[Output]:
        return [] if self.expert is None else self.expert.pop_outputs()
