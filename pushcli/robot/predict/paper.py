"""The paper's predictor (Sec. VI, Fig. 6): believe each camera pose on arrival, and in between
integrate the object's motion from the fingertip's motion and force through the model.

Between camera poses, at every fingertip sample:

* where the finger is on the object (its centre one radius outside a face, in the predicted
  object frame) and whether it pushes it: touching a face, pressing into it, and with a force
  that eq. 8 (kinetic coefficients) puts on the limit surface: the object slides;
* how: the finger's velocity decides stick or slip (eqs. 19-20) and gives the contact point's
  velocity (eq. 21); the object's twist follows (eq. 16) and, in the table frame (eq. 17), moves
  the predicted pose.

It sees only sensor messages and the believed object model, never truth.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from pushcli.model.contact import ContactState, finger_contact
from pushcli.model.kinematics import object_twist, table_twist
from pushcli.model.limit_surface import start_stop_ratio
from pushcli.model.params import ObjectModel
from pushcli.model.se2 import invert, rotate, transform_points, wrap_angle
from pushcli.streams import NS, Fingertip, Pose2D

#: The finger touches a face when its centre is this close (m) to one radius outside it.
CONTACT_GAP = 0.002
#: The object slides while eq. 8's ratio (kinetic) is at least this: measured forces are noisy and
#: the ellipsoid only approximates the real limit surface, so "on the surface" is a band.
SLIDE_RATIO = 0.7
#: Fingertip samples averaged for the finger's velocity and force (noise).
SMOOTHING = 10


class PaperPredictor:
    """Sec. VI's predictor, fed the sensor stream message by message.

    Parameters
    ----------
    model : ObjectModel
        The believed object (nominal or explored).
    radius : float
        Fingertip radius (m).
    """

    def __init__(self, model: ObjectModel, radius: float) -> None:
        self._model = model
        self._radius = radius
        self._f_max = model.f_max(kinetic=True)
        self._m_max = model.m_max(kinetic=True)
        self.pose: np.ndarray | None = None  # table frame x, y, theta
        self.pushing = False
        self.slipping = False
        self._tips: deque[tuple[float, float, float, float, float]] = deque(maxlen=SMOOTHING + 1)

    def on_camera(self, msg: Pose2D) -> None:
        """Believe the camera: the pose becomes the prediction as it arrives (the paper's way)."""
        self.pose = np.array([msg.x, msg.y, msg.theta])

    def on_fingertip(self, msg: Fingertip) -> None:
        """Integrate the object's motion over the interval since the last sample."""
        self._tips.append((msg.t / NS, msg.x, msg.y, msg.fx, msg.fy))
        if self.pose is None or len(self._tips) < 2:
            return
        rows = np.asarray(self._tips)
        dt = float(rows[-1, 0] - rows[-2, 0])
        if dt <= 0.0:
            return
        span = float(rows[-1, 0] - rows[0, 0])
        v_T = (rows[-1, 1:3] - rows[0, 1:3]) / span  # finger velocity, table frame, smoothed
        F_T = rows[1:, 3:5].mean(axis=0)  # force on the object, table frame, smoothed
        theta = float(self.pose[2])
        finger_O = transform_points(invert(self.pose), rows[-1, 1:3])
        where = self._model.shape.closest_boundary_point(finger_O)
        gap = float(where.distance) - self._radius
        face = int(where.face)
        normal = self._model.shape.faces.normal[face]
        c = np.asarray(where.point)
        F_O = rotate(-theta, F_T)
        pressing = float(F_O @ -normal) > 0.0
        ratio = float(start_stop_ratio(F_O, c, self._f_max, self._m_max))
        self.pushing = gap < CONTACT_GAP and pressing and ratio >= SLIDE_RATIO
        if not self.pushing:
            self.slipping = False
            return
        m = self._model
        motion = finger_contact(c, normal, rotate(-theta, v_T), m.rho, m.finger.static, m.finger.kinetic)
        self.slipping = int(motion.state) in (ContactState.SLIDE_LEFT, ContactState.SLIDE_RIGHT)
        V_O = object_twist(c, motion.v_C, m.rho)
        V_T = table_twist(theta, V_O)
        # Midpoint rotation for the translation (eq. 17 integrated over the interval).
        mid = theta + 0.5 * float(V_T[2]) * dt
        step = rotate(mid - theta, V_T[:2]) * dt
        self.pose = np.array(
            [self.pose[0] + step[0], self.pose[1] + step[1], float(wrap_angle(theta + float(V_T[2]) * dt))]
        )

    @property
    def estimate(self) -> tuple[float, float, float] | None:
        """The predicted pose (table frame), once a camera pose has arrived."""
        if self.pose is None:
            return None
        return (float(self.pose[0]), float(self.pose[1]), float(self.pose[2]))
