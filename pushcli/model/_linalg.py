"""Small linear algebra in an order of operations fixed by this code: the same bits on every CPU.

numpy hands float64 ``@``, ``np.dot``, ``np.convolve`` and ``np.linalg`` to BLAS and LAPACK
(OpenBLAS, in numpy's wheels), which pick their kernels by the CPU at run time; kernels differ in
the order of their sums and in whether they fuse a multiply and an add, so the last bits of a
result differ between machines (docs/reproducibility.md#across-blas-kernels-the-same-bits). The
functions here use only operations whose result IEEE 754 fixes: Python's float arithmetic and
numpy's element-wise ``+ - * /``, each correctly rounded, and numpy's sum, whose order is set by
numpy's code and the length summed, never by the CPU (left to right below 8 terms, pairwise in
blocks of 8 beyond).

They are for the small sizes of a run's arithmetic: a filter's 4 x 4 matrices, a 2-vector's dot,
a least-squares line over a push's samples, the simulator's support points.
``tests/model/test_linalg.py`` holds them to numpy's results within rounding, to their own order
to the last bit, and to the same bits under every BLAS kernel the CPU can run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]


def dot(a: Array | Sequence[float], b: Array | Sequence[float]) -> float:
    """Return ``a . b`` of two vectors, summed left to right in Python floats.

    Parameters
    ----------
    a, b : array_like, shape (n,)
        The vectors; ``n >= 1``.
    """
    xs = a.tolist() if isinstance(a, np.ndarray) else list(a)
    ys = b.tolist() if isinstance(b, np.ndarray) else list(b)
    if len(xs) != len(ys) or not xs:
        raise ValueError(f"dot needs two vectors of one length >= 1, got {len(xs)} and {len(ys)}")
    total = xs[0] * ys[0]
    for x, y in zip(xs[1:], ys[1:], strict=True):
        total += x * y
    return float(total)


def norm(a: Array | Sequence[float]) -> float:
    """Return the Euclidean length of a vector: ``sqrt(a . a)`` by :func:`dot`."""
    return math.sqrt(dot(a, a))


#: Below this many terms numpy's sum adds left to right; from it on, pairwise in blocks of 8.
PAIRWISE = 8


def matvec(A: ArrayLike, x: ArrayLike, out: Array | None = None) -> Array:
    """Return ``A x`` over the last axes: element-wise products, summed over ``k`` in a fixed order.

    Fewer than 8 columns are added left to right (column by column, for many rows at once); more
    by numpy's pairwise sum along each row.

    Parameters
    ----------
    A : array_like, shape (..., m, k)
        The matrices.
    x : array_like, shape (..., k)
        The vectors, broadcast against ``A``'s leading axes.
    out : ndarray, shape (..., m), optional
        Where to write the result (a buffer a hot path keeps).
    """
    A_, x_ = np.asarray(A, dtype=float), np.asarray(x, dtype=float)
    if A_.shape[-1] < PAIRWISE:
        # (k, ..., m): the sum over the first axis adds whole columns, in order.
        columns = A_.transpose(A_.ndim - 1, *range(A_.ndim - 1))
        weights = x_.transpose(x_.ndim - 1, *range(x_.ndim - 1))[..., None]
        products = np.multiply(columns, weights, order="C")
        return np.asarray(np.add.reduce(products, axis=0, out=out))
    # C order whatever the inputs' layout: each row's sum runs along contiguous memory, in an
    # order set by its length alone.
    products = np.multiply(A_, x_[..., None, :], order="C")
    return np.asarray(np.add.reduce(products, axis=-1, out=out))


def matmul(A: ArrayLike, B: ArrayLike) -> Array:
    """Return the matrix product ``A B``: broadcast products, summed over ``k`` as in :func:`matvec`.

    Parameters
    ----------
    A : array_like, shape (m, k)
    B : array_like, shape (k, n)

    Returns
    -------
    ndarray, shape (m, n)
    """
    A_, B_ = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    if A_.ndim != 2 or B_.ndim != 2 or A_.shape[1] != B_.shape[0]:
        raise ValueError(f"matmul needs (m, k) and (k, n) matrices, got {A_.shape} and {B_.shape}")
    if A_.shape[1] < PAIRWISE:
        # (k, m, n), summed over k: the outer products of A's columns and B's rows, in order.
        return np.asarray(np.add.reduce(np.multiply(A_.T[:, :, None], B_[:, None, :], order="C"), axis=0))
    # (m, n, k), summed along contiguous memory.
    products = np.multiply(A_[:, None, :], B_.T[None, :, :], order="C")
    return np.asarray(np.add.reduce(products, axis=-1))


def solve(A: ArrayLike, b: ArrayLike) -> Array:
    """Solve ``A x = b`` for a small square ``A`` by Gaussian elimination with partial pivoting.

    In Python floats: the pivot of each column is the first of its largest magnitude, rows are
    eliminated top to bottom, and the back substitution sums left to right.

    Parameters
    ----------
    A : array_like, shape (n, n)
    b : array_like, shape (n,) or (n, r)
        One right-hand side, or ``r`` of them as columns.

    Raises
    ------
    numpy.linalg.LinAlgError
        If a pivot is exactly zero (``A`` is singular), as ``numpy.linalg.solve`` does.
    """
    A_, b_ = np.asarray(A, dtype=float), np.asarray(b, dtype=float)
    n = len(A_)
    if A_.shape != (n, n) or b_.shape[:1] != (n,) or b_.ndim > 2:
        raise ValueError(f"solve needs an (n, n) matrix and (n,) or (n, r) right side, got {A_.shape} and {b_.shape}")
    vector = b_.ndim == 1
    rows = [a + r for a, r in zip(A_.tolist(), b_[:, None].tolist() if vector else b_.tolist(), strict=True)]
    for j in range(n):
        pivot = max(range(j, n), key=lambda i: abs(rows[i][j]))
        if rows[pivot][j] == 0.0:
            raise np.linalg.LinAlgError("Singular matrix")
        rows[j], rows[pivot] = rows[pivot], rows[j]
        top = rows[j]
        for i in range(j + 1, n):
            factor = rows[i][j] / top[j]
            if factor != 0.0:
                rows[i] = [v - factor * t for v, t in zip(rows[i], top, strict=True)]
    width = len(rows[0]) - n
    x = [[0.0] * width for _ in range(n)]
    for i in reversed(range(n)):
        row = rows[i]
        for c in range(width):
            total = row[n + c]
            for k in range(i + 1, n):
                total -= row[k] * x[k][c]
            x[i][c] = total / row[i]
    solution = np.array(x)
    return solution[:, 0] if vector else solution


def inverse(A: ArrayLike) -> Array:
    """Return the inverse of a small square matrix: :func:`solve` with the identity's columns."""
    A_ = np.asarray(A, dtype=float)
    return solve(A_, np.eye(len(A_)))


