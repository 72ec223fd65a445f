"""Support shapes: the footprint an object stands on, in its own frame O.

Frame O has its origin at the footprint's centroid, which the paper's model takes as the centre
of mass and of friction (Sec. IV, assumption 5). Two shapes exist: a :class:`Rectangle` (the
paper's boxes) and a convex :class:`Polygon` (e.g. the MIT push dataset's hexagon). Both give
their corners counter-clockwise, faces with outward normals, the closest boundary point to a
query point, and where a round fingertip touches and along which normal (:func:`touch`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import GeometryError
from pushcli.model._ops import ArrayOps, Ops, ScalarOps

Array = NDArray[np.float64]

#: Below this distance (m) two footprint corners count as the same point.
_LENGTH_EPS = 1e-9


class Faces(NamedTuple):
    """The boundary faces of a shape, in frame O, counter-clockwise.

    Face ``i`` runs from corner ``i`` to corner ``i + 1``.
    """

    start: Array  # (n, 2) m
    end: Array  # (n, 2) m
    normal: Array  # (n, 2) outward unit normals
    length: Array  # (n,) m


class BoundaryPoint(NamedTuple):
    """Closest boundary point to a query point (arrays broadcast over the query's batch)."""

    point: Array  # (..., 2) m, frame O
    face: NDArray[np.intp]  # (...,) index of the face it lies on
    along: Array  # (...,) position along that face, 0 at its start corner, 1 at its end
    distance: Array  # (...,) m; signed: > 0 outside the shape, < 0 inside


def _faces_of(vertices: Array) -> Faces:
    start = vertices
    end = np.roll(vertices, -1, axis=0)
    edge = end - start
    length = np.hypot(edge[:, 0], edge[:, 1])
    normal = np.stack([edge[:, 1], -edge[:, 0]], axis=-1) / length[:, None]
    return Faces(start, end, normal, length)


def area_centroid(vertices: ArrayLike) -> tuple[float, Array]:
    """Signed area (m^2, > 0 counter-clockwise) and area centroid (m) of a polygon, by the shoelace
    formula.

    Parameters
    ----------
    vertices : array_like, shape (n, 2)
        Corners in order (m).

    Returns
    -------
    tuple
        The signed area and the centroid, shape (2,) (nan for a polygon of no area).
    """
    v = np.asarray(vertices, dtype=float)
    w = np.roll(v, -1, axis=0)
    cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
    area = 0.5 * float(cross.sum())
    with np.errstate(divide="ignore", invalid="ignore"):
        centroid = ((v + w) * cross[:, None]).sum(axis=0) / (6.0 * area)
    return area, np.asarray(centroid)


def _signed_area(vertices: Array) -> float:
    return area_centroid(vertices)[0]


def _cross(a: Array, b: Array) -> Array:
    return np.asarray(a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0])


def _segments_cross(p: Array, q: Array, r: Array, s: Array) -> bool:
    """Whether the closed segments pq and rs share a point."""

    def orient(a: Array, b: Array, c: Array) -> float:
        return float(_cross(b - a, c - a))

    def on_segment(a: Array, b: Array, c: Array) -> bool:
        return bool(np.all(np.minimum(a, b) - _LENGTH_EPS <= c) and np.all(c <= np.maximum(a, b) + _LENGTH_EPS))

    d1, d2, d3, d4 = orient(r, s, p), orient(r, s, q), orient(p, q, r), orient(p, q, s)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return True
    return any(
        abs(d) <= _LENGTH_EPS**2 and on_segment(a, b, c)
        for d, a, b, c in ((d1, r, s, p), (d2, r, s, q), (d3, p, q, r), (d4, p, q, s))
    )


