"""The interface between a world (simulated or recorded) and a robot-side stack."""

from __future__ import annotations

from typing import Protocol

from pushcli.streams import FingerCommand, Fingertip, JointState, Output, Pose2D


class RobotStack(Protocol):
    """What the trial runner calls, at the rates of the streams.

    The runner hands over each message as the robot would receive it (camera poses when they
    arrive, stamped with their capture time) and asks for a fingertip velocity at the
    fingertip sensor's rate.
    """

    def on_fingertip(self, msg: Fingertip) -> None:
        """A fingertip measurement."""

    def on_camera(self, msg: Pose2D) -> None:
        """A camera pose of the object, on arrival (``msg.t`` is its capture time)."""

    def on_joints(self, msg: JointState) -> None:
        """The arm's joint state."""

    def command(self, t: int) -> FingerCommand:
        """The fingertip velocity to follow until the next call (table frame)."""
        ...

    @property
    def done(self) -> bool:
        """The stack has finished its task."""
        ...

    def pop_events(self) -> list[tuple[int, str]]:
        """What the stack has to report since the last call, as (time ns, text), for ``/events``."""
        ...

    def pop_outputs(self) -> list[Output]:
        """The messages the stack has published since the last call (its prediction, its
        controller's view of a command), for the log."""
        ...
