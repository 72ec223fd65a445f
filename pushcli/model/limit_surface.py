"""The ellipsoidal limit surface of a sliding object (paper Sec. IV, eqs. 1-3 and 8).

With uniform pressure ``p = f_n / A`` over the support and Coulomb friction ``mu``, the largest
friction force is ``f_max = mu f_n`` (2b) and the largest friction moment about the centre of
friction is ``m_max = mu f_n <|r|>``, where ``<|r|>`` is the mean distance of the support from
that centre. The paper approximates the limit surface by the ellipsoid (1c) with those semi-axes.
Only the ratio ``m_max / f_max`` (a length) shapes how the object moves; ``mu f_n`` only sets
when it starts and stops (end of Sec. IV).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import GeometryError
from pushcli.model._arrays import vector
from pushcli.model.kinematics import contact_moment, contact_wrench
from pushcli.model.shapes import Polygon, Rectangle, Shape

Array = NDArray[np.float64]

#: Standard gravity (m/s^2), ISO 80000-3; the normal force of an object on a level table is m g.
GRAVITY = 9.80665


def normal_force(mass: ArrayLike) -> Array:
    """Return the table's normal force on a resting object, ``f_n = m g`` (N) (Sec. IV, eq. 2)."""
    f_n: Array = np.asarray(mass, dtype=float) * GRAVITY
    return f_n


def f_max(mu: ArrayLike, f_n: ArrayLike) -> Array:
    """Return the largest friction force, ``f_max = mu f_n`` (N). Eq. (2b).

    Parameters
    ----------
    mu : array_like
        Object-table friction coefficient (static to test starting, kinetic while sliding).
    f_n : array_like
        Normal force (N).
    """
    return np.asarray(np.asarray(mu, dtype=float) * np.asarray(f_n, dtype=float))


def rectangle_mean_distance(size: ArrayLike) -> Array:
    """Return the mean distance of a rectangle's points from its centre (m).

    This is the bracket of eq. (2a) divided by ``12 l1 l2``, the paper's printed ``l1 l2^2``
    corrected (docs/model.md#eq-2a): for a unit square ``(sqrt(2) + asinh(1)) / 6 = 0.38260``.

    Parameters
    ----------
    size : array_like, shape (..., 2)
        Side lengths ``(l1, l2)`` (m).
    """
    size = np.asarray(size, dtype=float)
    l1, l2 = size[..., 0], size[..., 1]
    bracket = l2**3 * np.arcsinh(l1 / l2) + l1**3 * np.arcsinh(l2 / l1) + 2.0 * l1 * l2 * np.hypot(l1, l2)
    return np.asarray(bracket / (12.0 * l1 * l2))


def polygon_mean_distance(vertices: ArrayLike, about: ArrayLike = (0.0, 0.0)) -> float:
    """Return the mean distance of a polygon's points from a reference point (m).

    The integral of ``|r|`` over the polygon is split into the signed triangles (``about``,
    corner i, corner i+1) of a fan; in polar coordinates each is exactly
    ``[h s sqrt(h^2 + s^2) + h^3 asinh(s / h)] / 6`` between the end points of the edge, with
    ``h`` the distance of ``about`` from the edge's line and ``s`` the position along that line
    measured from the foot of the perpendicular. So the result is exact to rounding; it is the
    polygon counterpart of eq. (2a).

    Parameters
    ----------
    vertices : array_like, shape (n, 2)
        Corners, counter-clockwise (m).
    about : array_like, shape (2,)
        Reference point (m), usually the centre of friction.
    """
    v = np.asarray(vertices, dtype=float) - np.asarray(about, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise GeometryError(f"polygon corners must have shape (n >= 3, 2), got {v.shape}")
    a, b = v, np.roll(v, -1, axis=0)
    edge = b - a
    length = np.hypot(edge[:, 0], edge[:, 1])
    u = edge / length[:, None]
    h_signed = a[:, 0] * u[:, 1] - a[:, 1] * u[:, 0]
    h = np.abs(h_signed)
    s_a = np.sum(a * u, axis=1)
    s_b = s_a + length

    def primitive(s: Array) -> Array:
        with np.errstate(divide="ignore", invalid="ignore"):
            value = (h * s * np.hypot(h, s) + h**3 * np.arcsinh(s / h)) / 6.0
        return np.where(h > 0.0, value, 0.0)

    integral = float(np.sum(np.sign(h_signed) * (primitive(s_b) - primitive(s_a))))
    area = 0.5 * float(np.sum(a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1]))
    return integral / area