def check_polygon(vertices: ArrayLike) -> Array:
    """Check that corners describe a simple, counter-clockwise, convex, non-degenerate polygon.

    Parameters
    ----------
    vertices : array_like, shape (n, 2)
        Corners (m), n >= 3.

    Returns
    -------
    ndarray, shape (n, 2)
        The corners as floats.

    Raises
    ------
    GeometryError
        Naming the first defect found: too few or non-finite corners, a repeated corner, two
        crossing edges, clockwise order, three collinear corners, or a reflex (concave) corner.
    """
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2:
        raise GeometryError(f"polygon corners must have shape (n, 2), got {v.shape}")
    n = len(v)
    if n < 3:
        raise GeometryError(f"a polygon needs at least 3 corners, got {n}")
    if not np.all(np.isfinite(v)):
        raise GeometryError("polygon corners must be finite numbers")
    edge_length = np.hypot(*(np.roll(v, -1, axis=0) - v).T)
    if np.any(edge_length <= _LENGTH_EPS):
        k = int(np.argmin(edge_length))
        raise GeometryError(f"degenerate polygon: corners {k} and {(k + 1) % n} are the same point {v[k].tolist()}")
    faces = _faces_of(v)
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue  # adjacent through the closing edge
            if _segments_cross(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]):
                raise GeometryError(f"self-intersecting polygon: edge {i}-{(i + 1) % n} crosses edge {j}-{(j + 1) % n}")
    area = _signed_area(v)
    if abs(area) <= _LENGTH_EPS**2:
        raise GeometryError("degenerate polygon: its corners enclose no area")
    if area <= 0.0:
        raise GeometryError(f"polygon corners must run counter-clockwise (signed area {area:.6g} m^2 <= 0)")
    edge = faces.end - faces.start
    turn = _cross(edge, np.roll(edge, -1, axis=0)) / (faces.length * np.roll(faces.length, -1))
    for k in range(n):
        corner = (k + 1) % n
        if abs(turn[k]) < 1e-9:
            raise GeometryError(
                f"degenerate polygon: corner {corner} {v[corner].tolist()} lies on the line of its neighbours"
            )
        if turn[k] < 0:
            raise GeometryError(
                f"polygon is not convex at corner {corner} {v[corner].tolist()}; pushcli models convex footprints"
            )
    return v


class _Shape:
    """Geometry shared by every support shape; subclasses provide :attr:`vertices`."""

    @property
    def vertices(self) -> Array:
        raise NotImplementedError

    @cached_property
    def faces(self) -> Faces:
        """The boundary faces, counter-clockwise, with outward normals."""
        return _faces_of(self.vertices)

    @property
    def area(self) -> float:
        """Footprint area (m^2), shoelace formula."""
        return _signed_area(self.vertices)

    @property
    def centroid(self) -> Array:
        """Area centroid (m, frame O), shape (2,)."""
        return area_centroid(self.vertices)[1]

    @property
    def radius(self) -> float:
        """Distance (m) from the origin of O to the farthest corner."""
        return float(np.max(np.hypot(self.vertices[:, 0], self.vertices[:, 1])))

    def contains(self, p_O: ArrayLike) -> NDArray[np.bool_]:
        """Whether points lie inside the footprint or on its boundary.

        Parameters
        ----------
        p_O : array_like, shape (..., 2)
            Points in frame O (m).

        Returns
        -------
        ndarray of bool, shape (...)
        """
        return np.asarray(self.closest_boundary_point(p_O).distance <= _LENGTH_EPS)

    @cached_property
    def face_table(self) -> tuple[FaceRow, ...]:
        """Per face, as Python floats (for :func:`closest_face`): start corner, edge vector, squared
        length, outward normal."""
        f = self.faces
        rows = []
        for (sx, sy), (ex, ey), (nx, ny) in zip(
            f.start.tolist(), (f.end - f.start).tolist(), f.normal.tolist(), strict=True
        ):
            rows.append(FaceRow(sx, sy, ex, ey, ex * ex + ey * ey, nx, ny))
        return tuple(rows)

    def closest_boundary_point(self, p_O: ArrayLike) -> BoundaryPoint:
        """Find the boundary point closest to each query point, and the face it lies on.

        Parameters
        ----------
        p_O : array_like, shape (..., 2)
            Query points in frame O (m), e.g. a fingertip centre.

        Returns
        -------
        BoundaryPoint
            Closest point, its face index and position along the face, and the signed distance
            (> 0 outside). At a corner the earlier face (lower index) wins ties.
        """
        p = np.asarray(p_O, dtype=float)
        if p.ndim == 0 or p.shape[-1] != 2:
            raise GeometryError(f"points must have shape (..., 2), got {p.shape}")
        if p.ndim == 1:  # one point: plain floats (the same arithmetic; numpy's per-call cost dominates)
            face, qx, qy, along, distance, _, _ = closest_face(ScalarOps, self.face_table, *p.tolist())
            return BoundaryPoint(
                np.array([qx, qy]), np.asarray(face, dtype=np.intp), np.asarray(along), np.asarray(distance)
            )
        face, qx, qy, along, distance, _, _ = closest_face(ArrayOps, self.face_table, p[..., 0], p[..., 1])
        shape = p.shape[:-1]
        point = np.empty((*shape, 2))
        point[..., 0], point[..., 1] = qx, qy
        return BoundaryPoint(
            point,
            np.broadcast_to(np.asarray(face, dtype=np.intp), shape).copy(),
            np.asarray(along, dtype=float),
            np.asarray(distance, dtype=float),
        )


