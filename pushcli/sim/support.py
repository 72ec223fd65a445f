"""The discretised support of an object on the table: points and the share of weight each carries.

This is the simulator's ground truth for table friction, and deliberately not the paper's
ellipsoid: each point gets its own Coulomb friction in :mod:`pushcli.sim.friction`, so the limit
surface the simulated object shows is the exact one of this pressure distribution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import GeometryError
from pushcli.model._linalg import matmul, matvec, solve
from pushcli.model.shapes import Shape, area_centroid

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Support:
    """Support points and their pressure weights.

    Parameters
    ----------
    points : ndarray, shape (n, 2)
        Cell centres in the object frame O (m).
    weights : ndarray, shape (n,)
        Fraction of the weight on each point; positive, summing to 1. Their weighted mean of
        ``points`` is the centre of pressure.
    """

    points: Array
    weights: Array

    @property
    def centre_of_pressure(self) -> Array:
        """Weighted mean of the points (m, frame O), shape (2,)."""
        return matvec(self.points.T, self.weights)


def _tilt(points: Array, base: Array, target: Array) -> Array:
    """Weights ``base * exp(g . r)``, normalised, whose weighted mean of ``points`` is ``target``.

    The exponential family stays positive for any target inside the convex hull of the points;
    ``g`` minimises the convex function ``log sum base exp(g . (r - target))`` (Newton's method).
    """
    lo, hi = points.min(axis=0), points.max(axis=0)
    if np.any(target <= lo) or np.any(target >= hi):
        raise GeometryError(
            f"the centre of pressure {target.tolist()} m is beyond the support points "
            f"(x {lo[0]:.4f}..{hi[0]:.4f}, y {lo[1]:.4f}..{hi[1]:.4f} m); "
            "use a finer sim.support_grid or a smaller com_offset"
        )
    rel = points - target
    g = np.zeros(2)
    for _ in range(50):
        exponent = matvec(rel, g)
        w = base * np.exp(exponent - np.max(exponent))
        w /= w.sum()
        mean = matvec(rel.T, w)
        if np.hypot(*mean) < 1e-13:
            break
        cov = matmul((rel * w[:, None]).T, rel) - np.outer(mean, mean)
        try:
            g -= solve(cov, mean)
        except np.linalg.LinAlgError:
            break
    else:
        raise GeometryError(f"cannot place the centre of pressure at {target.tolist()} m on this support")
    return np.asarray(w)


def _clip(cell: list[tuple[float, float]], vertices: Array) -> list[tuple[float, float]]:
    """Clip a convex cell by a convex counter-clockwise polygon (Sutherland-Hodgman)."""
    out = cell
    for a, b in zip(vertices, np.roll(vertices, -1, axis=0), strict=True):
        if not out:
            break
        ex, ey = b[0] - a[0], b[1] - a[1]

        def side(p: tuple[float, float], a: Array = a, ex: float = ex, ey: float = ey) -> float:
            return float(ex * (p[1] - a[1]) - ey * (p[0] - a[0]))

        clipped: list[tuple[float, float]] = []
        for k, p in enumerate(out):
            q = out[(k + 1) % len(out)]
            sp, sq = side(p), side(q)
            if sp >= 0.0:
                clipped.append(p)
            if sp * sq < 0.0:
                t = sp / (sp - sq)
                clipped.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
        out = clipped
    return out


def _area_centroid(poly: list[tuple[float, float]]) -> tuple[float, float, float]:
    if len(poly) < 3:
        return 0.0, 0.0, 0.0
    area, c = area_centroid(poly)
    if area <= 0.0:
        return 0.0, 0.0, 0.0
    return area, float(c[0]), float(c[1])


def support_grid(shape: Shape, grid: tuple[int, int], com_offset: ArrayLike = (0.0, 0.0)) -> Support:
    """Discretise a footprint into grid cells and give them a pressure with the right centre.

    Parameters
    ----------
    shape : Rectangle or Polygon
        The footprint in frame O.
    grid : (int, int)
        Cells along x and y over the footprint's bounding box. Each cell is clipped to the
        footprint: its support point is the centroid of the clipped part and its share of the
        weight is proportional to that part's area (times the pressure), so a polygon's support
        has the footprint's exact area and centroid.
    com_offset : array_like, shape (2,)
        Where the centre of pressure must be (m, frame O): below the centre of mass. Zero keeps
        the pressure uniform; otherwise it is tilted exponentially.

    Returns
    -------
    Support
    """
    nx, ny = grid
    if nx < 1 or ny < 1:
        raise GeometryError(f"support grid needs at least 1 x 1 cells, got {nx} x {ny}")
    vertices = shape.vertices
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    xs = np.linspace(lo[0], hi[0], nx + 1)
    ys = np.linspace(lo[1], hi[1], ny + 1)
    cells = []
    for i in range(nx):
        for j in range(ny):
            square = [(xs[i], ys[j]), (xs[i + 1], ys[j]), (xs[i + 1], ys[j + 1]), (xs[i], ys[j + 1])]
            area, cx, cy = _area_centroid(_clip(square, vertices))
            if area > 1e-12 * shape.area:
                cells.append((area, cx, cy))
    if len(cells) < 3:
        raise GeometryError(f"a {nx} x {ny} support grid gives {len(cells)} support points; use a finer grid")
    table = np.array(cells)
    points, area = table[:, 1:], table[:, 0] / table[:, 0].sum()
    target = np.asarray(com_offset, dtype=float)
    if np.allclose(matvec(points.T, area), target, atol=1e-12, rtol=0.0):
        return Support(points, area)
    return Support(points, _tilt(points, area, target))
