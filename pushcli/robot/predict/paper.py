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
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from pushcli.model.contact import ContactState, finger_contact
from pushcli.model.kinematics import object_twist, table_twist
from pushcli.model.limit_surface import start_stop_ratio
from pushcli.model.params import ObjectModel
from pushcli.model.se2 import rotate, to_frame, wrap_angle
from pushcli.model.shapes import Shape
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
Contact = Literal["force", "geometry"]


@dataclass(frozen=True)
class Step:
    """One fingertip interval of the model: the new pose and what the finger did."""

    pose: Array  # table frame x, y, theta after the interval
    pushing: bool
    slipping: bool
    dt: float  # s


@dataclass(frozen=True)
class Rows:
    """Per-row parameters of a batch of model steps on one footprint (each an array of k rows).

    The fused filter varies ``m_max`` across rows (its derivative); ``pushcli fit`` varies all of
    them (one row per push and parameter set).
    """

    rho: Array  # (k,) m_max / f_max about the centre of friction (m)
    m_k: Array  # (k,) kinetic m_max (N m), for eq. 8's test
    cof: Array  # (k, 2) centre of friction, frame O (m)
    mu_s: Array  # (k,) finger-object static coefficient
    mu_k: Array  # (k,) finger-object kinetic coefficient
    radius: Array  # (k,) fingertip radius (m)


def rows_of(model: ObjectModel, radius: float, scales: Array) -> Rows:
    """The rows of ``model`` with its ``m_max`` scaled by ``scales`` (k,)."""
    k = len(scales)
    return Rows(
        model.rho * scales,
        model.m_max(kinetic=True) * scales,
        np.broadcast_to(np.asarray(model.cof, dtype=float), (k, 2)),
        np.full(k, model.finger.static),
        np.full(k, model.finger.kinetic),
        np.full(k, radius),
    )


def model_step(model: ObjectModel, radius: float, pose: Array, tips: deque[Tip], contact: Contact = "force") -> Step:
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
    contact : {"force", "geometry"}
        What decides that the finger pushes (:func:`push_steps`).
    """
    poses, pushing, slipping, dt = model_steps(model, radius, np.asarray(pose)[None, :], np.ones(1), tips, contact)
    return Step(poses[0], bool(pushing[0]), bool(slipping[0]), dt)


def finger_motion(tips: deque[Tip] | Array) -> tuple[float, Array, Array]:
    """The last interval of ``tips`` (s), the finger's velocity over them all and the mean force
    over all but the first (table frame): the smoothing of the predictor's model step.

    ``tips``: the window's samples (t, x, y, fx, fy), oldest first, at least two."""
    rows = np.asarray(tips)
    dt = float(rows[-1, 0] - rows[-2, 0])
    span = float(rows[-1, 0] - rows[0, 0])
    v_T = (rows[-1, 1:3] - rows[0, 1:3]) / span if span > 0.0 else np.zeros(2)
    return dt, v_T, rows[1:, 3:5].mean(axis=0)


def model_steps(
    model: ObjectModel, radius: float, poses: Array, scales: Array, tips: deque[Tip], contact: Contact = "force"
) -> tuple[Array, NDArray[np.bool_], NDArray[np.bool_], float]:
    """:func:`model_step` for several starting poses and ``m_max`` factors at once (the filter's
    derivatives): ``poses`` (k, 3), ``scales`` (k,) on the model's ``m_max``. Returns the new poses
    (k, 3), whether the finger pushes and slips in each, and the interval (s)."""
    k = len(poses)
    idle = np.zeros(k, dtype=bool)
    if tips[-1][0] - tips[-2][0] <= 0.0:
        return poses.copy(), idle, idle, 0.0
    dt, v_T, F_T = finger_motion(tips)
    if contact == "force":
        # A force too weak to move the object wherever it touches (the largest moment arm, the
        # weakest m_max believed): no push, and no need to look where the finger is.
        f_k, m_k = model.f_max(kinetic=True), model.m_max(kinetic=True) * float(np.min(scales))
        lever = np.array([0.0, model.shape.radius])
        strongest = start_stop_ratio(np.array([float(np.hypot(*F_T)), 0.0]), lever, f_k, m_k)
        if float(strongest) < SLIDE_RATIO:
            return poses.copy(), idle, idle, dt
    rows = rows_of(model, radius, scales)
    finger_T = np.asarray(tips[-1][1:3])
    force = (model.f_max(kinetic=True), F_T) if contact == "force" else None
    moved, pushing, slipping = push_steps(model.shape, rows, poses, finger_T, v_T, dt, force)
    return moved, pushing, slipping, dt