class FaceRow(NamedTuple):
    """One face for the kernels, as floats: start corner, edge (end - start), |edge|^2, normal."""

    sx: float
    sy: float
    ex: float
    ey: float
    length2: float
    nx: float
    ny: float


#: Up to this many point-face pairs :func:`closest_face` takes every face at once (a few numpy
#: calls); above it, face by face (large temporaries cost more than the calls saved).
STACKED_MAX = 4096


def closest_face(ops: Ops, faces: tuple[FaceRow, ...], px: Any, py: Any) -> Closest:
    """The boundary point of a convex footprint closest to ``(px, py)`` (frame O), component-wise:
    floats with :class:`ScalarOps`, arrays with :class:`ArrayOps`.

    Outside means beyond some face's supporting line. At a corner the earlier face wins ties.
    """
    if ops is not ScalarOps and np.size(px) * len(faces) <= STACKED_MAX:
        return _closest_face_stacked(faces, px, py)
    scalar = ops is ScalarOps  # one point: plain comparisons instead of choices over arrays
    clip01, sqrt, where = ops.clip01, ops.sqrt, ops.where
    face: Any = 0
    for i, (sx, sy, ex, ey, length2, nx, ny) in enumerate(faces):
        # The face's point closest to the query, its distance, and the query's height above the
        # face's supporting line.
        rx, ry = px - sx, py - sy
        t = clip01((rx * ex + ry * ey) / length2)
        fx, fy = sx + t * ex, sy + t * ey
        dx, dy = px - fx, py - fy
        d = sqrt(dx * dx + dy * dy)
        h = rx * nx + ry * ny
        if i == 0:
            best, qx, qy, along, out, normal_x, normal_y = d, fx, fy, t, h, nx, ny
        elif scalar:
            if d < best:
                best, face, qx, qy, along, normal_x, normal_y = d, i, fx, fy, t, nx, ny
            if h > out:
                out = h
        else:
            closer = d < best
            best, face = where(closer, d, best), where(closer, i, face)
            qx, qy, along = where(closer, fx, qx), where(closer, fy, qy), where(closer, t, along)
            normal_x, normal_y = where(closer, nx, normal_x), where(closer, ny, normal_y)
            out = ops.maximum(out, h)
    return Closest(face, qx, qy, along, where(out > 0.0, best, -best), normal_x, normal_y)


