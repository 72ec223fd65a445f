"""Pydantic models of the config files: the keys, their types, units and single-value checks.

Checks that relate several values (kinetic <= static, a home posture inside the joint limits,
a start pose on the table) live in :mod:`pushcli.config.checks`, which reports each at the
exact key. Every model forbids unknown keys. SI units throughout (m, s, kg, N, rad).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag, field_validator

from pushcli.errors import GeometryError
from pushcli.model.shapes import check_polygon

Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Positive = Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Vec2 = Annotated[list[Number], Field(min_length=2, max_length=2)]
Pose = Annotated[list[Number], Field(min_length=3, max_length=3, description="x (m), y (m), theta (rad)")]


class Strict(BaseModel):
    """Base of every config section: unknown keys are errors; values are not coerced from text."""

    model_config = ConfigDict(extra="forbid", frozen=True)


# --- objects -------------------------------------------------------------------------------


class RectangleShape(Strict):
    type: Literal["rectangle"]
    size: Annotated[list[Positive], Field(min_length=2, max_length=2, description="l1 along x, l2 along y (m)")]


class PolygonShape(Strict):
    type: Literal["polygon"]
    vertices: Annotated[
        list[Vec2],
        Field(min_length=3, description="corners (m), counter-clockwise, convex, centroid at the origin"),
    ]

    @field_validator("vertices")
    @classmethod
    def _simple_ccw_convex(cls, vertices: list[list[float]]) -> list[list[float]]:
        try:
            check_polygon(vertices)
        except GeometryError as exc:
            raise ValueError(str(exc)) from None
        return vertices


def _shape_tag(value: Any) -> str | None:
    # A mapping when validating; the model itself when serialising.
    return value.get("type") if isinstance(value, dict) else getattr(value, "type", None)


ShapeConfig = Annotated[
    Annotated[RectangleShape, Tag("rectangle")] | Annotated[PolygonShape, Tag("polygon")],
    Discriminator(
        _shape_tag,
        custom_error_type="shape_type",
        custom_error_message="expected a mapping with type: rectangle (and size) or type: polygon (and vertices)",
    ),
]


class FrictionPairConfig(Strict):
    static: Annotated[NonNegative, Field(description="static Coulomb coefficient")]
    kinetic: Annotated[NonNegative, Field(description="kinetic Coulomb coefficient, <= static")]


class FrictionConfig(Strict):
    table: Annotated[FrictionPairConfig, Field(description="object-table friction")]
    finger: Annotated[FrictionPairConfig, Field(description="finger-object friction")]


class ObjectConfig(Strict):
    name: Annotated[str, Field(min_length=1)]
    shape: ShapeConfig
    height: Annotated[Positive, Field(description="m")]
    mass: Annotated[Positive, Field(description="kg")]
    com_offset: Annotated[
        Vec2, Field(description="centre of pressure relative to the footprint centroid (m); sim truth only")
    ] = [
        0.0,
        0.0,
    ]
    friction: FrictionConfig


# --- robots --------------------------------------------------------------------------------


class ArmConfig(Strict):
    base: Annotated[Pose, Field(description="base pose in the table frame: x (m), y (m), theta (rad)")]
    links: Annotated[list[Positive], Field(min_length=2, max_length=4, description="link lengths (m)")]
    joint_limits: Annotated[list[Vec2], Field(description="[lower, upper] per joint (rad)")]
    joint_speed_limits: Annotated[list[Positive], Field(description="per joint (rad/s)")]
    home: Annotated[list[Number], Field(description="joint angles at the start of a trial (rad)")]


class FingerConfig(Strict):
    radius: Annotated[Positive, Field(description="fingertip disc radius (m)")]
    stiffness: Annotated[Positive, Field(description="Cartesian impedance stiffness (N/m)")]
    damping: Annotated[NonNegative, Field(description="Cartesian impedance damping (N s/m)")]
    mass: Annotated[Positive, Field(description="effective moving mass of the fingertip (kg)")] = 0.05
    force_limit: Annotated[Positive, Field(description="largest force the impedance applies (N)")] = 20.0


class FingertipSensorConfig(Strict):
    rate: Annotated[Positive, Field(description="Hz")] = 120.0
    force_noise: Annotated[NonNegative, Field(description="std (N)")] = 0.02
    position_noise: Annotated[NonNegative, Field(description="std (m)")] = 0.0002


class CameraConfig(Strict):
    rate: Annotated[Positive, Field(description="Hz")] = 15.0
    position_noise: Annotated[NonNegative, Field(description="std (m)")] = 0.002
    angle_noise: Annotated[NonNegative, Field(description="std (rad)")] = 0.01
    latency: Annotated[NonNegative, Field(description="delivery delay after capture (s)")] = 0.03
    dropout: Annotated[float, Field(strict=True, ge=0, lt=1, description="probability a frame is lost")] = 0.0
    bias: Annotated[Pose, Field(description="constant pose error: x (m), y (m), theta (rad)")] = [0.0, 0.0, 0.0]


class SensorsConfig(Strict):
    fingertip: FingertipSensorConfig = FingertipSensorConfig()
    camera: CameraConfig = CameraConfig()


class RobotConfig(Strict):
    name: Annotated[str, Field(min_length=1)]
    arm: ArmConfig
    finger: FingerConfig
    sensors: SensorsConfig = SensorsConfig()


# --- trials --------------------------------------------------------------------------------


class BeliefConfig(Strict):
    """Deliberately wrong beliefs: each value given replaces the object config's own."""

    mass: Annotated[Positive | None, Field(description="kg")] = None
    table_static: NonNegative | None = None
    table_kinetic: NonNegative | None = None
    finger_static: NonNegative | None = None
    finger_kinetic: NonNegative | None = None
    m_max_scale: Annotated[Positive, Field(description="factor on m_max")] = 1.0


