"""Planar rigid-body transforms (SE(2)).

A pose ``X_AB = [x, y, theta]`` is frame B expressed in frame A: B's origin at ``(x, y)`` of A,
B's x axis turned by ``theta`` (rad, counter-clockwise) from A's. Names read output-from-input,
so compositions cancel: ``X_AC = compose(X_AB, X_BC)``. A twist ``V_B = [vx, vy, omega]`` is a
velocity with its linear part expressed in frame B. Every function broadcasts over leading
batch dimensions.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import GeometryError
from pushcli.model._arrays import matrix, vector
from pushcli.model._ops import Ops

Array = NDArray[np.float64]


def _last_dim(name: str, value: ArrayLike, size: int) -> Array:
    array = np.asarray(value, dtype=float)
    if array.ndim == 0 or array.shape[-1] != size:
        raise GeometryError(f"{name} must have shape (..., {size}), got {array.shape}")
    return array


def wrap_angle(theta: ArrayLike) -> Array:
    """Wrap angles to the half-open interval [-pi, pi).

    Parameters
    ----------
    theta : array_like, any shape
        Angles (rad).

    Returns
    -------
    ndarray, same shape
        ``theta`` plus the multiple of 2 pi that brings it into [-pi, pi).
    """
    return np.asarray(wrap(np.asarray(theta, dtype=float)))


def wrap(theta: Any) -> Any:
    """:func:`wrap_angle` for a float or an array as it is (the formula)."""
    return (theta + math.pi) % (2.0 * math.pi) - math.pi


def rotate_xy(c: Any, s: Any, x: Any, y: Any) -> tuple[Any, Any]:
    """``R(theta) (x, y)`` with ``c, s = cos(theta), sin(theta)``, for floats or arrays (the formula
    of :func:`rotate`); ``rotate_xy(c, -s, ...)`` turns back."""
    return c * x - s * y, s * x + c * y


def integrate_twist(
    ops: Ops, x: Any, y: Any, theta: Any, vx: Any, vy: Any, omega: Any, dt: Any
) -> tuple[Any, Any, Any]:
    """The pose after moving ``dt`` with the twist ``(vx, vy, omega)`` (linear part in the table
    frame, of the frame's origin): eq. 17 integrated with the translation turned by half the
    step's rotation (the midpoint rule), the angle wrapped. Floats or arrays."""
    half = 0.5 * omega * dt
    dx, dy = rotate_xy(ops.cos(half), ops.sin(half), vx, vy)
    return x + dx * dt, y + dy * dt, wrap(theta + omega * dt)


def rotation(theta: ArrayLike) -> Array:
    """Return the rotation matrices ``R(theta)``.

    Parameters
    ----------
    theta : array_like, shape (...)
        Rotation angles (rad).

    Returns
    -------
    ndarray, shape (..., 2, 2)
        ``[[cos, -sin], [sin, cos]]``: turns a vector of frame B into frame A when
        ``theta`` is B's orientation in A.
    """
    theta = np.asarray(theta, dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    return matrix((c, -s), (s, c))


def rotate(theta: ArrayLike, v_B: ArrayLike) -> Array:
    """Express free vectors (velocities, forces) of frame B in frame A.

    Parameters
    ----------
    theta : array_like, shape (...)
        Orientation of B in A (rad).
    v_B : array_like, shape (..., 2)
        Vectors in frame B.

    Returns
    -------
    ndarray, shape (..., 2)
        The same vectors in frame A.
    """
    v_B = _last_dim("v_B", v_B, 2)
    theta = np.asarray(theta, dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    return vector(*rotate_xy(c, s, v_B[..., 0], v_B[..., 1]))


def compose(X_AB: ArrayLike, X_BC: ArrayLike) -> Array:
    """Compose two poses: ``X_AC = X_AB * X_BC``.

    Parameters
    ----------
    X_AB : array_like, shape (..., 3)
        Pose of B in A.
    X_BC : array_like, shape (..., 3)
        Pose of C in B.

    Returns
    -------
    ndarray, shape (..., 3)
        Pose of C in A, angle wrapped to [-pi, pi).
    """
    X_AB = _last_dim("X_AB", X_AB, 3)
    X_BC = _last_dim("X_BC", X_BC, 3)
    p = X_AB[..., :2] + rotate(X_AB[..., 2], X_BC[..., :2])
    theta = wrap_angle(X_AB[..., 2] + X_BC[..., 2])
    return np.concatenate([p, theta[..., None]], axis=-1)


def invert(X_AB: ArrayLike) -> Array:
    """Invert a pose: ``X_BA`` from ``X_AB``.

    Parameters
    ----------
    X_AB : array_like, shape (..., 3)
        Pose of B in A.

    Returns
    -------
    ndarray, shape (..., 3)
        Pose of A in B.
    """
    X_AB = _last_dim("X_AB", X_AB, 3)
    p = -rotate(-X_AB[..., 2], X_AB[..., :2])
    return np.concatenate([p, wrap_angle(-X_AB[..., 2])[..., None]], axis=-1)


def transform_points(X_AB: ArrayLike, p_B: ArrayLike) -> Array:
    """Map points of frame B into frame A.

    Parameters
    ----------
    X_AB : array_like, shape (..., 3)
        Pose of B in A.
    p_B : array_like, shape (..., 2)
        Points in B (m).

    Returns
    -------
    ndarray, shape (..., 2)
        The points in A (m).
    """
    X_AB = _last_dim("X_AB", X_AB, 3)
    return X_AB[..., :2] + rotate(X_AB[..., 2], p_B)


def rotate_twist(theta: ArrayLike, V_B: ArrayLike) -> Array:
    """Express a twist's linear part in another frame (same reference point).

    Parameters
    ----------
    theta : array_like, shape (...)
        Orientation of B in A (rad).
    V_B : array_like, shape (..., 3)
        Twist ``[vx, vy, omega]`` with ``(vx, vy)`` in B (m/s, rad/s).

    Returns
    -------
    ndarray, shape (..., 3)
        ``[R(theta) (vx, vy), omega]``: the block rotation of eq. (17).
    """
    V_B = _last_dim("V_B", V_B, 3)
    return np.concatenate([rotate(theta, V_B[..., :2]), V_B[..., 2:3]], axis=-1)


def to_frame(X_AB: ArrayLike, p_A: ArrayLike) -> Array:
    """Express points given in frame A in frame B, whose pose in A is ``X_AB``: ``p_B = X_AB^-1 p_A``.

    Parameters
    ----------
    X_AB : array_like, shape (..., 3)
        Pose of frame B in frame A (e.g. ``X_TO``, the object in the table frame).
    p_A : array_like, shape (..., 2)
        Points in frame A (m).

    Returns
    -------
    ndarray, shape (..., 2)
        The points in frame B (e.g. a fingertip in the object frame).
    """
    return transform_points(invert(X_AB), p_A)