def _closest_face_stacked(faces: tuple[FaceRow, ...], px: Any, py: Any) -> Closest:
    """:func:`closest_face` for small arrays: every face at once along a leading axis (a footprint
    of many faces, an ellipse's outline, costs one pass, not one per face; the fit's batch of a few
    dozen pushes runs 8 times faster on a 60-face ellipse). The arithmetic is the
    scalar loop's, element by element, and the first of equally close faces wins (``argmin``), so
    the bits are the same."""
    px, py = np.broadcast_arrays(np.asarray(px, dtype=float), np.asarray(py, dtype=float))
    rows = np.asarray(faces, dtype=float).reshape((len(faces), 7) + (1,) * px.ndim)
    sx, sy, ex, ey, length2, nx, ny = (rows[:, j] for j in range(7))
    rx, ry = px - sx, py - sy
    t = np.clip((rx * ex + ry * ey) / length2, 0.0, 1.0)
    fx, fy = sx + t * ex, sy + t * ey
    dx, dy = px - fx, py - fy
    d = np.sqrt(dx * dx + dy * dy)
    out = (rx * nx + ry * ny).max(axis=0)
    face = d.argmin(axis=0)

    def pick(a: Array) -> Array:
        full = np.broadcast_to(a, d.shape)
        return np.asarray(np.take_along_axis(full, face[np.newaxis], axis=0)[0], dtype=float)

    best = pick(d)
    return Closest(face, pick(fx), pick(fy), pick(t), np.where(out > 0.0, best, -best), pick(nx), pick(ny))


def loaded_face(ops: Ops, faces: tuple[FaceRow, ...], where: Closest, vx: Any, vy: Any) -> Closest:
    """The face a finger touches at a corner: where :func:`closest_face` found a corner, the face of
    the two meeting there that a finger moving at ``(vx, vy)`` (frame O) loads most (its inward
    normal most along the motion; on a tie the earlier face); elsewhere the closest face. The
    contact's normal beyond a corner is radial, not this face's: :func:`touch`.

    Components as :func:`closest_face`'s: floats with :class:`ScalarOps`, arrays with :class:`ArrayOps`.
    """
    n = len(faces)
    if ops is ScalarOps:
        if where.along == 0.0:
            other, along = (where.face - 1) % n, 1.0  # the corner ends the face before
        elif where.along == 1.0:
            other, along = (where.face + 1) % n, 0.0  # ... or starts the face after
        else:
            return where
        row = faces[other]
        if _load(row.nx, row.ny, vx, vy) > _load(where.nx, where.ny, vx, vy):
            return where._replace(face=other, along=along, nx=row.nx, ny=row.ny)
        return where
    face = np.asarray(where.face)
    at_start, at_end = where.along == 0.0, where.along == 1.0
    other = np.where(at_start, face - 1, face + 1) % n
    nx_all, ny_all = np.array([f.nx for f in faces]), np.array([f.ny for f in faces])
    other_nx, other_ny = nx_all[other], ny_all[other]
    switch = (at_start | at_end) & (_load(other_nx, other_ny, vx, vy) > _load(where.nx, where.ny, vx, vy))
    return Closest(
        np.where(switch, other, face),
        where.x,
        where.y,
        np.where(switch, np.where(at_start, 1.0, 0.0), where.along),
        where.distance,
        np.where(switch, other_nx, where.nx),
        np.where(switch, other_ny, where.ny),
    )


