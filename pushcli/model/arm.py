"""Kinematics of a planar serial arm: forward kinematics, Jacobian and reachability.

The arm's base stands at pose ``X_TB`` in the table frame T; joint ``k`` turns link ``k`` by
``q[k]`` relative to link ``k - 1`` (the first relative to the base's x axis); the fingertip is
the end of the last link. The robot moves its fingertip by these kinematics (Sec. III: "inverse
/ forward kinematics of position, velocity and force").
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import GeometryError
from pushcli.model.se2 import to_frame, transform_points, wrap_angle
from pushcli.model.shapes import Shape

Array = NDArray[np.float64]

#: Links beyond the first two are scanned on a grid of absolute angles by :func:`reachable`;
#: more than this many links would make the scan too large.
MAX_LINKS = 4


@dataclass(frozen=True)
class ArmGeometry:
    """A planar serial arm.

    Parameters
    ----------
    base : tuple of float
        Base pose in the table frame ``(x, y, theta)`` (m, m, rad).
    links : tuple of float
        Link lengths (m), 2 to :data:`MAX_LINKS` of them, each > 0.
    joint_limits : tuple of (float, float)
        ``(lower, upper)`` per joint (rad), lower < upper.
    """

    base: tuple[float, float, float]
    links: tuple[float, ...]
    joint_limits: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        if not 2 <= len(self.links) <= MAX_LINKS:
            raise GeometryError(f"an arm needs 2 to {MAX_LINKS} links, got {len(self.links)}")
        if len(self.joint_limits) != len(self.links):
            raise GeometryError(
                f"need one joint limit per link: {len(self.links)} links, {len(self.joint_limits)} limits"
            )
        if any(not length > 0 for length in self.links):
            raise GeometryError(f"link lengths must be > 0 m, got {list(self.links)}")
        if any(not lo < hi for lo, hi in self.joint_limits):
            raise GeometryError(f"each joint limit needs lower < upper, got {[list(j) for j in self.joint_limits]}")

    @property
    def lower(self) -> Array:
        """Lower joint limits (rad), shape (n,)."""
        return np.array([lo for lo, _ in self.joint_limits])

    @property
    def upper(self) -> Array:
        """Upper joint limits (rad), shape (n,)."""
        return np.array([hi for _, hi in self.joint_limits])

    @cached_property
    def lengths(self) -> Array:
        """Link lengths as an array (m), shape (n,)."""
        return np.asarray(self.links, dtype=float)

    @property
    def reach(self) -> float:
        """Fully stretched length (m): no point farther from the base is reachable."""
        return float(sum(self.links))


def link_angles(arm: ArmGeometry, q: ArrayLike) -> Array:
    """Return each link's absolute angle in the table frame (rad), shape (..., n)."""
    return np.asarray(arm.base[2] + np.cumsum(np.asarray(q, dtype=float), axis=-1))


def _links(arm: ArmGeometry, q: ArrayLike) -> tuple[Array, Array]:
    """Each link as a vector in the table frame: ``l_k (cos phi_k, sin phi_k)``, x and y parts (..., n)."""
    phi = link_angles(arm, q)
    return arm.lengths * np.cos(phi), arm.lengths * np.sin(phi)


def link_points(arm: ArmGeometry, q: ArrayLike) -> Array:
    """Return the base, every joint and the fingertip in the table frame.

    Parameters
    ----------
    arm : ArmGeometry
    q : array_like, shape (..., n)
        Joint angles (rad).

    Returns
    -------
    ndarray, shape (..., n + 1, 2)
        Point 0 is the base, point ``n`` the fingertip (m, table frame).
    """
    lx, ly = _links(arm, q)
    zero = np.zeros((*lx.shape[:-1], 1))
    x = arm.base[0] + np.concatenate([zero, np.cumsum(lx, axis=-1)], axis=-1)
    y = arm.base[1] + np.concatenate([zero, np.cumsum(ly, axis=-1)], axis=-1)
    return np.stack([x, y], axis=-1)


