"""Validated configs as plain frozen dataclasses: what the rest of pushcli consumes.

Nothing here imports pydantic or yaml; :mod:`pushcli.config.loader` builds these from checked
YAML. Units are SI; poses are ``(x, y, theta)`` in the table frame unless a name says otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pushcli.model.arm import ArmGeometry
from pushcli.model.params import FrictionPair, ObjectModel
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


@dataclass(frozen=True)
class WaypointSpec:
    to: Vec2  # m, table frame
    speed: float  # m/s


@dataclass(frozen=True)
class PredictorSpec:
    type: Literal["paper", "fused"]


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


@dataclass(frozen=True)
class VarySpec:
    """One varied trial key of a sweep: ``kind`` is grid, choice or uniform."""

    key: str  # dotted trial key, as for --set
    kind: Literal["grid", "choice", "uniform"]
    values: tuple[Any, ...] = ()  # grid and choice
    low: Any = None  # uniform: number or list
    high: Any = None


@dataclass(frozen=True)
class SweepSpec:
    base: Path  # the trial file
    trials: int
    seed: int
    vary: tuple[VarySpec, ...]
    source: Path | None


ConfigSpec = ObjectSpec | RobotSpec | TrialSpec | SweepSpec