def touch(ops: Ops, faces: tuple[FaceRow, ...], px: Any, py: Any, vx: Any, vy: Any) -> Closest:
    """Where a round finger centred at ``(px, py)`` and moving at ``(vx, vy)`` (frame O) touches the
    footprint, and the contact normal: the one corner rule of the model, the predictor and
    ``pushcli model``.

    The contact is the boundary point closest to the centre (:func:`closest_face`). Its normal is
    the direction from that point to the centre, as for any disc against a polygon: on a face (the
    centre within the face's slab) the face's outward normal; beyond a corner (the closest point
    the corner itself, the centre outside the footprint) the radial direction (centre - corner) /
    |centre - corner|, which turns from one face's normal to the other's as the finger rounds the
    corner. A finger moving away along that normal has left the object. Only where the radial
    direction is undefined (the centre on the corner itself, or inside the footprint at a corner)
    does the face the motion loads most decide (:func:`loaded_face`). ``face`` and ``along`` name
    a corner's face by that same rule.

    Components as :func:`closest_face`'s: floats with :class:`ScalarOps`, arrays with :class:`ArrayOps`;
    both give the same bits.

    Returns
    -------
    Closest
        The contact point, the face, the signed distance of the centre (> 0 outside) and the
        contact's outward unit normal ``(nx, ny)``.
    """
    where = loaded_face(ops, faces, closest_face(ops, faces, px, py), vx, vy)
    if ops is ScalarOps:
        if where.distance > 0.0 and (where.along == 0.0 or where.along == 1.0):
            # distance is |centre - corner| here (closest_face's own root), so this is a unit vector.
            return where._replace(nx=(px - where.x) / where.distance, ny=(py - where.y) / where.distance)
        return where
    radial = ((where.along == 0.0) | (where.along == 1.0)) & (where.distance > 0.0)
    d = np.where(radial, where.distance, 1.0)  # no division by a face's distance (or zero) where unused
    return where._replace(
        nx=np.where(radial, (px - where.x) / d, where.nx), ny=np.where(radial, (py - where.y) / d, where.ny)
    )


def _load(nx: Any, ny: Any, vx: Any, vy: Any) -> Any:
    """How much a finger moving at ``(vx, vy)`` pushes into a face of outward normal ``(nx, ny)``."""
    return -(nx * vx + ny * vy)


class Closest(NamedTuple):
    """:func:`closest_face`'s answer, component-wise (floats, or arrays of the query's shape)."""

    face: Any  # index of the face
    x: Any  # the closest point, frame O (m)
    y: Any
    along: Any  # position along the face, 0 at its start corner, 1 at its end
    distance: Any  # m; signed: > 0 outside the shape
    nx: Any  # the face's outward unit normal (the contact's, radial beyond a corner, from touch)
    ny: Any


@dataclass(frozen=True, eq=True)
class Rectangle(_Shape):
    """A rectangular footprint centred on O, sides along O's axes (the paper's boxes).

    Parameters
    ----------
    size : tuple of float
        ``(l1, l2)``: side lengths along O's x and y axes (m), both > 0.
    """

    size: tuple[float, float]

    def __post_init__(self) -> None:
        l1, l2 = (float(s) for s in self.size)
        if not (np.isfinite(l1) and np.isfinite(l2) and l1 > 0 and l2 > 0):
            raise GeometryError(f"rectangle sides must be finite and > 0, got {list(self.size)}")
        object.__setattr__(self, "size", (l1, l2))

    @cached_property
    def vertices(self) -> Array:
        """Corners, counter-clockwise from (-l1/2, -l2/2); faces: 0 -y, 1 +x, 2 +y, 3 -x."""
        a, b = self.size[0] / 2.0, self.size[1] / 2.0
        return np.array([[-a, -b], [a, -b], [a, b], [-a, b]])

    @property
    def area(self) -> float:
        """Footprint area (m^2)."""
        return self.size[0] * self.size[1]


@dataclass(frozen=True, eq=True)
class Polygon(_Shape):
    """A convex polygonal footprint with corners given counter-clockwise in frame O.

    Parameters
    ----------
    points : tuple of (float, float)
        Corners (m), at least 3, convex, counter-clockwise, no repeats (see :func:`check_polygon`).
    """

    points: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        v = check_polygon(self.points)
        object.__setattr__(self, "points", tuple((float(x), float(y)) for x, y in v))

    @cached_property
    def vertices(self) -> Array:
        """Corners as an array, shape (n, 2)."""
        return np.array(self.points, dtype=float)


Shape = Rectangle | Polygon
