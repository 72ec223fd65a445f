"""The push controller (Sec. VII-B, eqs. 22-23, Figs. 8-10): one fingertip velocity from the object's
believed pose, the contact point and the goal.

Frames and symbols (Figs. 8 and 9, docs/model.md#the-push-controllers-constants):

* the **pushing frame** (Fig. 9) has its x axis from the contact point through the centre, so the
  contact is at ``(c_x, 0)`` with ``c_x < 0``; the finger's velocity there is ``v_for`` along x and
  ``v_lat`` along y, and by eq. 22 the object moves ``v_for`` forward, ``t1 v_lat`` sideways and
  turns at ``t2 v_lat`` (``t2 < 0``: a positive ``v_lat`` turns it clockwise);
* the **goal frame** (Fig. 8) has the goal position at its origin and its axis along the pushing
  axis the object has when it is at the goal orientation (the contact stays where it is on the
  object), so the object must arrive moving along that axis; ``d`` is the distance of the centre to
  the goal, ``eta`` the centre's polar angle about the goal, measured from the axis behind the goal;
* ``phi_a = b eta`` (clamped to +-0.9 pi) turns the wanted direction of motion past the direction
  to the goal, so the path curves onto the goal's axis ([21]; ``b`` = 1.5 in the paper);
* ``e`` is the pushing axis' direction less the wanted one, ``phi`` the orientation error.

Eq. 23: ``v_for = v_ref alpha``; ``v_lat = r_e + r_phi``; ``r_e = s1 e v_for d_extra^2``;
``r_phi = s2 phi v_for / exp(|t2| d / t1)`` (the magnitude of ``t2``: docs/model.md#eq-23d). Both terms
turn the object against their error because ``t2 < 0``. ``v_lat`` is then limited to ``15.8 v_for``
and to the finger's friction cone (eq. 19, with a safety share of the finger friction) plus a
largest slip speed (eq. 20). ``alpha`` slows the push near the goal; the push stops at the goal or
once the goal is behind the pushing face (Fig. 10a).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from pushcli.model.contact import cone_edges
from pushcli.model.kinematics import frame_gains
from pushcli.model.params import ObjectModel
from pushcli.model.se2 import rotate_xy, wrap
from pushcli.robot.base import Gains, RobotSetup

__all__ = ["Command", "Gains", "PaperLaw", "PushLaw", "lateral_limit", "push_command", "slow_down"]

Array = NDArray[np.float64]

#: ``|v_lat| <= LATERAL_RATIO v_for`` (the authors' code, docs/model.md#the-push-controllers-constants).
LATERAL_RATIO = 15.8
#: The friction cone used to limit ``v_lat``: this share of the finger's static friction (a band).
CONE_SHARE = 0.8
#: ``phi_a`` is clamped to this (rad).
PHI_A_LIMIT = 0.9 * math.pi


@dataclass(frozen=True)
class Command:
    """One output of the controller, and the quantities it came from.

    A law of one's own (:class:`PushLaw`) fills what it has: ``velocity`` is what the finger
    follows, ``v_for`` / ``v_lat`` are published on ``/control/command``, ``stop`` ends the push
    (the pushing program then backs off and looks again); ``d``, ``eta``, ``e``, ``phi`` are the
    paper law's quantities (``nan`` where a law has none).
    """

    v_for: float  # m/s, pushing frame
    v_lat: float
    velocity: Array  # (2,) the fingertip velocity, table frame
    d: float  # m
    eta: float  # rad
    e: float
    phi: float
    stop: str | None  # why the push ends here, or None


def slow_down(d: float, size: tuple[float, float]) -> float:
    """``alpha`` (docs/model.md#the-push-controllers-constants): 1 far away, in proportion to ``d``
    below ``max(size) / 1.5`` and quadratically below ``min(size) / 4``; ``size`` is the footprint's
    extent (m)."""
    far, near = max(size) / 1.5, min(size) / 4.0
    if d >= far:
        return 1.0
    if d >= near:
        return d / far
    return (near / far) * (d / near) ** 2


def push_command(
    model: ObjectModel,
    pose: Sequence[float] | Array,
    goal: Sequence[float] | Array,
    contact: Sequence[float] | Array,
    normal: Sequence[float] | Array,
    gains: Gains,
    size: tuple[float, float],
) -> Command:
    """The fingertip velocity that pushes the object at ``pose`` towards ``goal`` (eq. 23).

    Parameters
    ----------
    model : ObjectModel
        The believed object (``rho`` and the finger friction are used).
    pose, goal : array_like, shape (3,)
        Believed object pose and goal pose, table frame.
    contact : array_like, shape (2,)
        The contact point on the object's boundary, object frame (m).
    normal : array_like, shape (2,)
        The touched face's outward unit normal, object frame.
    gains : Gains
        The controller's settings.
    size : tuple of float
        The footprint's extent (m), for the slow-down near the goal.
    """
    x, y, theta = (float(v) for v in pose)
    goal_x, goal_y, goal_theta = (float(v) for v in goal)
    cx, cy = (float(v) for v in contact)
    nx, ny = (float(v) for v in normal)
    distance = math.sqrt(cx * cx + cy * cy)
    c_x = -distance
    ax, ay = -cx / distance, -cy / distance  # the pushing axis in frame O: from the contact through the centre
    lx, ly = -ay, ax
    through = math.atan2(ay, ax)
    psi = theta + through  # the pushing axis, table frame
    psi_goal = goal_theta + through  # ... and at the goal orientation
    rx, ry = x - goal_x, y - goal_y
    d = math.sqrt(rx * rx + ry * ry)
    eta = wrap(math.atan2(ry, rx) - (psi_goal + math.pi))
    phi_a = min(max(gains.b * eta, -PHI_A_LIMIT), PHI_A_LIMIT)
    e = wrap(psi - (psi_goal + phi_a))
    phi = wrap(theta - goal_theta)
    stop = None
    if d < gains.stop_distance:
        stop = "at the goal"
    elif rx * math.cos(psi) + ry * math.sin(psi) > 0.0:
        stop = "the goal is behind the pushing face"  # Fig. 10a: less than 90 deg
    t1, t2 = frame_gains(c_x, float(model.rho))
    v_for = max(gains.speed * slow_down(d, size), min(gains.min_speed, gains.speed))
    r_e = gains.s1 * e * v_for * min(d, gains.d_extra) ** 2
    r_phi = gains.s2 * phi * v_for / math.exp(abs(t2) * d / t1)
    cone = CONE_SHARE * model.finger.static
    v_lat = lateral_limit(
        float(model.rho), cone, (cx, cy), (nx, ny), (ax, ay), v_for, r_e + r_phi, gains.max_slip_speed
    )
    vx, vy = rotate_xy(math.cos(theta), math.sin(theta), v_for * ax + v_lat * lx, v_for * ay + v_lat * ly)
    return Command(v_for, v_lat, np.array([vx, vy]), d, eta, e, phi, stop)


def lateral_limit(
    rho: float,
    cone: float,
    contact: tuple[float, float],
    normal: tuple[float, float],
    axis: tuple[float, float],
    v_for: float,
    v_lat: float,
    max_slip_speed: float,
) -> float:
    """``v_lat`` limited to ``LATERAL_RATIO v_for`` and to the friction cone (eq. 19) of friction
    ``cone`` (a safety share of the finger's), plus ``max_slip_speed`` of slip along the face
    (eq. 20). ``axis``: the pushing axis (frame O); the lateral direction is it turned by +90 deg."""
    limit = LATERAL_RATIO * v_for
    ax, ay = axis
    left_x, left_y, right_x, right_y = cone_edges(contact[0], contact[1], normal[0], normal[1], rho, cone)
    for ex, ey in ((left_x, left_y), (right_x, right_y)):
        forward, side = ex * ax + ey * ay, ey * ax - ex * ay
        if forward > 1e-12 and side * v_lat > 0.0:
            limit = min(limit, abs(side) / forward * v_for + max_slip_speed)
    return min(max(v_lat, -limit), limit)


def footprint_size(model: ObjectModel) -> tuple[float, float]:
    """The footprint's extent along the object frame's x and y (m), for :func:`slow_down`."""
    lo, hi = model.shape.vertices.min(axis=0), model.shape.vertices.max(axis=0)
    return (float(hi[0] - lo[0]), float(hi[1] - lo[1]))


class PushLaw(Protocol):
    """The pushing phase's feedback law: one command per fingertip sample while the finger pushes.

    A trial's ``controller: {law: package.module:Class}`` is constructed as ``Class(setup)`` (a
    :class:`~pushcli.robot.base.RobotSetup`); the pushing program keeps its pushing point,
    approach, start check and recovery, and calls ``command`` at every sample of the push.
    """

    def command(
        self,
        pose: tuple[float, float, float],
        goal: tuple[float, float, float],
        contact: tuple[float, float],
        normal: tuple[float, float],
    ) -> Command:
        """The fingertip velocity (table frame) for the believed object ``pose`` and the ``goal``
        (table frame), with the finger touching ``contact`` on the face of outward unit ``normal``
        (both object frame); ``stop`` not None ends the push."""
        ...


class PaperLaw:
    """Eq. 23 (:func:`push_command`) as a :class:`PushLaw`: the believed model, the trial's gains."""

    def __init__(self, setup: RobotSetup) -> None:
        self._model, self._gains = setup.model, setup.gains
        self._size = footprint_size(setup.model)

    def command(
        self,
        pose: tuple[float, float, float],
        goal: tuple[float, float, float],
        contact: tuple[float, float],
        normal: tuple[float, float],
    ) -> Command:
        """:func:`push_command` with the believed model, the gains and the footprint's size."""
        return push_command(self._model, pose, goal, contact, normal, self._gains, self._size)
