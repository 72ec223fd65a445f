"""What exploration finds out: the faces it pushes on, and what each repetition measured.

The record of :class:`~pushcli.robot.programs.explore.Explorer`, which the runner turns into the
summary and the estimates file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from pushcli.model._linalg import dot
from pushcli.model.limit_surface import mean_distance, start_stop_ratio
from pushcli.model.params import Estimate
from pushcli.model.se2 import rotate, transform_points
from pushcli.model.shapes import Shape
from pushcli.robot.estimators import coefficient

Array = NDArray[np.float64]

#: The parameters exploration measures (the estimates file's keys).
PARAMETERS = ("mass", "table_static", "table_kinetic", "finger_static", "finger_kinetic")


@dataclass(frozen=True)
class Face:
    """A face to push: where the line through the object's centre meets it, in the table frame."""

    index: int
    point: Array  # on the face (m)
    inward: Array  # unit normal into the object
    along: Array  # unit tangent
    depth: float  # distance from the object's centre to the face (m)
    point_O: Array  # the same point in the object frame
    inward_O: Array
    along_O: Array

    def safe_press(self, shape: Shape, breakaway: float, mu: float, reach: float, ratio: float) -> float:
        """The pressing force (N) whose worst case keeps eq. 8 at ``ratio`` (the object stays put).

        Eq. 8 with the static limit surface of the break-away force measured: ``f_max`` is that
        force, ``m_max = f_max rho`` (eq. 2a). Worst case: the finger friction at ``mu`` either way
        along the face, the contact slid up to ``reach`` (m) either way along it.
        """
        return math.sqrt(ratio / self._worst(shape, breakaway, mu, reach))

    def safe_friction(self, shape: Shape, breakaway: float, press: float, reach: float, ratio: float) -> float:
        """The largest finger friction for which a press of ``press`` N keeps eq. 8 at ``ratio`` in
        the worst case (see :meth:`safe_press`; 0 if none does)."""
        if self._worst(shape, breakaway, 0.0, reach) * press**2 > ratio:
            return 0.0
        low, high = 0.0, 1.0
        while self._worst(shape, breakaway, high, reach) * press**2 <= ratio and high < 100.0:
            low, high = high, 2.0 * high
        for _ in range(40):  # eq. 8 grows with the friction: bisect
            mid = 0.5 * (low + high)
            low, high = (mid, high) if self._worst(shape, breakaway, mid, reach) * press**2 <= ratio else (low, mid)
        return low

    def _worst(self, shape: Shape, breakaway: float, mu: float, reach: float) -> float:
        """Eq. 8's largest value per newton squared of press, over the friction either way and the
        contact shifted either way."""
        f_max = breakaway
        m_max = f_max * mean_distance(shape)
        worst = 0.0
        for sign in (-1.0, 1.0):
            for shift in (-reach, reach):
                force = self.inward_O + sign * mu * self.along_O  # per newton of press
                point = self.point_O + shift * self.along_O
                worst = max(worst, float(start_stop_ratio(force, point, f_max, m_max)))
        return worst


def faces_to_push(shape: Shape, pose: Array, margin: float) -> list[Face]:
    """Faces the object can be pushed on through its centre, with the touched point away from corners."""
    faces = shape.faces
    found = []
    for i in range(len(faces.length)):
        normal, start = faces.normal[i], faces.start[i]
        edge = (faces.end[i] - start) / faces.length[i]
        depth = dot(start, normal)
        foot = depth * normal  # where the line from the centre along the normal meets the face
        along = dot(foot - start, edge)
        if margin <= along <= faces.length[i] - margin:
            theta = float(pose[2])
            found.append(
                Face(
                    i,
                    transform_points(pose, foot),
                    rotate(theta, -normal),
                    rotate(theta, edge),
                    depth,
                    foot,
                    -normal,
                    edge,
                )
            )
    return found


@dataclass
class Repetition:
    """What one repetition measured (``None`` where it did not get that far)."""

    index: int
    face: int = -1
    breakaway: Estimate | None = None  # N
    holds: float = math.nan  # N: the force the object was seen to hold at rest (eq. 8's f_max)
    sliding: Estimate | None = None  # N
    mass: Estimate | None = None  # kg
    press: float = math.nan  # N, the finger's pressing force
    finger_static: Estimate | None = None
    finger_kinetic: Estimate | None = None
    moved: float = math.nan  # m the camera saw the object move during the finger slide
    samples: dict[str, Array] = field(default_factory=dict)  # what the estimators were given

    def estimates(self) -> dict[str, Estimate]:
        """The five parameters, where this repetition measured all it needs for them, each with the
        standard error its fits give (propagated into the coefficients)."""
        out: dict[str, Estimate] = {}
        if self.mass is not None:
            out["mass"] = self.mass
            if self.breakaway is not None:
                out["table_static"] = coefficient(self.breakaway, self.mass)
            if self.sliding is not None:
                out["table_kinetic"] = coefficient(self.sliding, self.mass)
        if self.finger_static is not None and self.finger_kinetic is not None:
            out["finger_static"] = self.finger_static
            out["finger_kinetic"] = self.finger_kinetic
        return out


@dataclass(frozen=True)
class Failure:
    """An action that could not give its measurement, and why."""

    action: str
    repetition: int  # 1-based; 0 before the first
    reason: str

    def __str__(self) -> str:
        where = f" (repetition {self.repetition})" if self.repetition else ""
        return f"{self.action}{where}: {self.reason}"


@dataclass
class ExploreRecord:
    """Everything the program measured, repetition by repetition, and the attempts it tried again."""

    noise: float = math.nan  # N, the force sensor's noise as measured at rest
    repetitions: list[Repetition] = field(default_factory=list)
    failure: Failure | None = None
    retried: list[Failure] = field(default_factory=list)  # attempts whose measurement failed
    warnings: list[str] = field(default_factory=list)  # what makes the estimates less reliable than they say


class PushTrace:
    """A push on one face, sample by sample: time, the force into the face, the finger's advance.

    Parameters
    ----------
    contact : float
        Where the finger touched, along ``inward`` (m): the advance is measured from it.
    inward : ndarray, shape (2,)
        The face's inward normal, table frame.
    """

    def __init__(self, contact: float, inward: Array) -> None:
        self._contact, self._inward = contact, inward
        self.rows: list[tuple[float, float, float]] = []
        self.steady = 0  # rows up to the end of the steady slide

    def sample(self, now: float, force: Array, finger: Array) -> tuple[float, float]:
        """Record a sample (once per time, also across phases); return its force and advance."""
        d = self._inward
        along, advance = dot(force, d), dot(finger, d) - self._contact
        if not self.rows or self.rows[-1][0] != now:
            self.rows.append((now, along, advance))
        return along, advance

    def arrays(self) -> tuple[Array, Array, Array]:
        """Time (s), force (N) and advance (m) as arrays."""
        t, force, advance = (np.asarray(c) for c in zip(*self.rows, strict=True))
        return t, force, advance
