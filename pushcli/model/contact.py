"""Finger-object contact: friction cone, velocity cone, stick or slip (paper eqs. 18-21).

A point finger touches a face with outward unit normal ``n`` (frame O). It can push along the
inward normal ``x_in = -n`` and, by friction, sideways up to ``mu`` times the normal force: the
friction cone (18). Through ``B`` (eq. 10a) that cone of forces maps to a cone of contact-point
velocities (19). A finger moving inside the velocity cone sticks and drives the object's point
with its own velocity; outside it, the finger slides, the force lies on the cone edge of that
side and the object's point moves along that edge's velocity; the difference is the slip (20).

"Left" and "right" are as seen from the finger looking into the object along ``x_in``: left is
``t_left = rot90(x_in)`` (counter-clockwise). ``SLIDE_LEFT`` means the finger slips towards
``t_left`` relative to the object.
"""

from __future__ import annotations

from enum import IntEnum
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import GeometryError
from pushcli.model._arrays import vector
from pushcli.model._arrays import xy as _xy
from pushcli.model._ops import ArrayOps, Ops, ScalarOps
from pushcli.model.kinematics import apply_B

Array = NDArray[np.float64]

#: Approach speeds (m/s) at or below this count as not pushing into the face.
_SPEED_EPS = 1e-12


class ContactState(IntEnum):
    """How the finger moves relative to the face it touches."""

    SEPARATE = 0  # not moving into the face: no push, the object does not move
    STICK = 1  # inside the velocity cone: v_c = v_finger (eq. 20 with zero slip)
    SLIDE_LEFT = 2  # beyond the left cone edge
    SLIDE_RIGHT = 3  # beyond the right cone edge


class ContactMotion(NamedTuple):
    """Result of :func:`finger_contact` (arrays broadcast over the batch)."""

    state: NDArray[np.intp]  # (...,) ContactState values
    v_C: Array  # (..., 2) velocity of the object's contact point, frame O (m/s)
    v_slide: Array  # (..., 2) finger velocity relative to that point, frame O (m/s), eq. (20)


def _dot(a: Array, b: Array) -> Array:
    return np.asarray(np.sum(a * b, axis=-1))


def contact_axes(n_O: ArrayLike) -> tuple[Array, Array]:
    """Return the inward normal and the finger's left tangent of a face.

    Parameters
    ----------
    n_O : array_like, shape (..., 2)
        Outward unit normal of the face, frame O.

    Returns
    -------
    x_in, t_left : ndarray, shape (..., 2)
        ``-n`` and ``-n`` turned by +90 degrees.
    """
    ix, iy, lx, ly = face_axes(*_xy("n_O", n_O))
    return vector(ix, iy), vector(lx, ly)


def face_axes(nx: Any, ny: Any) -> tuple[Any, Any, Any, Any]:
    """:func:`contact_axes` component-wise, for floats or arrays: ``x_in = -n`` and ``t_left``, ``x_in``
    turned by +90 degrees."""
    ix, iy = -nx, -ny
    return ix, iy, -iy, ix


def friction_cone_edges(n_O: ArrayLike, mu: ArrayLike) -> tuple[Array, Array]:
    """Return the extreme finger forces per unit normal force: ``[F_perp, +-mu F_perp]``. Eq. (18).

    Parameters
    ----------
    n_O : array_like, shape (..., 2)
        Outward unit normal of the touched face, frame O.
    mu : array_like, shape (...)
        Finger-object friction coefficient.

    Returns
    -------
    F_left, F_right : ndarray, shape (..., 2)
        ``x_in + mu t_left`` and ``x_in - mu t_left`` (N per N of normal force), frame O.
    """
    nx, ny = _xy("n_O", n_O)
    left_x, left_y, right_x, right_y = cone_forces(nx, ny, np.asarray(mu, dtype=float))
    return vector(left_x, left_y), vector(right_x, right_y)


def inside_friction_cone(F_C: ArrayLike, n_O: ArrayLike, mu: ArrayLike) -> NDArray[np.bool_]:
    """Whether a finger force lies inside the friction cone: ``|F_par| <= mu F_perp``. Eq. (18).

    Parameters
    ----------
    F_C : array_like, shape (..., 2)
        Force the finger applies to the object, frame O (N).
    n_O : array_like, shape (..., 2)
        Outward unit normal of the touched face, frame O.
    mu : array_like, shape (...)
        Finger-object friction coefficient.

    Returns
    -------
    ndarray of bool, shape (...)
        False also when the force does not press into the face.
    """
    F = np.asarray(F_C, dtype=float)
    x_in, t_left = contact_axes(n_O)
    normal = _dot(F, x_in)
    return np.asarray((normal > 0.0) & (np.abs(_dot(F, t_left)) <= np.asarray(mu, dtype=float) * normal))