class TableConfig(Strict):
    min: Annotated[Vec2, Field(description="lower corner of the table surface, table frame (m)")] = [0.0, -0.6]
    max: Annotated[Vec2, Field(description="upper corner of the table surface, table frame (m)")] = [1.2, 0.6]


class SimConfig(Strict):
    rate: Annotated[Positive, Field(description="physics steps per second (Hz)")] = 600.0
    support_grid: Annotated[
        list[Annotated[int, Field(strict=True, ge=1)]],
        Field(min_length=2, max_length=2, description="support points along x and y"),
    ] = [8, 8]


class Perturbation(Strict):
    time: Annotated[NonNegative, Field(description="s after the trial start")]
    impulse: Annotated[Vec2, Field(description="table frame (N s)")]
    point: Annotated[Vec2, Field(description="object frame (m)")] = [0.0, 0.0]


class ControllerConfig(Strict):
    s1: Annotated[Positive, Field(description="gain of r_e, eq. (23c)")] = 830.0
    s2: Annotated[Positive, Field(description="gain of r_phi, eq. (23d)")] = 45.0
    b: Annotated[Positive, Field(description="phi_a = b eta (Fig. 8)")] = 1.5
    speed: Annotated[Positive, Field(description="v_ref, forward pushing speed (m/s)")] = 0.015
    d_extra: Annotated[Positive, Field(description="d saturated to this in r_e, eq. (23c) (m)")] = 0.4
    stop_distance: Annotated[Positive, Field(description="a push ends this close to the goal (m)")] = 0.002
    max_slip_speed: Annotated[
        NonNegative, Field(description="finger slip along the face allowed beyond the friction cone (m/s)")
    ] = 0.002
    reapproaches: Annotated[
        int, Field(ge=0, description="approaches after the first, when a push ends off the goal")
    ] = 4
    tolerance: Annotated[
        tuple[Positive, Positive],
        Field(description="at the goal, by the robot's estimate: position (m), angle (rad)"),
    ] = (0.004, 0.0436)


