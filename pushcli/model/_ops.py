"""The few operations the model's kernels need beyond + - * /, for plain floats and for arrays.

The per-sample formulas of the model (where the finger touches, stick or slip, the twist, the pose
update) are written once, component by component, as arithmetic that works on Python floats and
on numpy arrays alike. A fingertip sample moves one pose, and numpy's per-call cost is many times
the arithmetic of one pose; a fit moves hundreds at once, where numpy pays. The kernels take one
of these two namespaces for what arithmetic alone cannot say: a choice, a clamp, a root, an angle.

Both give the same bits for the same inputs, by construction rather than by luck: + - * / and
``sqrt`` are correctly rounded by IEEE 754 in Python and numpy alike (the kernels use ``sqrt`` rather
than ``hypot``, whose Python and C library versions differ in the last bit, and ``x * x`` rather than
``x ** 2``). ``cos``, ``sin`` and ``atan2`` are not: numpy's SIMD loops (AVX-512 ones among them)
round differently from the C library in the last bit on some inputs and some CPUs. So on arrays they
are the C library's functions too (``math``'s, applied element by element), which costs a fit's batch
little: a step calls each once on a few hundred numbers.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


class ScalarOps:
    """For Python floats: choices are ``if``s."""

    cos = staticmethod(math.cos)
    sin = staticmethod(math.sin)
    atan2 = staticmethod(math.atan2)
    sqrt = staticmethod(math.sqrt)

    @staticmethod
    def where(condition: Any, a: Any, b: Any) -> Any:
        return a if condition else b

    @staticmethod
    def maximum(a: Any, b: Any) -> Any:
        return a if a >= b else b

    @staticmethod
    def clip01(a: Any) -> Any:
        return 0.0 if a < 0.0 else (1.0 if a > 1.0 else a)

    @staticmethod
    def fabs(a: Any) -> Any:
        return abs(a)

    @staticmethod
    def both(a: Any, b: Any) -> Any:
        return a and b

    @staticmethod
    def either(a: Any, b: Any) -> Any:
        return a or b

    @staticmethod
    def negate(a: Any) -> Any:
        return not a


_cos = np.frompyfunc(math.cos, 1, 1)
_sin = np.frompyfunc(math.sin, 1, 1)
_atan2 = np.frompyfunc(math.atan2, 2, 1)


class ArrayOps:
    """For numpy arrays (any broadcastable shapes): choices are ``np.where``; the transcendental
    functions are ``math``'s element by element (the same bits as :class:`ScalarOps` on every CPU)."""

    sqrt = staticmethod(np.sqrt)

    @staticmethod
    def cos(a: Any) -> Any:
        return np.asarray(_cos(a), dtype=float)

    @staticmethod
    def sin(a: Any) -> Any:
        return np.asarray(_sin(a), dtype=float)

    @staticmethod
    def atan2(y: Any, x: Any) -> Any:
        return np.asarray(_atan2(y, x), dtype=float)

    @staticmethod
    def where(condition: Any, a: Any, b: Any) -> Any:
        return np.where(condition, a, b)

    @staticmethod
    def maximum(a: Any, b: Any) -> Any:
        return np.maximum(a, b)

    @staticmethod
    def clip01(a: Any) -> Any:
        return np.clip(a, 0.0, 1.0)

    @staticmethod
    def fabs(a: Any) -> Any:
        return np.abs(a)

    @staticmethod
    def both(a: Any, b: Any) -> Any:
        return np.logical_and(a, b)

    @staticmethod
    def either(a: Any, b: Any) -> Any:
        return np.logical_or(a, b)

    @staticmethod
    def negate(a: Any) -> Any:
        return np.logical_not(a)


Ops = type[ScalarOps] | type[ArrayOps]
