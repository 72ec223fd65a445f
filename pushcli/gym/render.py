"""A top view of a push for videos (``render_mode="rgb_array"``): the table, the goal's outline, the
object, the arm and the fingertip, drawn from the simulator's truth with Pillow."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw

from pushcli.config.types import TrialSpec
from pushcli.model.arm import link_points
from pushcli.model.se2 import transform_points
from pushcli.sim.arm import ArmSim

TABLE = (236, 230, 214)
FLOOR = (90, 90, 90)
OBJECT = (52, 101, 164)
GOAL = (78, 154, 6)
FINGER = (204, 0, 0)
ARM = (46, 52, 54)


class TopView:
    """Draws frames of one trial's table at ``width`` pixels (the height keeps the table's aspect).

    Parameters
    ----------
    trial : TrialSpec
        The trial (table, object footprint, goal, finger radius).
    width : int
        The image's width (px).
    """

    def __init__(self, trial: TrialSpec, width: int) -> None:
        lo, hi = np.asarray(trial.table.min), np.asarray(trial.table.max)
        base = np.asarray(trial.robot.arm.geometry.base[:2])
        margin = 0.05
        self._lo = np.minimum(lo, base) - margin  # the arm's base may sit at the table's edge
        span = np.maximum(hi, base) + margin - self._lo
        self._scale = width / float(span[1])  # px per m; the image's x runs along the table's y
        self._size = (width, max(1, round(float(span[0]) * self._scale)))
        self._table = [self._px(np.array(c)) for c in ((lo[0], lo[1]), (lo[0], hi[1]), (hi[0], hi[1]), (hi[0], lo[1]))]
        self._vertices = np.asarray(trial.object.shape.vertices)
        self._radius = trial.robot.finger.radius

    def _px(self, p: NDArray[np.float64]) -> tuple[float, float]:
        """Table frame (m) to pixels: the arm's base at the bottom, the table's x pointing up."""
        return (float(p[1] - self._lo[1]) * self._scale, self._size[1] - float(p[0] - self._lo[0]) * self._scale)

    def draw(
        self,
        trial: TrialSpec,
        pose: tuple[float, float, float],
        finger: tuple[float, float],
        arm: ArmSim,
    ) -> NDArray[np.uint8]:
        """The frame: object at ``pose``, finger centre at ``finger``, the arm as it stands now."""
        image = Image.new("RGB", self._size, FLOOR)
        pen = ImageDraw.Draw(image)
        pen.polygon(self._table, fill=TABLE)
        if trial.goal is not None:
            goal = transform_points(np.asarray(trial.goal), self._vertices)
            pen.polygon([self._px(p) for p in goal], outline=GOAL, width=2)
        body = transform_points(np.asarray(pose), self._vertices)
        pen.polygon([self._px(p) for p in body], fill=OBJECT)
        joints = link_points(arm.geometry, arm.posture)
        pen.line([self._px(p) for p in joints], fill=ARM, width=max(2, round(0.012 * self._scale)))
        cx, cy = self._px(np.asarray(finger))
        r = max(2.0, self._radius * self._scale)
        pen.ellipse((cx - r, cy - r, cx + r, cy + r), fill=FINGER)
        return np.asarray(image, dtype=np.uint8)