def velocity_cone_edges(p_OC: ArrayLike, n_O: ArrayLike, rho: ArrayLike, mu: ArrayLike) -> tuple[Array, Array]:
    """Return the contact velocity directions at the friction cone's edges, ``B F_{max,min}``. Eq. (19).

    Parameters
    ----------
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).
    n_O : array_like, shape (..., 2)
        Outward unit normal of the touched face, frame O.
    rho : array_like, shape (...)
        ``m_max / f_max`` (m).
    mu : array_like, shape (...)
        Finger-object friction coefficient.

    Returns
    -------
    n_left, n_right : ndarray, shape (..., 2)
        Velocity directions (unnormalised) for the left and right cone edges, frame O.
    """
    cx, cy = _xy("p_OC", p_OC)
    nx, ny = _xy("n_O", n_O)
    left_x, left_y, right_x, right_y = cone_edges(
        cx, cy, nx, ny, np.asarray(rho, dtype=float), np.asarray(mu, dtype=float)
    )
    return vector(left_x, left_y), vector(right_x, right_y)


def cone_edges(cx: Any, cy: Any, nx: Any, ny: Any, rho: Any, mu: Any) -> tuple[Any, Any, Any, Any]:
    """:func:`velocity_cone_edges` component-wise, for floats or arrays: ``B (x_in +- mu t_left)``
    (eqs. 18-19), the left edge's ``(x, y)`` then the right's."""
    fl_x, fl_y, fr_x, fr_y = cone_forces(nx, ny, mu)
    left_x, left_y = apply_B(fl_x, fl_y, cx, cy, rho)
    right_x, right_y = apply_B(fr_x, fr_y, cx, cy, rho)
    return left_x, left_y, right_x, right_y


def cone_forces(nx: Any, ny: Any, mu: Any) -> tuple[Any, Any, Any, Any]:
    """:func:`friction_cone_edges` component-wise, for floats or arrays: ``x_in +- mu t_left``."""
    ix, iy, lx, ly = face_axes(nx, ny)
    return ix + mu * lx, iy + mu * ly, ix - mu * lx, iy - mu * ly


def scale_to_finger(n_C: ArrayLike, n_O: ArrayLike, v_F: ArrayLike) -> Array:
    """Scale a contact velocity direction so its normal part equals the finger's. Eq. (21).

    ``alpha = v_finger_perp / n_c_perp`` (21a), ``v_c = alpha n_c`` (21b): the object's contact
    point moves into the face exactly as fast as the finger.

    Parameters
    ----------
    n_C : array_like, shape (..., 2)
        Velocity direction at the contact (eq. 9 or 19), frame O.
    n_O : array_like, shape (..., 2)
        Outward unit normal of the touched face, frame O.
    v_F : array_like, shape (..., 2)
        Finger velocity, frame O (m/s).

    Returns
    -------
    ndarray, shape (..., 2)
        ``v_c`` (m/s); zero where ``n_c`` has no inward part.
    """
    ex, ey = _xy("n_C", n_C)
    nx, ny = _xy("n_O", n_O)
    vx, vy = _xy("v_F", v_F)
    return vector(*scaled_to_finger(ArrayOps, ex, ey, nx, ny, vx, vy))


def scaled_to_finger(ops: Ops, ex: Any, ey: Any, nx: Any, ny: Any, vx: Any, vy: Any) -> tuple[Any, Any]:
    """:func:`scale_to_finger` component-wise (eq. 21), for floats or arrays: the direction ``(ex, ey)``
    scaled so that its part along ``x_in = -n`` is the finger's; zero where it has none."""
    ix, iy, _, _ = face_axes(nx, ny)
    den = ex * ix + ey * iy
    safe = ops.fabs(den) > _SPEED_EPS
    alpha = ops.where(safe, (vx * ix + vy * iy) / ops.where(safe, den, 1.0), 0.0)
    return alpha * ex, alpha * ey


