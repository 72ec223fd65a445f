"""A scripted fingertip path: waypoints followed at given speeds (``finger_path`` of a trial)."""

from __future__ import annotations

import math

from pushcli.model.arm import ArmGeometry, fingertip
from pushcli.streams import FingerCommand, Fingertip, JointState, Output, Pose2D

#: Distance (m) at which a waypoint counts as reached.
REACHED = 5e-4


class ScriptedPath:
    """Drive the fingertip through waypoints, using only the arm's own joint state.

    Parameters
    ----------
    waypoints : sequence of (x, y, speed)
        Targets in the table frame (m) and the speed to go there (m/s), in order.
    arm : ArmGeometry
        The robot's own kinematics (its fingertip from its joint angles).
    period : float
        Time between commands (s): the speed is lowered near a waypoint so as not to overshoot.
    """

    def __init__(self, waypoints: list[tuple[float, float, float]], arm: ArmGeometry, period: float) -> None:
        self._waypoints = list(waypoints)
        self._arm = arm
        self._period = period
        self._index = 0
        self._tip: tuple[float, float] | None = None

    @property
    def done(self) -> bool:
        """Every waypoint has been reached."""
        return self._index >= len(self._waypoints)

    def pop_events(self) -> list[tuple[int, str]]:
        """A scripted path has nothing to report."""
        return []

    def pop_outputs(self) -> list[Output]:
        """... nor to publish."""
        return []

    def on_fingertip(self, msg: Fingertip) -> None:
        """Not needed: the path follows the arm's kinematics."""

    def on_camera(self, msg: Pose2D) -> None:
        """Not needed: the path is fixed in the table frame."""

    def on_joints(self, msg: JointState) -> None:
        """Track where the arm's tip is."""
        p = fingertip(self._arm, msg.q)
        self._tip = (float(p[0]), float(p[1]))

    def command(self, t: int) -> FingerCommand:
        """Head for the current waypoint at its speed, slowing down to stop on it."""
        while not self.done and self._tip is not None:
            x, y, speed = self._waypoints[self._index]
            dx, dy = x - self._tip[0], y - self._tip[1]
            distance = math.hypot(dx, dy)
            if distance > REACHED:
                v = min(speed, distance / (2.0 * self._period)) / distance
                return FingerCommand(t, dx * v, dy * v)
            self._index += 1
        return FingerCommand(t, 0.0, 0.0)