def mean_distance(shape: Shape, about: ArrayLike = (0.0, 0.0)) -> float:
    """Return the mean distance of a support shape's points from a point of frame O (m).

    ``m_max = mu f_n * mean_distance(shape, centre of friction)`` for uniform pressure (eq. 2a and
    its polygon form). ``about`` defaults to the origin of O.
    """
    centre = np.asarray(about, dtype=float)
    if isinstance(shape, Rectangle) and not centre.any():
        return float(rectangle_mean_distance(shape.size))
    if isinstance(shape, Rectangle | Polygon):
        return polygon_mean_distance(shape.vertices, centre)
    raise GeometryError(f"unknown support shape {type(shape).__name__}")


def m_max(mu: ArrayLike, f_n: ArrayLike, shape: Shape, about: ArrayLike = (0.0, 0.0)) -> Array:
    """Return the largest friction moment about the centre of friction (N m). Eq. (2a), corrected.

    Parameters
    ----------
    mu : array_like
        Object-table friction coefficient.
    f_n : array_like
        Normal force (N), spread uniformly over the support.
    shape : Rectangle or Polygon
        The support, in frame O.
    about : array_like, shape (2,)
        The centre of friction in frame O (m); by default its origin.
    """
    return f_max(mu, f_n) * mean_distance(shape, about)


def ellipsoid(F_O: ArrayLike, f_max: ArrayLike, m_max: ArrayLike) -> Array:
    """Evaluate the ellipsoidal limit surface ``Fx^2/f_max^2 + Fy^2/f_max^2 + M^2/m_max^2``. Eq. (1c).

    A value of 1 lies on the limit surface; below 1 friction holds the object, above it cannot.

    Parameters
    ----------
    F_O : array_like, shape (..., 3)
        Wrench ``[Fx, Fy, M]`` at the centre of friction, frame O (N, N m).
    f_max, m_max : array_like, shape (...)
        Semi-axes (N, N m).
    """
    F_O = np.asarray(F_O, dtype=float)
    if F_O.ndim == 0 or F_O.shape[-1] != 3:
        raise GeometryError(f"wrench must have shape (..., 3), got {F_O.shape}")
    return np.asarray(
        ellipsoid_value(
            F_O[..., 0], F_O[..., 1], F_O[..., 2], np.asarray(f_max, dtype=float), np.asarray(m_max, dtype=float)
        )
    )


def ellipsoid_value(fx: Any, fy: Any, moment: Any, f_max: Any, m_max: Any) -> Any:
    """Eq. (1c) component-wise, for floats or arrays: ``(fx^2 + fy^2) / f_max^2 + M^2 / m_max^2``."""
    return (fx * fx + fy * fy) / (f_max * f_max) + moment * moment / (m_max * m_max)


def ratio_at(fx: Any, fy: Any, cx: Any, cy: Any, f_max: Any, m_max: Any) -> Any:
    """:func:`start_stop_ratio` component-wise, for floats or arrays: the force ``(fx, fy)`` at the
    contact ``(cx, cy)`` (frame O)."""
    return ellipsoid_value(fx, fy, contact_moment(fx, fy, cx, cy), f_max, m_max)


def ellipsoid_normal(F_O: ArrayLike, f_max: ArrayLike, m_max: ArrayLike) -> Array:
    """Return the gradient of the ellipsoid (1c), ``n_o = A F_o``: the twist direction. Eq. (3a-3b).

    Parameters
    ----------
    F_O : array_like, shape (..., 3)
        Wrench at the centre of friction, frame O (N, N m).
    f_max, m_max : array_like, shape (...)
        Semi-axes (N, N m).

    Returns
    -------
    ndarray, shape (..., 3)
        ``[2 Fx / f_max^2, 2 Fy / f_max^2, 2 M / m_max^2]`` (not normalised).
    """
    F_O = np.asarray(F_O, dtype=float)
    f2 = np.asarray(f_max, dtype=float) ** 2
    m2 = np.asarray(m_max, dtype=float) ** 2
    return vector(2.0 * F_O[..., 0] / f2, 2.0 * F_O[..., 1] / f2, 2.0 * F_O[..., 2] / m2)


def start_stop_ratio(F_C: ArrayLike, p_OC: ArrayLike, f_max: ArrayLike, m_max: ArrayLike) -> Array:
    """Return how far a finger force is from moving the object: eq. (8) divided by ``m_max^2``.

    The force ``F_C`` at contact point ``c`` applies the wrench ``F_o = C F_c`` (eq. 6) at the
    centre of friction; the ratio is the ellipsoid (1c) at that wrench, which is eq. (8)'s right
    side over its left side. Above 1 (with the static ``f_max``, ``m_max``) a resting object
    starts to slide; below 1 (with the kinetic ones) a sliding object stops (Sec. IV, end).

    Parameters
    ----------
    F_C : array_like, shape (..., 2)
        Force applied at the contact, frame O (N).
    p_OC : array_like, shape (..., 2)
        Contact point, frame O (m).
    f_max, m_max : array_like, shape (...)
        Semi-axes for the coefficient in question (N, N m).
    """
    return ellipsoid(contact_wrench(F_C, p_OC), f_max, m_max)