def push_steps(
    shape: Shape,
    rows: Rows,
    poses: Array,
    finger_T: Array,
    v_T: Array,
    dt: Array | float,
    force: tuple[float, Array] | None = None,
) -> tuple[Array, NDArray[np.bool_], NDArray[np.bool_]]:
    """One model step of k objects pushed by a finger each: where the finger is, whether it pushes,
    stick or slip (eqs. 19-20), the twist (eq. 16) and the pose it moves to (eq. 17).

    Parameters
    ----------
    shape : Rectangle or Polygon
        The footprint, frame O.
    rows : Rows
        Per-row parameters.
    poses : ndarray, shape (k, 3)
        Object poses at the interval's start (table frame).
    finger_T : ndarray, shape (k, 2) or (2,)
        Finger centre at the interval's end (table frame, m).
    v_T : ndarray, shape (k, 2) or (2,)
        Finger velocity (table frame, m/s).
    dt : float or ndarray, shape (k,)
        The interval (s).
    force : (f_k, F_T) or None
        With the kinetic ``f_max`` (N) and the measured force on the object (table frame, (2,) or
        (k, 2)), the finger pushes when it touches a face, presses into it and eq. 8 (kinetic) puts
        that force on the limit surface (ratio >= ``SLIDE_RATIO``). Without it (data whose force is
        not trusted), when it touches a face and moves into it.

    Returns
    -------
    tuple
        The new poses (k, 3) (unchanged where the finger does not push), whether it pushes and
        whether it slips, (k,) each.
    """
    theta = poses[:, 2]
    finger_O = to_frame(poses, finger_T)
    where = shape.closest_boundary_point(finger_O)
    gap = where.distance - rows.radius
    normal = shape.faces.normal[where.face]
    c = where.point - rows.cof  # the contact point seen from the centre of friction
    v_O = rotate(-theta, v_T)
    if force is None:
        pushing = (gap < CONTACT_GAP) & (np.sum(v_O * -normal, axis=-1) > 0.0)
    else:
        f_k, F_T = force
        F_O = rotate(-theta, F_T)
        pressing = np.sum(F_O * -normal, axis=-1) > 0.0
        ratio = start_stop_ratio(F_O, c, f_k, rows.m_k)
        pushing = (gap < CONTACT_GAP) & pressing & (ratio >= SLIDE_RATIO)
    idle = np.zeros(len(poses), dtype=bool)
    if not pushing.any():
        return poses.copy(), idle, idle
    motion = finger_contact(c, normal, v_O, rows.rho, rows.mu_s, rows.mu_k)
    slipping = pushing & np.isin(motion.state, (ContactState.SLIDE_LEFT, ContactState.SLIDE_RIGHT))
    V_C = object_twist(c, motion.v_C, rows.rho)  # the twist of the centre of friction
    omega = V_C[:, 2]
    # The origin of O moves with the centre of friction and the turn about it: v + omega x (-cof).
    v_O_origin = V_C[:, :2] + omega[:, None] * np.column_stack([rows.cof[:, 1], -rows.cof[:, 0]])
    V_T = table_twist(theta, np.column_stack([v_O_origin, omega]))
    # Midpoint rotation for the translation (eq. 17 integrated over the interval).
    dt_k = np.broadcast_to(np.asarray(dt, dtype=float), omega.shape)
    step = rotate(0.5 * omega * dt_k, V_T[:, :2]) * dt_k[:, None]
    moved = np.column_stack([poses[:, 0] + step[:, 0], poses[:, 1] + step[:, 1], wrap_angle(theta + omega * dt_k)])
    return np.where(pushing[:, None], moved, poses), pushing, slipping


class PaperPredictor:
    """Sec. VI's predictor, fed the sensor stream message by message.

    Parameters
    ----------
    model : ObjectModel
        The believed object (nominal or explored).
    radius : float
        Fingertip radius (m).
    contact : {"force", "geometry"}
        What decides that the finger pushes: the measured force (eq. 8), or, for data whose force
        is not trusted (real pushes), the finger touching a face and moving into it.
    """

    def __init__(self, model: ObjectModel, radius: float, contact: Contact = "force") -> None:
        self._model = model
        self._radius = radius
        self._contact: Contact = contact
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
        step = model_step(self._model, self._radius, self.pose, self._tips, self._contact)
        self.pose, self.pushing, self.slipping = step.pose, step.pushing, step.slipping

    @property
    def estimate(self) -> tuple[float, float, float] | None:
        """The predicted pose (table frame), once a camera pose has arrived."""
        if self.pose is None:
            return None
        return (float(self.pose[0]), float(self.pose[1]), float(self.pose[2]))