def finger_contact(
    p_OC: ArrayLike,
    n_O: ArrayLike,
    v_F: ArrayLike,
    rho: ArrayLike,
    mu_stick: ArrayLike,
    mu_slide: ArrayLike | None = None,
) -> ContactMotion:
    """Decide stick or slip for a finger moving at ``v_F`` on a face, and the resulting motion. Eqs. (19-20).

    Parameters
    ----------
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).
    n_O : array_like, shape (..., 2)
        Outward unit normal of the touched face, frame O.
    v_F : array_like, shape (..., 2)
        Finger velocity, frame O (m/s).
    rho : array_like, shape (...)
        ``m_max / f_max`` of the object (m).
    mu_stick : array_like, shape (...)
        Finger-object coefficient that decides whether the finger sticks (static).
    mu_slide : array_like, shape (...), optional
        Coefficient on the cone edge while sliding (kinetic); defaults to ``mu_stick``.

    Returns
    -------
    ContactMotion
        State, the velocity of the object's contact point (``v_F`` when sticking, the scaled
        edge of eq. 19 when sliding, zero when separating) and the slip velocity ``v_F - v_c``.
    """
    if mu_slide is not None and np.any(np.asarray(mu_slide) > np.asarray(mu_stick)):
        # A wider kinetic cone could put the edge velocity where only a pulling finger reaches.
        raise GeometryError(f"need mu_slide <= mu_stick, got {np.asarray(mu_slide)} and {np.asarray(mu_stick)}")
    cx, cy = _xy("p_OC", p_OC)
    nx, ny = _xy("n_O", n_O)
    vx, vy = _xy("v_F", v_F)
    rho_, stick = np.asarray(rho, dtype=float), np.asarray(mu_stick, dtype=float)
    slide = stick if mu_slide is None else np.asarray(mu_slide, dtype=float)
    state, v_cx, v_cy = contact_motion(ArrayOps, cx, cy, nx, ny, vx, vy, rho_, stick, slide)
    shape = np.broadcast_shapes(*(np.shape(a) for a in (state, v_cx, v_cy, vx, vy)))
    v_C, v_slide = np.empty((*shape, 2)), np.empty((*shape, 2))
    v_C[..., 0], v_C[..., 1] = v_cx, v_cy
    pushing = np.broadcast_to(state != ContactState.SEPARATE, shape)
    v_slide[..., 0] = np.where(pushing, vx - v_cx, 0.0)
    v_slide[..., 1] = np.where(pushing, vy - v_cy, 0.0)
    return ContactMotion(np.broadcast_to(state, shape).astype(np.intp), v_C, v_slide)


def contact_motion(
    ops: Ops, cx: Any, cy: Any, nx: Any, ny: Any, vx: Any, vy: Any, rho: Any, mu_stick: Any, mu_slide: Any
) -> tuple[Any, Any, Any]:
    """:func:`finger_contact` component-wise, for floats (:class:`ScalarOps`) or arrays
    (:class:`ArrayOps`): the state (a :class:`ContactState` value) and the object's contact-point
    velocity ``(v_cx, v_cy)`` for a finger at ``(cx, cy)`` on the face of outward normal
    ``(nx, ny)``, moving at ``(vx, vy)`` (frame O). ``mu_slide <= mu_stick`` is the caller's to
    check."""
    ix, iy, _, _ = face_axes(nx, ny)  # x_in
    # The friction cone's edges (eq. 18) as velocities (eq. 19), and the velocity the inward normal
    # force causes, which lies inside the cone. Angles are measured from it: plain cross products
    # with the edges would misjudge the side when one edge points out of the face (high friction
    # near a corner); B keeps angular order, so these angles order the finger velocity against the
    # edges exactly as the force it would need orders against the friction cone.
    mx, my = apply_B(ix, iy, cx, cy, rho)
    left_x, left_y, right_x, right_y = cone_edges(cx, cy, nx, ny, rho, mu_stick)
    atan2 = ops.atan2
    heading = atan2(mx * vy - my * vx, mx * vx + my * vy)
    inward = vx * ix + vy * iy
    pushing = inward > _SPEED_EPS
    if ops is ScalarOps:  # one finger: decide with ifs, and compute the sliding edge only when sliding
        if not pushing:
            return ContactState.SEPARATE, 0.0, 0.0
        if heading > atan2(mx * left_y - my * left_x, mx * left_x + my * left_y):
            state, beyond_left = ContactState.SLIDE_LEFT, True
        elif heading < atan2(mx * right_y - my * right_x, mx * right_x + my * right_y):
            state, beyond_left = ContactState.SLIDE_RIGHT, False
        else:
            return ContactState.STICK, vx, vy
        sliding = True
    else:
        beyond_left = ops.both(pushing, heading > atan2(mx * left_y - my * left_x, mx * left_x + my * left_y))
        beyond_right = ops.both(pushing, heading < atan2(mx * right_y - my * right_x, mx * right_x + my * right_y))
        sliding = ops.either(beyond_left, beyond_right)
        state = ops.where(
            ops.negate(pushing),
            ContactState.SEPARATE,
            ops.where(
                beyond_left,
                ContactState.SLIDE_LEFT,
                ops.where(beyond_right, ContactState.SLIDE_RIGHT, ContactState.STICK),
            ),
        )
    # Sliding: the kinetic cone's edge on that side (eq. 19), scaled to the finger's inward speed (eq. 21).
    left_x, left_y, right_x, right_y = cone_edges(cx, cy, nx, ny, rho, mu_slide)
    edge_x, edge_y = ops.where(beyond_left, left_x, right_x), ops.where(beyond_left, left_y, right_y)
    slide_x, slide_y = scaled_to_finger(ops, edge_x, edge_y, nx, ny, vx, vy)
    v_cx = ops.where(sliding, slide_x, ops.where(pushing, vx, 0.0))
    v_cy = ops.where(sliding, slide_y, ops.where(pushing, vy, 0.0))
    return state, v_cx, v_cy
