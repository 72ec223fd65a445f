"""Building small vectors and matrices from broadcastable entries, fast for scalars and batches.

``np.stack`` of ``np.stack`` is the clear way to write ``[[a, b], [c, d]]`` over leading axes, but
each call costs more than the arithmetic of a 2 x 2 matrix; these write into one array instead.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import GeometryError

Array = NDArray[np.float64]


def vector(*entries: ArrayLike) -> Array:
    """``[e0, e1, ...]`` along a new last axis; the entries broadcast against each other."""
    shape = np.broadcast_shapes(*(np.shape(e) for e in entries))
    out = np.empty((*shape, len(entries)))
    for i, e in enumerate(entries):
        out[..., i] = e
    return out


def matrix(*rows: tuple[ArrayLike, ...]) -> Array:
    """``[[r0c0, r0c1, ...], [r1c0, ...], ...]`` along two new last axes; entries broadcast."""
    shape = np.broadcast_shapes(*(np.shape(e) for row in rows for e in row))
    out = np.empty((*shape, len(rows), len(rows[0])))
    for i, row in enumerate(rows):
        for j, e in enumerate(row):
            out[..., i, j] = e
    return out


def xy(name: str, value: ArrayLike) -> tuple[Array, Array]:
    """The x and y components of ``(..., 2)`` vectors; a wrong shape is a GeometryError naming ``name``."""
    array = np.asarray(value, dtype=float)
    if array.ndim == 0 or array.shape[-1] != 2:
        raise GeometryError(f"{name} must have shape (..., 2), got {array.shape}")
    return array[..., 0], array[..., 1]