class Waypoint(Strict):
    to: Annotated[Vec2, Field(description="fingertip target, table frame (m)")]
    speed: Annotated[Positive, Field(description="m/s")]


class PredictorConfig(Strict):
    type: Literal["paper", "fused"] = "paper"
    contact: Annotated[
        Literal["force", "geometry"],
        Field(
            description="when the finger pushes: 'force' (touching a face with a force that moves the object, "
            "eq. 8) or 'geometry' (touching a face and moving into it; for data whose force is not trusted)"
        ),
    ] = "force"


def _belief_tag(value: Any) -> str | None:
    return "path" if isinstance(value, str) else "values" if isinstance(value, dict | BeliefConfig) else None


class TrialConfig(Strict):
    name: Annotated[str, Field(min_length=1)]
    task: Literal["explore", "predict", "push"]
    object: ObjectConfig
    robot: RobotConfig
    belief: Annotated[
        Annotated[str, Tag("path")] | Annotated[BeliefConfig, Tag("values")],
        Discriminator(
            _belief_tag,
            custom_error_type="belief",
            custom_error_message="expected 'nominal', a path to an estimates YAML, or a mapping of believed values",
        ),
        Field(description="'nominal', a path to an estimates YAML, or inline values"),
    ] = "nominal"
    table: TableConfig = TableConfig()
    start: Pose
    goal: Pose | None = None
    seed: Annotated[int, Field(strict=True, ge=0)] = 0
    time_limit: Annotated[Positive, Field(description="s of simulated time")] = 60.0
    sim: SimConfig = SimConfig()
    perturbations: list[Perturbation] = []
    controller: ControllerConfig = ControllerConfig()
    finger_path: list[Waypoint] = []
    predictor: PredictorConfig = PredictorConfig()
    repetitions: Annotated[int, Field(strict=True, ge=1)] = 10


# --- sweeps --------------------------------------------------------------------------------


class GridVary(Strict):
    grid: Annotated[list[Any], Field(min_length=1, description="values, combined with other grids as a product")]


class ChoiceVary(Strict):
    choice: Annotated[list[Any], Field(min_length=1, description="values drawn uniformly per trial")]


def _scalar_or_vector(value: Any) -> str | None:
    if isinstance(value, list):
        return "vector"
    return "scalar" if isinstance(value, int | float) and not isinstance(value, bool) else None


Bound = Annotated[
    Annotated[Number, Tag("scalar")] | Annotated[list[Number], Tag("vector")],
    Discriminator(
        _scalar_or_vector, custom_error_type="bound", custom_error_message="expected a number or a list of numbers"
    ),
]


class UniformRange(Strict):
    low: Bound
    high: Bound


class UniformVary(Strict):
    uniform: UniformRange


class CycleVary(Strict):
    cycle: Annotated[list[Any], Field(min_length=1, description="values in turn: sample i takes value i mod n")]


Span = Annotated[
    Annotated[Number, Tag("scalar")] | Annotated[list[Number], Field(min_length=2, max_length=2), Tag("vector")],
    Discriminator(
        _scalar_or_vector,
        custom_error_type="span",
        custom_error_message="expected a number (fixed) or [low, high] (drawn uniformly)",
    ),
]


class RelativePose(Strict):
    """A pose drawn around another: ``to`` plus ``distance`` along ``heading``, turned by ``turn``."""

    to: Annotated[str, Field(min_length=1, description="the pose [x, y, theta] this one is drawn around")]
    distance: Annotated[Span, Field(description="m from the other pose's position")]
    heading: Annotated[Span, Field(description="direction of the offset, table frame (rad)")] = 0.0
    turn: Annotated[Span, Field(description="this pose's theta minus the other's (rad)")] = 0.0


class RelativeVary(Strict):
    relative: RelativePose


VARY_KINDS = ("grid", "choice", "uniform", "cycle", "relative")