def lstsq(A: ArrayLike, b: ArrayLike) -> tuple[Array, float]:
    """Solve ``min |A x - b|`` by Householder's QR, the columns in order; return ``x`` and the
    residual sum of squares.

    Parameters
    ----------
    A : array_like, shape (n, k)
        The design, ``n >= k``, of full column rank.
    b : array_like, shape (n,)

    Raises
    ------
    numpy.linalg.LinAlgError
        If a column is a combination of those before it to rounding (``A`` is rank deficient).
    """
    R, y = np.array(A, dtype=float), np.array(b, dtype=float)
    n, k = R.shape
    if n < k or y.shape != (n,):
        raise ValueError(f"lstsq needs an (n, k) design with n >= k and an (n,) side, got {R.shape} and {y.shape}")
    # What is left of a column once those before it are taken out, against its own length: below
    # numpy's lstsq cut-off (rounding, eps max(n, k)) the column adds nothing.
    cutoff = np.finfo(float).eps * max(n, k) * np.sqrt(np.add.reduce(R * R, axis=0))
    for j in range(k):
        v = R[j:, j].copy()
        length = math.sqrt(float(np.add.reduce(v * v)))
        if length <= cutoff[j]:
            raise np.linalg.LinAlgError(f"rank-deficient design: column {j} depends on those before it")
        # The reflection maps the column onto -sign(v0) |v| e0 (no cancellation in v0 - alpha).
        alpha = -math.copysign(length, float(v[0]))
        v[0] -= alpha
        vv = float(np.add.reduce(v * v))
        R[j:, j:] -= np.multiply(v[:, None], 2.0 * matvec(R[j:, j:].T, v) / vv)
        y[j:] -= v * (2.0 * float(np.add.reduce(v * y[j:])) / vv)
    x = solve_upper(R[:k], y[:k])
    return x, float(np.add.reduce(y[k:] * y[k:])) if n > k else 0.0


def solve_upper(R: Array, y: Array) -> Array:
    """Solve ``R x = y`` for an upper-triangular ``R`` (k, k) by back substitution, left to right."""
    rows, ys = R.tolist(), y.tolist()
    k = len(ys)
    x = [0.0] * k
    for i in reversed(range(k)):
        total = ys[i]
        for j in range(i + 1, k):
            total -= rows[i][j] * x[j]
        if rows[i][i] == 0.0:
            raise np.linalg.LinAlgError(f"rank-deficient design: column {i} depends on those before it")
        x[i] = total / rows[i][i]
    return np.array(x)


def convolve_same(x: ArrayLike, kernel: ArrayLike) -> Array:
    """Return ``numpy.convolve(x, kernel, mode="same")``, summed kernel entry by kernel entry.

    numpy's convolution sums each output by BLAS's dot; this adds the shifted, weighted copies of
    the zero-padded ``x`` in the order of the kernel's entries, element-wise.

    Parameters
    ----------
    x : array_like, shape (n,)
    kernel : array_like, shape (m,)

    Returns
    -------
    ndarray, shape (max(n, m),)
    """
    x_, v = np.asarray(x, dtype=float), np.asarray(kernel, dtype=float)
    n, m = len(x_), len(v)
    if n == 0 or m == 0:
        raise ValueError("convolve_same needs two non-empty vectors")
    # full[i] = sum_j v[j] x[i - j]; numpy's "same" keeps max(n, m) entries from (min(n, m) - 1) // 2.
    padded = np.concatenate([np.zeros(m - 1), x_, np.zeros(m - 1)])
    full = v[0] * padded[m - 1 :]
    for j in range(1, m):
        full += v[j] * padded[m - 1 - j : len(padded) - j]
    start = (min(n, m) - 1) // 2
    return np.asarray(full[start : start + max(n, m)])
