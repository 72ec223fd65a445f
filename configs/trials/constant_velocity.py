"""A predictor without the model: the latest two camera poses extrapolated at constant velocity to
the fingertip's time, a baseline for the paper's predictor (docs/plugins.md#a-predictor)."""

import math

from pushcli.robot.base import RobotSetup
from pushcli.streams import Fingertip, Output, Pose2D, PredictedPose


class ConstantVelocity:
    """The pose ``p2 + (p2 - p1) (t - t2) / (t2 - t1)`` from the camera poses ``p1``, ``p2`` last seen."""

    def __init__(self, setup: RobotSetup) -> None:
        self.position_std = setup.camera_noise[0]  # m: no better than one camera pose
        self.slipping = False  # it does not model the finger
        self.pushing = False
        self._seen: list[Pose2D] = []
        self._now = 0

    def on_camera(self, msg: Pose2D) -> None:
        self._seen = [*self._seen[-1:], msg]

    def on_fingertip(self, msg: Fingertip) -> None:
        self._now = msg.t
        self.pushing = math.hypot(msg.fx, msg.fy) > 0.2  # N: more than the sensor's noise

    @property
    def estimate(self) -> tuple[float, float, float] | None:
        if not self._seen:
            return None
        last = self._seen[-1]
        if len(self._seen) < 2 or last.t <= self._seen[0].t:
            return (last.x, last.y, last.theta)
        first, ahead = self._seen[0], (self._now - last.t) / (last.t - self._seen[0].t)
        turn = math.remainder(last.theta - first.theta, math.tau)
        return (last.x + (last.x - first.x) * ahead, last.y + (last.y - first.y) * ahead, last.theta + turn * ahead)

    def outputs(self, t: int) -> list[Output]:
        estimate = self.estimate
        return [] if estimate is None else [PredictedPose(t, *estimate)]
