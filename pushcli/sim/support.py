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
from pushcli.model.shapes import Shape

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
        return np.asarray(self.weights @ self.points)


def _tilt(points: Array, base: Array, target: Array) -> Array:
    """Weights ``base * exp(g . r)``, normalised, whose weighted mean of ``points`` is ``target``.

    The exponential family stays positive for any target inside the convex hull of the points;
    ``g`` minimises the convex function ``log sum base exp(g . (r - target))`` (Newton's method).
    """
    rel = points - target
    g = np.zeros(2)
    for _ in range(50):
        w = base * np.exp(rel @ g - np.max(rel @ g))
        w /= w.sum()
        mean = w @ rel
        if np.hypot(*mean) < 1e-13:
            break
        cov = (rel * w[:, None]).T @ rel - np.outer(mean, mean)
        g -= np.linalg.solve(cov, mean)
    else:
        raise GeometryError(f"cannot place the centre of pressure at {target.tolist()} m on this support")
    return np.asarray(w)


def support_grid(shape: Shape, grid: tuple[int, int], com_offset: ArrayLike = (0.0, 0.0)) -> Support:
    """Discretise a footprint into grid cells and give them a pressure with the right centre.

    Parameters
    ----------
    shape : Rectangle or Polygon
        The footprint in frame O.
    grid : (int, int)
        Cells along x and y over the footprint's bounding box; a polygon keeps the cells whose
        centre lies inside it.
    com_offset : array_like, shape (2,)
        Where the centre of pressure must be (m, frame O): below the centre of mass. Zero gives
        a uniform pressure on a symmetric grid; otherwise the pressure is tilted exponentially.

    Returns
    -------
    Support
    """
    nx, ny = grid
    if nx < 1 or ny < 1:
        raise GeometryError(f"support grid needs at least 1 x 1 cells, got {nx} x {ny}")
    lo, hi = shape.vertices.min(axis=0), shape.vertices.max(axis=0)
    xs = lo[0] + (np.arange(nx) + 0.5) * (hi[0] - lo[0]) / nx
    ys = lo[1] + (np.arange(ny) + 0.5) * (hi[1] - lo[1]) / ny
    points = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    points = points[shape.contains(points)]
    if len(points) < 3:
        raise GeometryError(
            f"a {nx} x {ny} support grid leaves {len(points)} points inside the footprint; use a finer grid"
        )
    uniform = np.full(len(points), 1.0 / len(points))
    target = np.asarray(com_offset, dtype=float)
    if np.allclose(uniform @ points, target, atol=1e-12, rtol=0.0):
        return Support(points, uniform)
    return Support(points, _tilt(points, uniform, target))
