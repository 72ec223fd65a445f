"""The few operations the model's kernels need beyond + - * /, for plain floats and for arrays.

The per-sample formulas of the model (where the finger touches, stick or slip, the twist, the pose
update) are written once, component by component, as arithmetic that works on Python floats and
on numpy arrays alike. A fingertip sample moves one pose, and numpy's per-call cost is many times
the arithmetic of one pose; a fit moves hundreds at once, where numpy pays. The kernels take one
of these two namespaces for what arithmetic alone cannot say: a choice, a clamp, a root, an angle.

Both give the same bits for the same inputs: the kernels use ``sqrt`` (correctly rounded in both)
rather than ``hypot`` (Python's and the C library's differ in the last bit), and ``x * x`` rather
than ``x ** 2``; ``cos``, ``sin`` and ``atan2`` are the C library's in both (a test holds it).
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


class ArrayOps:
    """For numpy arrays (any broadcastable shapes): choices are ``np.where``."""

    cos = staticmethod(np.cos)
    sin = staticmethod(np.sin)
    atan2 = staticmethod(np.arctan2)
    sqrt = staticmethod(np.sqrt)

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
