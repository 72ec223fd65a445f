"""'What will this push do?': the model's answer for one contact, finger velocity and force.

This is the question the paper's title promises to answer (Sec. IV): given where the finger
touches the object and how it moves, the object's twist, whether the finger sticks or slips
and how fast it slips; given the finger force, whether the object starts (or keeps) moving.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from pushcli.model._ops import ScalarOps
from pushcli.model.contact import ContactState, finger_contact, inside_friction_cone
from pushcli.model.kinematics import contact_point_velocity, object_twist, table_twist
from pushcli.model.limit_surface import start_stop_ratio
from pushcli.model.params import ObjectModel
from pushcli.model.shapes import touch


@dataclass(frozen=True)
class ForceAnswer:
    """What a finger force does to the object (eq. 8)."""

    F_C: tuple[float, float]  # N, frame O
    ratio_static: float  # eq. (8) / m_max^2 with static coefficients
    ratio_kinetic: float  # the same with kinetic coefficients
    inside_friction_cone: bool  # the finger can apply it without slipping (static finger friction)

    @property
    def starts_motion(self) -> bool | None:
        """A resting object starts to slide (static ratio >= 1); None if a finger cannot apply the force."""
        return self.ratio_static >= 1.0 if self.inside_friction_cone else None

    @property
    def sustains_motion(self) -> bool | None:
        """A sliding object keeps sliding (kinetic ratio >= 1); None if a finger cannot apply the force."""
        return self.ratio_kinetic >= 1.0 if self.inside_friction_cone else None


@dataclass(frozen=True)
class PushAnswer:
    """The model's prediction for one push (all vectors in frame O unless named ``_table``)."""

    given_contact: tuple[float, float]  # m, as asked
    contact: tuple[float, float]  # m, the closest boundary point, where the model applies
    face: int  # index of the touched face
    normal: tuple[float, float]  # the contact's outward unit normal: the face's, radial beyond a corner
    distance: float  # m, signed distance of the given point from the boundary (> 0 outside)
    v_finger: tuple[float, float]  # m/s
    state: ContactState
    v_contact: tuple[float, float]  # m/s, velocity of the object's contact point
    v_slide: tuple[float, float]  # m/s, eq. (20)
    twist: tuple[float, float, float]  # object twist, frame O, eq. (16)
    pose: tuple[float, float, float]  # object pose in the table frame
    twist_table: tuple[float, float, float]  # object twist, table frame, eq. (17)
    force: ForceAnswer | None


def _pair(a: ArrayLike) -> tuple[float, float]:
    v = np.asarray(a, dtype=float)
    return float(v[0]), float(v[1])


def query_push(
    obj: ObjectModel,
    p_OC: ArrayLike,
    v_F: ArrayLike,
    X_TO: ArrayLike = (0.0, 0.0, 0.0),
    F_C: ArrayLike | None = None,
) -> PushAnswer:
    """Predict what a finger touching ``p_OC`` and moving at ``v_F`` does to the object.

    Parameters
    ----------
    obj : ObjectModel
        The object's parameters (with a centre of friction off the centroid, the contact is
        taken about it and the twist moved back to the origin of O, as the model step does).
    p_OC : array_like, shape (2,)
        Where the finger touches, frame O (m); projected onto the closest face. Beyond a corner
        the normal is radial, from the corner towards this point (:func:`~pushcli.model.shapes.touch`).
    v_F : array_like, shape (2,)
        Finger velocity, frame O (m/s).
    X_TO : array_like, shape (3,)
        Object pose in the table frame, for the table-frame twist (eq. 17).
    F_C : array_like, shape (2,), optional
        Force the finger applies, frame O (N): tested against eq. (8) and the friction cone.

    Returns
    -------
    PushAnswer
    """
    px, py = _pair(p_OC)
    vx, vy = _pair(v_F)
    faces = obj.shape.face_table
    where = touch(ScalarOps, faces, px, py, vx, vy)
    face = int(where.face)
    normal = np.array([where.nx, where.ny])
    c = np.array([where.x, where.y])
    # The contact seen from the centre of friction (the footprint's centroid unless a fit moved
    # it), as the model step sees it: m_max and rho are taken about that centre.
    shifted = obj.cof != (0.0, 0.0)
    arm = c - np.asarray(obj.cof, dtype=float) if shifted else c
    motion = finger_contact(arm, normal, v_F, obj.rho, obj.finger.static, obj.finger.kinetic)
    twist = object_twist(arm, motion.v_C, obj.rho)
    if shifted:
        # The twist of the centre of friction, moved to the origin of O (its velocity there).
        origin = contact_point_velocity(twist, -np.asarray(obj.cof, dtype=float))
        twist = np.array([origin[0], origin[1], twist[2]])
    pose = np.asarray(X_TO, dtype=float)
    force = None
    if F_C is not None:
        F = np.asarray(F_C, dtype=float)
        force = ForceAnswer(
            F_C=_pair(F),
            ratio_static=float(start_stop_ratio(F, arm, obj.f_max(), obj.m_max())),
            ratio_kinetic=float(start_stop_ratio(F, arm, obj.f_max(kinetic=True), obj.m_max(kinetic=True))),
            inside_friction_cone=bool(inside_friction_cone(F, normal, obj.finger.static)),
        )
    table = table_twist(pose[2], twist)
    return PushAnswer(
        given_contact=_pair(p_OC),
        contact=_pair(c),
        face=face,
        normal=_pair(normal),
        distance=float(where.distance),
        v_finger=_pair(v_F),
        state=ContactState(int(motion.state)),
        v_contact=_pair(motion.v_C),
        v_slide=_pair(motion.v_slide),
        twist=(float(twist[0]), float(twist[1]), float(twist[2])),
        pose=(float(pose[0]), float(pose[1]), float(pose[2])),
        twist_table=(float(table[0]), float(table[1]), float(table[2])),
        force=force,
    )