def fingertip(arm: ArmGeometry, q: ArrayLike) -> Array:
    """Return the fingertip position in the table frame (m), shape (..., 2): forward kinematics."""
    q = np.asarray(q, dtype=float)
    if q.ndim == 1:  # one posture: plain floats (numpy's per-call cost dominates at n <= 4)
        lx, ly = _link_vectors(arm, q.tolist())
        x = y = 0.0
        for k in range(len(lx)):  # in order, as numpy's sum of so few
            x, y = x + lx[k], y + ly[k]
        return np.array([arm.base[0] + x, arm.base[1] + y])
    lxa, lya = _links(arm, q)
    return np.stack([arm.base[0] + lxa.sum(axis=-1), arm.base[1] + lya.sum(axis=-1)], axis=-1)


def _link_vectors(arm: ArmGeometry, q: list[float]) -> tuple[list[float], list[float]]:
    """:func:`_links` of one posture in plain floats: the same sums (of the joint angles, then the
    base's angle added) and the same products."""
    total, base = 0.0, arm.base[2]
    lx, ly = [], []
    for length, angle in zip(arm.links, q, strict=True):
        total += angle
        phi = base + total
        lx.append(length * math.cos(phi))
        ly.append(length * math.sin(phi))
    return lx, ly


def tip_and_jacobian(arm: ArmGeometry, q: ArrayLike) -> tuple[Array, Array]:
    """Return the fingertip position and its Jacobian in one pass.

    Parameters
    ----------
    arm : ArmGeometry
    q : array_like, shape (..., n)
        Joint angles (rad).

    Returns
    -------
    p_T : ndarray, shape (..., 2)
        Fingertip in the table frame (m): forward kinematics.
    J : ndarray, shape (..., 2, n)
        ``d p_T / d q`` (m/rad): joint j moves every link from j on.
    """
    q = np.asarray(q, dtype=float)
    if q.ndim == 1:  # one posture, the common case in a control loop: plain floats
        tip, jx, jy = tip_and_jacobian_of(arm, q.tolist())
        return np.array(tip), np.array([jx, jy])
    lxa, lya = _links(arm, q)
    # Joint j moves every link from j on: reverse cumulative sums; joint 0's sum is the tip.
    cx = np.cumsum(lxa[..., ::-1], axis=-1)[..., ::-1]
    cy = np.cumsum(lya[..., ::-1], axis=-1)[..., ::-1]
    p = np.stack([arm.base[0] + cx[..., 0], arm.base[1] + cy[..., 0]], axis=-1)
    return p, np.stack([-cy, cx], axis=-2)


def tip_and_jacobian_of(arm: ArmGeometry, q: list[float]) -> tuple[tuple[float, float], list[float], list[float]]:
    """:func:`tip_and_jacobian` of one posture in plain floats (numpy's per-call cost dominates at
    n <= 4): the fingertip ``(x, y)`` and the Jacobian's two rows (``d x / d q``, ``d y / d q``)."""
    lx, ly = _link_vectors(arm, q)
    n = len(lx)
    sx, sy = [0.0] * n, [0.0] * n
    x = y = 0.0
    for k in range(n - 1, -1, -1):  # joint j moves every link from j on
        x, y = x + lx[k], y + ly[k]
        sx[k], sy[k] = x, y
    return (arm.base[0] + sx[0], arm.base[1] + sy[0]), [-v for v in sy], sx


def jacobian(arm: ArmGeometry, q: ArrayLike) -> Array:
    """Return the fingertip Jacobian ``d p_T / d q`` (m/rad), shape (..., 2, n)."""
    return tip_and_jacobian(arm, q)[1]


def within_limits(arm: ArmGeometry, q: ArrayLike, tol: float = 0.0) -> NDArray[np.bool_]:
    """Whether joint angles lie inside the limits (all joints), shape (...)."""
    q = np.asarray(q, dtype=float)
    return np.asarray(np.all((q >= arm.lower - tol) & (q <= arm.upper + tol), axis=-1))


