"""Validated configs as plain frozen dataclasses: what the rest of pushcli consumes.

Nothing here imports pydantic or yaml; :mod:`pushcli.config.loader` builds these from checked
YAML. Units are SI; poses are ``(x, y, theta)`` in the table frame unless a name says otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pushcli.model.arm import ArmGeometry
from pushcli.model.params import Estimate, FrictionPair, ObjectModel
from pushcli.model.se2 import wrap_angle
from pushcli.model.shapes import Shape

Vec2 = tuple[float, float]
Pose = tuple[float, float, float]


@dataclass(frozen=True)
class ObjectSpec:
    """An object as configured: its true physical parameters (the simulator's ground truth)."""

    name: str
    shape: Shape
    height: float  # m
    mass: float  # kg
    com_offset: Vec2  # m, centre of pressure relative to the centroid (sim truth only)
    table: FrictionPair  # object-table coefficients
    finger: FrictionPair  # finger-object coefficients

    def nominal_model(self) -> ObjectModel:
        """Return the model parameters these values give (the ``nominal`` belief)."""
        return ObjectModel(self.shape, self.mass, self.table, self.finger)


@dataclass(frozen=True)
class ArmSpec:
    base: Pose
    links: tuple[float, ...]  # m
    joint_limits: tuple[Vec2, ...]  # rad
    joint_speed_limits: tuple[float, ...]  # rad/s
    home: tuple[float, ...]  # rad

    @property
    def geometry(self) -> ArmGeometry:
        """The arm's kinematic description for :mod:`pushcli.model.arm`."""
        return ArmGeometry(self.base, self.links, self.joint_limits)


@dataclass(frozen=True)
class FingerSpec:
    radius: float  # m
    stiffness: float  # N/m
    damping: float  # N s/m
    mass: float  # kg, effective moving mass of the fingertip
    force_limit: float  # N


@dataclass(frozen=True)
class FingertipSensorSpec:
    rate: float  # Hz
    force_noise: float  # N (std)
    position_noise: float  # m (std)


@dataclass(frozen=True)
class CameraSpec:
    rate: float  # Hz
    position_noise: float  # m (std)
    angle_noise: float  # rad (std)
    latency: float  # s
    dropout: float  # probability
    bias: Pose


@dataclass(frozen=True)
class SensorsSpec:
    fingertip: FingertipSensorSpec
    camera: CameraSpec


@dataclass(frozen=True)
class RobotSpec:
    name: str
    arm: ArmSpec
    finger: FingerSpec
    sensors: SensorsSpec


#: What an estimates file may hold: exploration's five, and what a fit of pushes adds.
ESTIMATE_NAMES = (
    "mass",
    "table_static",
    "table_kinetic",
    "finger_static",
    "finger_kinetic",
    "m_max_scale",
    "cof_x",
    "cof_y",
    "finger_radius",
)


@dataclass(frozen=True)
class EstimatesSpec:
    """What exploration (or a fit of pushes) measured of an object (an estimates YAML).

    A value it does not hold (None) is the object config's.
    """

    object: str  # the explored object's name
    shape: Shape  # the footprint it was explored with (from its object config)
    mass: Estimate | None = None  # kg
    table_static: Estimate | None = None
    table_kinetic: Estimate | None = None
    finger_static: Estimate | None = None
    finger_kinetic: Estimate | None = None
    m_max_scale: Estimate | None = None  # factor on the uniform-pressure m_max
    cof_x: Estimate | None = None  # m, centre of friction in the object frame
    cof_y: Estimate | None = None
    finger_radius: Estimate | None = None  # m
    source: Path | None = None

    def model(self, obj: ObjectSpec) -> ObjectModel:
        """The model parameters these estimates give, with ``obj``'s where they hold none."""

        def pick(value: Estimate | None, nominal: float) -> float:
            return nominal if value is None else value.value

        cof = (pick(self.cof_x, 0.0), pick(self.cof_y, 0.0))
        return ObjectModel(
            self.shape,
            pick(self.mass, obj.mass),
            FrictionPair(pick(self.table_static, obj.table.static), pick(self.table_kinetic, obj.table.kinetic)),
            FrictionPair(pick(self.finger_static, obj.finger.static), pick(self.finger_kinetic, obj.finger.kinetic)),
            pick(self.m_max_scale, 1.0),
            cof,
        )


@dataclass(frozen=True)
class BeliefSpec:
    """What the robot believes about the object.

    ``kind`` is ``nominal`` (the object config's values), ``file`` (an estimates YAML written by
    exploration, at ``path``) or ``inline`` (the given values replace the nominal ones).
    """

    kind: Literal["nominal", "file", "inline"]
    path: Path | None = None
    mass: float | None = None
    table_static: float | None = None
    table_kinetic: float | None = None
    finger_static: float | None = None
    finger_kinetic: float | None = None
    m_max_scale: float = 1.0
    estimates: EstimatesSpec | None = None  # kind "file": the file's contents

    def finger_radius(self, radius: float) -> float:
        """The fingertip radius (m) the robot believes: a fitted one, else the robot config's."""
        if self.kind == "file" and self.estimates is not None and self.estimates.finger_radius is not None:
            return self.estimates.finger_radius.value
        return radius

    def model(self, obj: ObjectSpec) -> ObjectModel:
        """The model parameters the robot believes for ``obj``.

        ``nominal`` takes the object config's values; ``file`` the estimates' (their shape
        included); ``inline`` the object config's values with the given ones replaced.
        """
        if self.kind == "file":
            assert self.estimates is not None  # the loader reads the file
            return self.estimates.model(obj)
        if self.kind == "nominal":
            return obj.nominal_model()

        def pick(value: float | None, nominal: float) -> float:
            return nominal if value is None else value

        return ObjectModel(
            obj.shape,
            pick(self.mass, obj.mass),
            FrictionPair(pick(self.table_static, obj.table.static), pick(self.table_kinetic, obj.table.kinetic)),
            FrictionPair(pick(self.finger_static, obj.finger.static), pick(self.finger_kinetic, obj.finger.kinetic)),
            self.m_max_scale,
        )


@dataclass(frozen=True)
class TableSpec:
    min: Vec2  # m
    max: Vec2  # m


@dataclass(frozen=True)
class SimSpec:
    rate: float  # Hz
    support_grid: tuple[int, int]


@dataclass(frozen=True)
class PerturbationSpec:
    time: float  # s
    impulse: Vec2  # N s, table frame
    point: Vec2  # m, object frame


@dataclass(frozen=True)
class ControllerSpec:
    s1: float
    s2: float
    b: float
    speed: float  # m/s
    d_extra: float  # m
    stop_distance: float  # m
    max_slip_speed: float  # m/s
    reapproaches: int
    tolerance: tuple[float, float]  # m, rad


@dataclass(frozen=True)
class WaypointSpec:
    to: Vec2  # m, table frame
    speed: float  # m/s


@dataclass(frozen=True)
class PredictorSpec:
    type: Literal["paper", "fused"]
    contact: Literal["force", "geometry"] = "force"  # what decides that the finger pushes


@dataclass(frozen=True)
class TrialSpec:
    """A trial: the world (object, robot, table), the task and its settings."""

    name: str
    task: Literal["explore", "predict", "push"]
    object: ObjectSpec
    robot: RobotSpec
    belief: BeliefSpec
    table: TableSpec
    start: Pose
    goal: Pose | None
    seed: int
    time_limit: float  # s
    sim: SimSpec
    perturbations: tuple[PerturbationSpec, ...]
    controller: ControllerSpec
    finger_path: tuple[WaypointSpec, ...]
    predictor: PredictorSpec
    repetitions: int
    source: Path | None  # the trial file, if it came from one
    resolved_yaml: str  # the whole config with includes inlined and paths absolute


Span = tuple[float, float]  # [low, high]; low == high: fixed, not drawn


@dataclass(frozen=True)
class RelativeSpec:
    """A pose drawn around another pose ``to`` (kind ``relative`` of a sweep's ``vary``).

    The pose is ``to`` moved by ``distance`` along ``heading`` (table frame) and turned by ``turn``;
    each is drawn uniformly from its span unless the span is a single number.
    """

    to: str  # dotted trial key of the other pose
    distance: Span  # m
    heading: Span  # rad, table frame
    turn: Span  # rad
    drawn: tuple[bool, bool, bool]  # distance, heading, turn: given as [low, high] (drawn) or a number
    origin: Pose | None = None  # the base trial's value of ``to`` when ``to`` is not varied itself

    @staticmethod
    def pose(X_TA: Pose, distance: float, heading: float, turn: float) -> Pose:
        """The pose ``distance`` from ``X_TA`` along ``heading`` (table frame), turned by ``turn``."""
        theta = float(wrap_angle(X_TA[2] + turn))
        return (X_TA[0] + distance * math.cos(heading), X_TA[1] + distance * math.sin(heading), theta)


@dataclass(frozen=True)
class VarySpec:
    """One varied trial key of a sweep.

    ``kind``: ``grid`` (values combined with the other grids as a product), ``choice`` (one drawn
    per sample), ``uniform`` (a number or vector drawn between ``low`` and ``high``), ``cycle``
    (sample i takes value i mod n) or ``relative`` (a pose drawn around another, see
    :class:`RelativeSpec`).
    """

    key: str  # dotted trial key, as for --set
    kind: Literal["grid", "choice", "uniform", "cycle", "relative"]
    values: tuple[Any, ...] = ()  # grid, choice and cycle
    low: Any = None  # uniform: number or list
    high: Any = None
    relative: RelativeSpec | None = None
    where: str = ""  # file:line:col of the key in the sweep file, for messages
    base_dir: Path | None = None  # folder that relative paths in the values resolve against


@dataclass(frozen=True)
class ResampleSpec:
    """Redraw a sample until every trial it makes passes the config checks (``resample:``)."""

    attempts: int  # draws per sample before the sweep is refused
    reachable: tuple[str, ...]  # trial poses (start, goal) at which the arm must reach every face
    where: str = ""  # file:line:col of ``resample`` in the sweep file


@dataclass(frozen=True)
class SweepSpec:
    base: Path  # the trial file
    trials: int  # samples (each run at every grid point)
    seed: int  # of the sampling and of the trials' seeds
    vary: tuple[VarySpec, ...]
    source: Path | None
    resample: ResampleSpec | None = None
    log: Literal["full", "lean", "summary"] = "full"  # what each trial's log keeps


ConfigSpec = ObjectSpec | RobotSpec | TrialSpec | SweepSpec | EstimatesSpec
