"""Where to push (Sec. VII-A, Fig. 7): the line from the goal through the centre of mass meets the
far face; the point is kept away from the corners (docs/model.md#the-push-controllers-constants).

With ``lead`` > 0 the line is turned by ``-lead`` times the orientation change still to make, so
that the pushed object turns both ways along its path (an arc) instead of heading straight for the
goal and making the whole turn near it; ``lead = 0`` is the paper's rule.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import GeometryError
from pushcli.model._linalg import dot
from pushcli.model.se2 import rotate, to_frame, wrap_angle
from pushcli.model.shapes import Shape

Array = NDArray[np.float64]

#: A contact may be at most this share of the angle (seen from the centre) between the face's
#: foot of the normal and its corner (docs/model.md#the-push-controllers-constants: 0.8 atan(b / a) for a rectangle).
CORNER_SHARE = 0.8


@dataclass(frozen=True)
class PushingPoint:
    """A point on the footprint's boundary to push, and the face it lies on (object frame)."""

    face: int
    point: Array  # (2,) m, frame O
    inward: Array  # (2,) unit normal into the object, frame O
    direction: Array  # (2,) unit push direction through the centre, from the point, frame O


def corner_limits(shape: Shape, face: int, cone: float | None = None) -> tuple[float, float]:
    """The range of positions along a face (m from its start corner) that stays off the corners.

    Seen from the centre, the face spans the angles from its start corner to its end corner about
    its normal; the contact stays within ``CORNER_SHARE`` of that span from the normal's foot (and
    within the face when the foot is off it, as on irregular polygons). With ``cone`` (a friction
    coefficient), the line from the contact through the centre also stays inside the finger's
    friction cone, ``atan(cone)`` from the normal: a push through the centre from farther out
    would slide the finger off along the face.
    """
    faces = shape.faces
    start, end, normal = faces.start[face], faces.end[face], faces.normal[face]
    length = float(faces.length[face])
    edge = (end - start) / length
    depth = dot(start, normal)
    foot = dot(-start, edge)  # the normal's foot, along the face from its start
    a_start = math.atan2(0.0 - foot, depth)
    a_end = math.atan2(length - foot, depth)
    middle = 0.5 * (a_start + a_end) if not (a_start <= 0.0 <= a_end) else 0.0
    lo = middle + CORNER_SHARE * (a_start - middle)
    hi = middle + CORNER_SHARE * (a_end - middle)
    if cone is not None:
        steepest = math.atan(cone)
        lo, hi = max(lo, -steepest), min(hi, steepest)
        if lo > hi:  # the face is all outside the cone: its point nearest the normal's foot
            lo = hi = min(max(0.0, a_start), a_end)
    return foot + depth * math.tan(lo), foot + depth * math.tan(hi)


def pushing_point(
    shape: Shape,
    pose: ArrayLike,
    goal: ArrayLike,
    lead: float = 0.0,
    cone: float | None = None,
    offset: float = 0.0,
) -> PushingPoint:
    """The initial pushing point for an object at ``pose`` and a goal pose (table frame).

    Parameters
    ----------
    shape : Shape
        The footprint (convex, centred on O).
    pose, goal : array_like, shape (3,)
        Object and goal poses, table frame (x, y, theta).
    lead : float
        Share of the orientation change by which the pushing line is turned (0: the paper's rule).
    cone : float, optional
        Finger friction coefficient the push through the centre must stay within (see
        :func:`corner_limits`).
    offset : float
        A further turn of the pushing line (rad): an alternative when the arm cannot reach the first.

    Raises
    ------
    GeometryError
        When the goal is where the object is (no line through the centre).
    """
    pose, goal = np.asarray(pose, dtype=float), np.asarray(goal, dtype=float)
    away = to_frame(pose, goal[:2])  # the goal in frame O
    distance = float(np.hypot(*away))
    if distance < 1e-6:
        raise GeometryError("the goal position is the object's: no pushing line through its centre")
    # The push direction in frame O: towards the goal, turned back by a share of the turn to make.
    turn = float(wrap_angle(goal[2] - pose[2]))
    direction = rotate(offset - lead * turn, away / distance)
    faces = shape.faces
    # On each face, the allowed point nearest where the line from the centre, away from the push,
    # meets the face's line; the point whose push through the centre is nearest the wanted
    # direction wins. Where the line leaves through a face within its limits that is the paper's
    # point (no turn); where the limits move it, another face may serve better.
    best: tuple[float, int, Array] | None = None
    for face in range(len(faces.length)):
        start, normal, length = faces.start[face], faces.normal[face], float(faces.length[face])
        edge = (faces.end[face] - start) / length
        lo, hi = corner_limits(shape, face, cone)
        behind = dot(normal, -direction)
        if behind > 1e-12:
            hit = -direction * dot(start, normal) / behind
            alongs = [float(np.clip(dot(hit - start, edge), lo, hi))]
        else:
            alongs = [lo, hi]
        for along in alongs:
            point = start + along * edge
            through = -point / float(np.hypot(*point))
            miss = math.acos(float(np.clip(dot(through, direction), -1.0, 1.0)))
            if best is None or miss < best[0] - 1e-9:
                best = (miss, face, point)
    assert best is not None
    _, face, point = best
    through = -point / float(np.hypot(*point))
    return PushingPoint(face, point, -faces.normal[face], through)
