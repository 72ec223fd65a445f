"""The paper's predictor (Sec. VI, Fig. 6): believe each camera pose on arrival, and in between
integrate the object's motion from the fingertip's motion and force through the model.

Between camera poses, at every fingertip sample (:func:`model_step`):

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
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pushcli.model.contact import ContactState, finger_contact
from pushcli.model.kinematics import object_twist, table_twist
from pushcli.model.limit_surface import start_stop_ratio
from pushcli.model.params import ObjectModel
from pushcli.model.se2 import invert, rotate, transform_points, wrap_angle
from pushcli.streams import NS, Fingertip, Pose2D

Array = NDArray[np.float64]

#: The finger touches a face when its centre is this close (m) to one radius outside it.
CONTACT_GAP = 0.002
#: The object slides while eq. 8's ratio (kinetic) is at least this: measured forces are noisy and
#: the ellipsoid only approximates the real limit surface, so "on the surface" is a band.
SLIDE_RATIO = 0.7
#: Fingertip samples averaged for the finger's velocity and force (noise).
SMOOTHING = 10

Tip = tuple[float, float, float, float, float]  # t s, x, y, fx, fy


@dataclass(frozen=True)
class Step:
    """One fingertip interval of the model: the new pose and what the finger did."""

    pose: Array  # table frame x, y, theta after the interval
    pushing: bool
    slipping: bool
    dt: float  # s


def model_step(model: ObjectModel, radius: float, pose: Array, tips: deque[Tip]) -> Step:
    """Move ``pose`` over the interval ending at the last of ``tips`` (recent fingertip samples).

    Parameters
    ----------
    model : ObjectModel
        The believed object.
    radius : float
        Fingertip radius (m).
    pose : ndarray, shape (3,)
        The object's pose at the interval's start (table frame).
    tips : deque of (t, x, y, fx, fy)
        The last ``SMOOTHING + 1`` fingertip samples (at least two), oldest first.
    """
    poses, pushing, slipping, dt = model_steps(model, radius, np.asarray(pose)[None, :], np.ones(1), tips)
    return Step(poses[0], bool(pushing[0]), bool(slipping[0]), dt)


def model_steps(
    model: ObjectModel, radius: float, poses: Array, scales: Array, tips: deque[Tip]
) -> tuple[Array, NDArray[np.bool_], NDArray[np.bool_], float]:
    """:func:`model_step` for several starting poses and ``m_max`` factors at once (the filter's
    derivatives): ``poses`` (k, 3), ``scales`` (k,) on the model's ``m_max``. Returns the new poses
    (k, 3), whether the finger pushes and slips in each, and the interval (s)."""
    rows = np.asarray(tips)
    k = len(poses)
    dt = float(rows[-1, 0] - rows[-2, 0])
    idle = np.zeros(k, dtype=bool)
    if dt <= 0.0:
        return poses.copy(), idle, idle, 0.0
    span = float(rows[-1, 0] - rows[0, 0])
    v_T = (rows[-1, 1:3] - rows[0, 1:3]) / span  # finger velocity, table frame, smoothed
    F_T = rows[1:, 3:5].mean(axis=0)  # force on the object, table frame, smoothed
    # A force too weak to move the object wherever it touches (the largest moment arm, the weakest
    # m_max believed): no push, and no need to look where the finger is.
    f_k, m_k = model.f_max(kinetic=True), model.m_max(kinetic=True) * float(np.min(scales))
    strongest = start_stop_ratio(np.array([float(np.hypot(*F_T)), 0.0]), np.array([0.0, model.shape.radius]), f_k, m_k)
    if float(strongest) < SLIDE_RATIO:
        return poses.copy(), idle, idle, dt
    theta = poses[:, 2]
    finger_O = transform_points(invert(poses), rows[-1, 1:3])
    where = model.shape.closest_boundary_point(finger_O)
    gap = where.distance - radius
    normal = model.shape.faces.normal[where.face]
    c = where.point
    F_O = rotate(-theta, F_T)
    pressing = np.sum(F_O * -normal, axis=-1) > 0.0
    ratio = start_stop_ratio(F_O, c, f_k, model.m_max(kinetic=True) * scales)
    pushing = (gap < CONTACT_GAP) & pressing & (ratio >= SLIDE_RATIO)
    if not pushing.any():
        return poses.copy(), idle, idle, dt
    rho = model.rho * scales
    motion = finger_contact(c, normal, rotate(-theta, v_T), rho, model.finger.static, model.finger.kinetic)
    slipping = pushing & np.isin(motion.state, (ContactState.SLIDE_LEFT, ContactState.SLIDE_RIGHT))
    V_T = table_twist(theta, object_twist(c, motion.v_C, rho))
    # Midpoint rotation for the translation (eq. 17 integrated over the interval).
    omega = V_T[:, 2]
    step = rotate(0.5 * omega * dt, V_T[:, :2]) * dt
    moved = np.column_stack([poses[:, 0] + step[:, 0], poses[:, 1] + step[:, 1], wrap_angle(theta + omega * dt)])
    return np.where(pushing[:, None], moved, poses), pushing, slipping, dt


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
        self.pose: Array | None = None  # table frame x, y, theta
        self.pushing = False
        self.slipping = False
        self._tips: deque[Tip] = deque(maxlen=SMOOTHING + 1)

    def on_camera(self, msg: Pose2D) -> None:
        """Believe the camera: the pose becomes the prediction as it arrives (the paper's way)."""
        self.pose = np.array([msg.x, msg.y, msg.theta])

    def on_fingertip(self, msg: Fingertip) -> None:
        """Integrate the object's motion over the interval since the last sample."""
        self._tips.append((msg.t / NS, msg.x, msg.y, msg.fx, msg.fy))
        if self.pose is None or len(self._tips) < 2:
            return
        step = model_step(self._model, self._radius, self.pose, self._tips)
        self.pose, self.pushing, self.slipping = step.pose, step.pushing, step.slipping

    @property
    def estimate(self) -> tuple[float, float, float] | None:
        """The predicted pose (table frame), once a camera pose has arrived."""
        if self.pose is None:
            return None
        return (float(self.pose[0]), float(self.pose[1]), float(self.pose[2]))
