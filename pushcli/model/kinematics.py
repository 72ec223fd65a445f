"""Pushing kinematics: from the contact-point velocity to the object's twist (paper eqs. 6-17, 22).

All quantities are in the object frame O (origin at the centre of friction) unless a name says
otherwise. ``rho = m_max / f_max`` (m) is the only object parameter the motion depends on: the
friction coefficient and the normal force cancel (end of Sec. IV). With the finger sticking at
``c`` and moving at ``v_c``, the object moves with ``V_O = M v_c`` (16), and ``D M = I`` (14d):
the object's contact point moves exactly as the finger does.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.model._arrays import matrix, vector
from pushcli.model._arrays import xy as _xy
from pushcli.model._linalg import matvec
from pushcli.model.se2 import rotate_twist

Array = NDArray[np.float64]


def C_matrix(p_OC: ArrayLike) -> Array:
    """Return ``C``, mapping a contact force to the wrench at the centre of friction. Eq. (6).

    Parameters
    ----------
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).

    Returns
    -------
    ndarray, shape (..., 3, 2)
        ``[[1, 0], [0, 1], [-c_y, c_x]]``: a point finger applies no torque (eq. 5).
    """
    cx, cy = _xy("p_OC", p_OC)
    one, zero = np.ones_like(cx), np.zeros_like(cx)
    return matrix((one, zero), (zero, one), (-cy, cx))


def contact_wrench(F_C: ArrayLike, p_OC: ArrayLike) -> Array:
    """Return the wrench ``F_o = C F_c`` that a finger force applies at the centre. Eqs. (4-6).

    Parameters
    ----------
    F_C : array_like, shape (..., 2)
        Force at the contact, frame O (N).
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).

    Returns
    -------
    ndarray, shape (..., 3)
        ``[Fx, Fy, c_x Fy - c_y Fx]`` (N, N, N m).
    """
    fx, fy = _xy("F_C", F_C)
    cx, cy = _xy("p_OC", p_OC)
    return vector(fx, fy, contact_moment(fx, fy, cx, cy))


def contact_moment(fx: Any, fy: Any, cx: Any, cy: Any) -> Any:
    """The moment of the force ``(fx, fy)`` at ``(cx, cy)`` about the centre, ``c_x F_y - c_y F_x``
    (the last row of ``C``, eq. 6), for floats or arrays."""
    return cx * fy - cy * fx


def B_matrix(p_OC: ArrayLike, rho: ArrayLike) -> Array:
    """Return ``B``, mapping a contact force to the contact velocity direction ``n_c``. Eq. (10a).

    ``B`` is the gradient of the limit surface moved to the contact point (eqs. 8-9); it is
    symmetric positive definite, so it keeps the angular order of force directions.

    Parameters
    ----------
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).
    rho : array_like, shape (...)
        ``m_max / f_max`` (m).

    Returns
    -------
    ndarray, shape (..., 2, 2)
        ``2 [[rho^2 + c_y^2, -c_x c_y], [-c_x c_y, rho^2 + c_x^2]]``.
    """
    cx, cy = _xy("p_OC", p_OC)
    r = np.asarray(rho, dtype=float)
    first, second = apply_B(1.0, 0.0, cx, cy, r), apply_B(0.0, 1.0, cx, cy, r)  # B's columns
    return matrix((first[0], second[0]), (first[1], second[1]))


def apply_B(fx: Any, fy: Any, cx: Any, cy: Any, rho: Any) -> tuple[Any, Any]:
    """``n_c = B F_c`` (eqs. 9, 10a) component-wise, for floats or arrays: the formula of ``B``.

    ``B = 2 [[rho^2 + c_y^2, -c_x c_y], [-c_x c_y, rho^2 + c_x^2]]`` at the contact ``(cx, cy)``
    (frame O, m) applied to the force ``(fx, fy)``.
    """
    r2 = rho * rho
    off = -2.0 * cx * cy
    return 2.0 * (r2 + cy * cy) * fx + off * fy, off * fx + 2.0 * (r2 + cx * cx) * fy


def D_matrix(p_OC: ArrayLike) -> Array:
    """Return ``D``, mapping the object twist to the velocity of the contact point. Eq. (12).

    Parameters
    ----------
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).

    Returns
    -------
    ndarray, shape (..., 2, 3)
        ``[[1, 0, -c_y], [0, 1, c_x]]`` (eq. 11: ``v_c = v_o + omega x c``).
    """
    cx, cy = _xy("p_OC", p_OC)
    one, zero = np.ones_like(cx), np.zeros_like(cx)
    return matrix((one, zero, -cy), (zero, one, cx))


def M_matrix(p_OC: ArrayLike, rho: ArrayLike) -> Array:
    """Return ``M``, mapping the contact velocity to the object twist: ``V_O = M v_c``. Eq. (16).

    ``M = m_max^2 A C B^-1``. With ``m_max^2 A = 2 diag(rho^2, rho^2, 1)`` and
    ``det(B / 2) = rho^2 (rho^2 + c_x^2 + c_y^2)`` this is, in closed form,
    ``M = [[rho^2 + c_x^2, c_x c_y], [c_x c_y, rho^2 + c_y^2], [-c_y, c_x]] / (rho^2 + |c|^2)``.

    Parameters
    ----------
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).
    rho : array_like, shape (...)
        ``m_max / f_max`` (m), > 0.

    Returns
    -------
    ndarray, shape (..., 3, 2)
    """
    cx, cy = _xy("p_OC", p_OC)
    r = np.asarray(rho, dtype=float)
    first, second = apply_M(1.0, 0.0, cx, cy, r), apply_M(0.0, 1.0, cx, cy, r)  # M's columns
    return matrix((first[0], second[0]), (first[1], second[1]), (first[2], second[2]))


def apply_M(vx: Any, vy: Any, cx: Any, cy: Any, rho: Any) -> tuple[Any, Any, Any]:
    """``V_O = M v_c`` (eq. 16) component-wise, for floats or arrays: the formula of ``M``.

    ``M = [[rho^2 + c_x^2, c_x c_y], [c_x c_y, rho^2 + c_y^2], [-c_y, c_x]] / (rho^2 + |c|^2)`` at
    the contact ``(cx, cy)`` (frame O, m) applied to its velocity ``(vx, vy)``; returns the twist
    ``(vx, vy, omega)`` of the centre of friction.
    """
    r2 = rho * rho
    den = r2 + cx * cx + cy * cy
    off = cx * cy
    return ((r2 + cx * cx) * vx + off * vy) / den, (off * vx + (r2 + cy * cy) * vy) / den, (cx * vy - cy * vx) / den


def object_twist(p_OC: ArrayLike, v_C: ArrayLike, rho: ArrayLike) -> Array:
    """Return the object's twist when the contact point moves at ``v_c``. Eq. (16).

    Parameters
    ----------
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).
    v_C : array_like, shape (..., 2)
        Velocity of the object's contact point, frame O (m/s): the finger velocity when it
        sticks, the cone edge of eq. (19) when it slides.
    rho : array_like, shape (...)
        ``m_max / f_max`` (m).

    Returns
    -------
    ndarray, shape (..., 3)
        ``V_O = [vx, vy, omega]`` of the centre of friction, frame O (m/s, rad/s).
    """
    vx, vy = _xy("v_C", v_C)
    cx, cy = _xy("p_OC", p_OC)
    return vector(*apply_M(vx, vy, cx, cy, np.asarray(rho, dtype=float)))


def table_twist(theta_TO: ArrayLike, V_O: ArrayLike) -> Array:
    """Express the object twist in the table frame: ``V_T = R(theta) V_O``. Eq. (17).

    Parameters
    ----------
    theta_TO : array_like, shape (...)
        Object orientation in the table frame (rad).
    V_O : array_like, shape (..., 3)
        Object twist with its linear part in frame O.

    Returns
    -------
    ndarray, shape (..., 3)
        The twist with its linear part in the table frame (m/s, rad/s).
    """
    return rotate_twist(theta_TO, V_O)


def contact_point_velocity(V_O: ArrayLike, p_OC: ArrayLike) -> Array:
    """Return the velocity of the object's point ``c``: ``v_c = D V_O``. Eqs. (11-12).

    Parameters
    ----------
    V_O : array_like, shape (..., 3)
        Object twist, frame O (m/s, rad/s).
    p_OC : array_like, shape (..., 2)
        Point of the object, frame O (m).

    Returns
    -------
    ndarray, shape (..., 2)
        Velocity of that point, frame O (m/s).
    """
    return matvec(D_matrix(p_OC), V_O)


def velocity_direction(F_C: ArrayLike, p_OC: ArrayLike, rho: ArrayLike) -> Array:
    """Return the contact velocity direction ``n_c = B F_c`` that a finger force causes. Eq. (9).

    Parameters
    ----------
    F_C : array_like, shape (..., 2)
        Force applied at the contact, frame O (N).
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).
    rho : array_like, shape (...)
        ``m_max / f_max`` (m).

    Returns
    -------
    ndarray, shape (..., 2)
        ``n_c`` (not normalised; scale it with eq. 21).
    """
    fx, fy = _xy("F_C", F_C)
    cx, cy = _xy("p_OC", p_OC)
    return vector(*apply_B(fx, fy, cx, cy, np.asarray(rho, dtype=float)))


def pushing_frame_gains(c_x: ArrayLike, rho: ArrayLike) -> tuple[Array, Array]:
    """Return ``t1``, ``t2`` of the simplified model in the pushing frame of Fig. 9. Eq. (22b).

    In a frame turned so that the contact lies on its x axis at ``(c_x, 0)``, eq. (16) becomes
    ``M = [[1, 0], [0, t1], [0, t2]]`` (22a): forward speed moves the object straight, lateral
    speed ``v_lat`` moves it sideways by ``t1 v_lat`` and turns it at ``t2 v_lat``.

    Parameters
    ----------
    c_x : array_like
        Contact coordinate along the pushing frame's x axis (m); < 0 behind the centre.
    rho : array_like
        ``m_max / f_max`` (m).

    Returns
    -------
    t1 : ndarray
        ``1 / (1 + c_x^2 / rho^2)`` (dimensionless, in (0, 1]).
    t2 : ndarray
        ``c_x / (rho^2 + c_x^2)`` (1/m); same sign as ``c_x``.
    """
    t1, t2 = frame_gains(np.asarray(c_x, dtype=float), np.asarray(rho, dtype=float))
    return np.asarray(t1), np.asarray(t2)


def frame_gains(c_x: Any, rho: Any) -> tuple[Any, Any]:
    """:func:`pushing_frame_gains` for floats or arrays as they are (the formula)."""
    r2 = rho * rho
    return 1.0 / (1.0 + c_x * c_x / r2), c_x / (r2 + c_x * c_x)
