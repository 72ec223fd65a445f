"""Fast JSON text for the 120 Hz messages (pose, fingertip, joints).

``repr`` of a float is the shortest text that reads back to the same float, which is also what
``json.dumps`` writes; formatting it straight into a template skips building a dictionary.
Non-finite numbers are refused, as ``json.dumps(allow_nan=False)`` would.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from pushcli.errors import LogWriteError


def _finite(*values: float) -> None:
    if not all(math.isfinite(v) for v in values):
        raise LogWriteError(f"refusing to log non-finite numbers {values}")


def pose(t: int, x: float, y: float, theta: float) -> str:
    """``pushcli.Pose2D`` JSON text."""
    _finite(x, y, theta)
    return '{"t":%d,"x":%r,"y":%r,"theta":%r}' % (t, float(x), float(y), float(theta))


def fingertip(t: int, x: float, y: float, fx: float, fy: float) -> str:
    """``pushcli.Fingertip`` JSON text."""
    _finite(x, y, fx, fy)
    return '{"t":%d,"x":%r,"y":%r,"fx":%r,"fy":%r}' % (t, float(x), float(y), float(fx), float(fy))


def joints(t: int, q: Sequence[float], qd: Sequence[float]) -> str:
    """``pushcli.JointState`` JSON text."""
    _finite(*q, *qd)
    return '{"t":%d,"q":[%s],"qd":[%s]}' % (
        t,
        ",".join(repr(float(v)) for v in q),
        ",".join(repr(float(v)) for v in qd),
    )
