"""The few parameters the paper's model needs for one object, and what follows from them.

The robot measures weight and four friction coefficients (Sec. V, Table I) and takes the base
shape from vision; everything else (``f_max``, ``m_max``, their ratio) is derived here, never
stored beside its inputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

from pushcli.errors import GeometryError
from pushcli.model.limit_surface import f_max, m_max, mean_distance, normal_force
from pushcli.model.shapes import Shape


@dataclass(frozen=True)
class Estimate:
    """A measured parameter: its value, its standard error (the uncertainty of that value), how many
    measurements made it and, when it combines repeated measurements, their spread (their sample
    standard deviation); exploration's estimators, a fit of pushes, an estimates file alike."""

    value: float
    std: float
    n: int
    spread: float | None = None


@dataclass(frozen=True)
class Variation:
    """How pushes differ from one another, as a fit of several estimated it (docs/spread.md).

    The finger friction of a push is drawn from a lognormal distribution over pushes (its median
    and the standard deviation of its log); what no friction explains, the model's own error, is a
    normal error of the final pose per axis (position, m; angle, rad) for a push whose fingertip
    travels ``travel`` m, scaled with a push's own travel.
    """

    finger_mu_median: float
    finger_mu_sigma_log: float
    position_std: float  # m, each of x and y, over ``travel``
    angle_std: float  # rad, over ``travel``
    travel: float  # m, the fingertip's mean travel while it pushes, over the fitted pushes
    pushes: int


@dataclass(frozen=True)
class FrictionPair:
    """Static and kinetic Coulomb coefficients of one pair of surfaces.

    Parameters
    ----------
    static : float
        Coefficient that must be exceeded to start sliding, >= kinetic.
    kinetic : float
        Coefficient while sliding, >= 0.
    """

    static: float
    kinetic: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.static) and math.isfinite(self.kinetic)):
            raise GeometryError(f"friction coefficients must be finite, got {self.static}, {self.kinetic}")
        if not 0.0 <= self.kinetic <= self.static:
            raise GeometryError(f"need 0 <= kinetic <= static, got kinetic {self.kinetic} and static {self.static}")

    def pick(self, kinetic: bool) -> float:
        """Return the kinetic coefficient if ``kinetic`` else the static one."""
        return self.kinetic if kinetic else self.static


@dataclass(frozen=True)
class ObjectModel:
    """An object as the paper's model sees it.

    Parameters
    ----------
    shape : Rectangle or Polygon
        Support footprint in frame O (origin = centre of friction).
    mass : float
        Mass (kg), > 0.
    table : FrictionPair
        Object-table coefficients.
    finger : FrictionPair
        Finger-object coefficients.
    m_max_scale : float
        Factor on ``m_max`` (1 for the physical value); lets a belief be deliberately wrong
        about the pressure distribution.
    cof : tuple of float
        Centre of friction in frame O (m); the footprint's centroid (0, 0) unless a fit of real
        pushes says otherwise (an uneven pressure). ``m_max`` and ``rho`` are taken about it.
    """

    shape: Shape
    mass: float
    table: FrictionPair
    finger: FrictionPair
    m_max_scale: float = 1.0
    cof: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass) and self.mass > 0):
            raise GeometryError(f"mass must be > 0 kg, got {self.mass}")
        if not (math.isfinite(self.m_max_scale) and self.m_max_scale > 0):
            raise GeometryError(f"m_max_scale must be > 0, got {self.m_max_scale}")
        if not (all(math.isfinite(v) for v in self.cof) and bool(self.shape.contains(self.cof))):
            raise GeometryError(f"the centre of friction must lie in the footprint, got {self.cof}")

    @property
    def normal_force(self) -> float:
        """Weight on the table, ``m g`` (N)."""
        return float(normal_force(self.mass))

    def f_max(self, kinetic: bool = False) -> float:
        """Largest friction force (N), static or kinetic. Eq. (2b)."""
        return self._limits[kinetic][0]

    def m_max(self, kinetic: bool = False) -> float:
        """Largest friction moment about the centre (N m), static or kinetic. Eq. (2a), corrected."""
        return self._limits[kinetic][1]

    @cached_property
    def rho(self) -> float:
        """``m_max / f_max`` (m): the one length that shapes the motion (end of Sec. IV)."""
        return mean_distance(self.shape, self.cof) * self.m_max_scale

    @cached_property
    def _limits(self) -> dict[bool, tuple[float, float]]:
        """``(f_max, m_max)`` for the static (False) and kinetic (True) coefficients, computed once
        (the model is frozen; predictors and controllers ask at every sample)."""
        return {
            kinetic: (
                float(f_max(self.table.pick(kinetic), self.normal_force)),
                float(m_max(self.table.pick(kinetic), self.normal_force, self.shape, self.cof)) * self.m_max_scale,
            )
            for kinetic in (False, True)
        }