def _fit_limits(q: Array, lo: float, hi: float) -> tuple[Array, NDArray[np.bool_]]:
    """Shift angles by multiples of 2 pi into [lo, hi] where possible; return (q, ok)."""
    q = wrap_angle(q)
    best, ok = q, (q >= lo) & (q <= hi)
    for shift in (-2.0 * np.pi, 2.0 * np.pi):
        shifted = q + shift
        fits = ~ok & (shifted >= lo) & (shifted <= hi)
        best, ok = np.where(fits, shifted, best), ok | fits
    return best, ok


def reachable(arm: ArmGeometry, p_T: ArrayLike, angle_steps: int = 360) -> NDArray[np.bool_]:
    """Whether the fingertip can be placed at each point with every joint inside its limits.

    The first two joints are solved in closed form (both elbow branches); the absolute angles
    of further links are scanned on a grid of ``angle_steps`` values each, so a point counts
    as reachable when some grid posture reaches it exactly.

    Parameters
    ----------
    arm : ArmGeometry
    p_T : array_like, shape (..., 2)
        Points in the table frame (m).
    angle_steps : int
        Grid size per link beyond the second (360 is a 1 degree grid).

    Returns
    -------
    ndarray of bool, shape (...)
    """
    p = np.asarray(p_T, dtype=float)
    if p.ndim == 0 or p.shape[-1] != 2:
        raise GeometryError(f"points must have shape (..., 2), got {p.shape}")
    p_B = to_frame(np.asarray(arm.base, dtype=float), p).reshape(-1, 2)
    l1, l2 = arm.links[0], arm.links[1]
    extra = np.asarray(arm.links[2:])
    grid = np.linspace(-np.pi, np.pi, angle_steps, endpoint=False)
    # Absolute angles of the extra links, one row per posture: shape (K, n - 2).
    absolute = np.array(list(itertools.product(grid, repeat=len(extra)))) if len(extra) else np.zeros((1, 0))
    offset = (extra * np.stack([np.cos(absolute), np.sin(absolute)], axis=-1).swapaxes(-1, -2)).sum(-1)  # (K, 2)
    relative = np.diff(absolute, axis=1)  # joints 4.. relative to the previous link
    ok_relative = np.ones(len(absolute), dtype=bool)
    for k in range(relative.shape[1]):
        ok_relative &= _fit_limits(relative[:, k], *arm.joint_limits[k + 3])[1]
    result = np.zeros(len(p_B), dtype=bool)
    chunk = max(1, 2_000_000 // len(absolute))
    for start in range(0, len(p_B), chunk):
        wrist = p_B[start : start + chunk, None, :] - offset  # (P, K, 2)
        cos_q2 = (np.sum(wrist**2, axis=-1) - l1**2 - l2**2) / (2.0 * l1 * l2)
        feasible = (np.abs(cos_q2) <= 1.0) & ok_relative
        for sign in (1.0, -1.0):
            q2 = sign * np.arccos(np.clip(cos_q2, -1.0, 1.0))
            q1 = np.arctan2(wrist[..., 1], wrist[..., 0]) - np.arctan2(l2 * np.sin(q2), l1 + l2 * np.cos(q2))
            ok = feasible & _fit_limits(q1, *arm.joint_limits[0])[1] & _fit_limits(q2, *arm.joint_limits[1])[1]
            if len(extra):
                ok &= _fit_limits(absolute[:, 0] - q1 - q2, *arm.joint_limits[2])[1]
            result[start : start + chunk] |= ok.any(axis=-1)
    return result.reshape(p.shape[:-1])


def faces_reachable(arm: ArmGeometry, shape: Shape, pose: ArrayLike, radius: float) -> bool:
    """The arm reaches every face of the footprint at ``pose`` (table frame) from outside: a finger
    of ``radius`` just off each face's middle. A push may have to come from any side."""
    faces = shape.faces
    middles = 0.5 * (faces.start + faces.end) + faces.normal * (radius + 0.002)
    return bool(reachable(arm, transform_points(np.asarray(pose, dtype=float), middles)).all())