def _vary_tag(value: Any) -> str | None:
    models = (
        ("grid", GridVary),
        ("choice", ChoiceVary),
        ("uniform", UniformVary),
        ("cycle", CycleVary),
        ("relative", RelativeVary),
    )
    for kind, model in models:
        if isinstance(value, model):
            return kind
    if isinstance(value, dict) and len(value) == 1:
        tag = next(iter(value))
        return tag if tag in VARY_KINDS else None
    return None


VaryConfig = Annotated[
    Annotated[GridVary, Tag("grid")]
    | Annotated[ChoiceVary, Tag("choice")]
    | Annotated[UniformVary, Tag("uniform")]
    | Annotated[CycleVary, Tag("cycle")]
    | Annotated[RelativeVary, Tag("relative")],
    Discriminator(
        _vary_tag,
        custom_error_type="vary_kind",
        custom_error_message="expected exactly one of grid, choice, uniform, cycle, relative",
    ),
]


class ResampleConfig(Strict):
    """Redraw a sample whose trial the config checks refuse (bounded, deterministic)."""

    attempts: Annotated[int, Field(strict=True, ge=1, description="draws per sample before the sweep is refused")] = (
        1000
    )
    reachable: Annotated[
        list[Literal["start", "goal"]],
        Field(description="poses at which the arm must also reach every face of the object"),
    ] = []


def _resample_tag(value: Any) -> str | None:
    if isinstance(value, bool):
        return "flag"
    return "settings" if isinstance(value, dict | ResampleConfig) else None


class SweepConfig(Strict):
    base: Annotated[str, Field(min_length=1, description="trial file the sweep varies (relative to this file)")]
    trials: Annotated[int, Field(strict=True, ge=1, description="sampled trials (grids multiply)")] = 1
    seed: Annotated[int, Field(strict=True, ge=0)] = 0
    vary: dict[str, VaryConfig] = {}
    resample: Annotated[
        Annotated[bool, Tag("flag")] | Annotated[ResampleConfig, Tag("settings")],
        Discriminator(
            _resample_tag,
            custom_error_type="resample",
            custom_error_message="expected true, false or a mapping {attempts, reachable}",
        ),
    ] = False
    log: Annotated[
        Literal["full", "lean", "summary"],
        Field(
            description="what each trial's log keeps: full; lean (without the visualisation topics /scene and "
            "/tf); summary (only /summary)"
        ),
    ] = "full"


# --- estimates (written by exploration; a trial's belief may point to one) --------------------


class Estimate(Strict):
    value: Annotated[
        FiniteFloat,
        Field(description="the estimate (kg for mass, m for cof_x, cof_y and finger_radius; the rest unitless)"),
    ]
    std: Annotated[NonNegative, Field(description="its standard deviation")]
    n: Annotated[int, Field(strict=True, ge=1, description="number of measurements (repetitions or pushes)")]


class EstimateValues(Strict):
    """Exploration measures the first five; a fit of pushes (``pushcli fit``) the finger friction and
    the last four. What a file leaves out, the trial's object config gives."""

    mass: Estimate | None = None
    table_static: Estimate | None = None
    table_kinetic: Estimate | None = None
    finger_static: Estimate | None = None
    finger_kinetic: Estimate | None = None
    m_max_scale: Annotated[Estimate | None, Field(description="factor on the uniform-pressure m_max")] = None
    cof_x: Annotated[Estimate | None, Field(description="centre of friction, object frame (m)")] = None
    cof_y: Annotated[Estimate | None, Field(description="centre of friction, object frame (m)")] = None
    finger_radius: Annotated[Estimate | None, Field(description="fingertip (probe) radius (m)")] = None


class EstimatesConfig(Strict):
    object: Annotated[str, Field(min_length=1, description="name of the explored object")]
    shape: ShapeConfig
    estimates: EstimateValues
    source: dict[str, str | int | float] = {}
