"""The validation of the config files: the keys, their types, units and single-value checks.

Each config is defined once, as its dataclass in :mod:`pushcli.config.types`; :func:`config_model`
makes the pydantic model that checks a file against it: every field a key, of the field's type with
its constraints and default (numbers strict and finite, tuples as lists, nested dataclasses as their
own models). Written by hand here are only what is not a spec: the footprints and estimates (types of
:mod:`pushcli.model`), the keys whose file form differs from the field (a trial's ``belief:``, a
sweep's ``vary:`` and ``resample:``) and the kinds of ``vary``.

Checks that relate several values (a home posture inside the joint limits, a start pose on the
table) run on the built dataclasses, in :mod:`pushcli.config.checks`, which reports each at the
exact key. Every model forbids unknown keys. SI units throughout (m, s, kg, N, rad).
"""

from __future__ import annotations

import dataclasses
import functools
import operator
import types
import typing
from collections.abc import Mapping
from typing import Annotated, Any, Literal

from annotated_types import Len
from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag, create_model, field_validator

from pushcli.config import types as t
from pushcli.errors import GeometryError
from pushcli.model.params import Estimate as EstimateValue
from pushcli.model.params import Variation as VariationValue
from pushcli.model.shapes import Shape, check_polygon

Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Positive = Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Integer = Annotated[int, Field(strict=True)]


class Strict(BaseModel):
    """Base of every config section: unknown keys are errors; values are not coerced from text."""

    model_config = ConfigDict(extra="forbid", frozen=True)


# --- what is not a spec: the model's types, written by hand -----------------------------------


class RectangleShape(Strict):
    type: Literal["rectangle"]
    size: Annotated[list[Positive], Field(min_length=2, max_length=2, description="l1 along x, l2 along y (m)")]


class PolygonShape(Strict):
    type: Literal["polygon"]
    vertices: Annotated[
        list[Annotated[list[Number], Field(min_length=2, max_length=2)]],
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


class Estimate(Strict):
    value: Annotated[
        FiniteFloat,
        Field(description="the estimate (kg for mass, m for cof_x, cof_y and finger_radius; the rest unitless)"),
    ]
    std: Annotated[NonNegative, Field(description="its standard error")]
    n: Annotated[int, Field(strict=True, ge=1, description="number of measurements (repetitions or pushes)")]
    spread: Annotated[NonNegative | None, Field(description="the repetitions' standard deviation")] = None


class Variation(Strict):
    finger_mu_median: Annotated[Positive, Field(description="the finger friction's median over pushes")]
    finger_mu_sigma_log: Annotated[NonNegative, Field(description="the standard deviation of its log")]
    position_std: Annotated[NonNegative, Field(description="m, the final position's own error per axis")]
    angle_std: Annotated[NonNegative, Field(description="rad, the final angle's own error")]
    travel: Annotated[
        NonNegative, Field(description="m, the fingertip travel while it pushes that those errors are for")
    ]
    pushes: Annotated[int, Field(strict=True, ge=2, description="pushes it was estimated from")]


#: The model's types in the specs, and the configs that check them.
OWN: dict[Any, Any] = {Shape: ShapeConfig, EstimateValue: Estimate, VariationValue: Variation}
_MODELS: dict[type, type[Strict]] = {}
#: A key a spec's field becomes in the file: (its name, its type, its default or ``...`` if required).
Key = tuple[str, Any, Any]


def config_model(spec: type, name: str, replace: Mapping[str, Key | None] | None = None) -> type[Strict]:
    """The model that checks a file against the dataclass ``spec``: a key per field (``replace``
    gives another key for a field, or ``None``: not in the file), fields marked
    :data:`~pushcli.config.types.DERIVED` left out. Nested spec dataclasses take the models made
    for them before."""
    hints = typing.get_type_hints(spec, include_extras=True)
    unknown = set(replace or ()) - {f.name for f in dataclasses.fields(spec)}
    assert not unknown, f"{name}: no field {', '.join(sorted(unknown))} in {spec.__name__} to replace"
    keys: dict[str, Any] = {}
    for f in dataclasses.fields(spec):
        if not f.metadata.get("config", True):
            continue
        if replace is not None and f.name in replace:
            key = replace[f.name]
            if key is not None:
                keys[key[0]] = (key[1], key[2])
            continue
        keys[f.name] = (_annotation(hints[f.name]), _default(f))
    model = create_model(name, __base__=Strict, __module__=__name__, **keys)
    _MODELS[spec] = model
    return model


def _annotation(hint: Any) -> Any:
    """A field's type as the file gives it."""
    if hint in OWN:
        return OWN[hint]
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin is Annotated:
        return Annotated[(_annotation(args[0]), *hint.__metadata__)]
    if origin in (typing.Union, types.UnionType):
        return functools.reduce(operator.or_, [_annotation(a) for a in args])
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return list[_annotation(args[0])]  # type: ignore[misc]
        assert len(set(args)) == 1, f"a fixed tuple's items have one type, got {hint}"
        return Annotated[list[_annotation(args[0])], Len(len(args), len(args))]  # type: ignore[misc]
    if origin is Literal or hint is str or hint is type(None):
        return hint
    if dataclasses.is_dataclass(hint):
        assert hint in _MODELS, f"make the model of {hint} before the models that hold it"
        return _MODELS[typing.cast(type, hint)]
    if hint is float:
        return Number
    if hint is int:
        return Integer
    if hint is bool:
        return Annotated[bool, Field(strict=True)]
    raise TypeError(f"no config type for {hint!r}")


def _default(f: dataclasses.Field[Any]) -> Any:
    """A field's default as the file's (lists for tuples; a nested spec's own model), or required."""
    if f.default is dataclasses.MISSING:
        return ...
    value = f.default
    if dataclasses.is_dataclass(value):
        model = _MODELS[type(value)]
        assert value == typing.cast(Any, type(value))(), f"{f.name}: a nested default is its class's defaults"
        return Field(default_factory=model)
    return _listed(value)


def _listed(value: Any) -> Any:
    return [_listed(v) for v in value] if isinstance(value, tuple) else value


# --- objects and robots ---------------------------------------------------------------------

FrictionPairConfig = config_model(t.FrictionPairSpec, "FrictionPairConfig")
FrictionConfig = config_model(t.FrictionSpec, "FrictionConfig")
ObjectConfig = config_model(t.ObjectSpec, "ObjectConfig")
ArmConfig = config_model(t.ArmSpec, "ArmConfig")
FingerConfig = config_model(t.FingerSpec, "FingerConfig")
FingertipSensorConfig = config_model(t.FingertipSensorSpec, "FingertipSensorConfig")
CameraConfig = config_model(t.CameraSpec, "CameraConfig")
SensorsConfig = config_model(t.SensorsSpec, "SensorsConfig")
RobotConfig = config_model(t.RobotSpec, "RobotConfig")

# --- estimates (written by exploration or a fit; a trial's belief names a file or holds one) -----

#: Exploration measures the first five; a fit of pushes (``pushcli fit``) the finger friction and
#: the last four. What a file leaves out, the trial's object config gives.
EstimateValues = config_model(t.EstimatesSpec, "EstimateValues", {"object": None, "shape": None})


class EstimatesConfig(Strict):
    object: Annotated[str, Field(min_length=1, description="name of the explored object")]
    shape: ShapeConfig
    estimates: EstimateValues  # type: ignore[valid-type]
    source: dict[str, str | int | float] = {}


# --- trials ---------------------------------------------------------------------------------

BeliefConfig = config_model(t.BeliefSpec, "BeliefConfig")
TableConfig = config_model(t.TableSpec, "TableConfig")
SimConfig = config_model(t.SimSpec, "SimConfig")
Perturbation = config_model(t.PerturbationSpec, "Perturbation")
FrictionChange = config_model(t.FrictionChangeSpec, "FrictionChange")
ControllerConfig = config_model(t.ControllerSpec, "ControllerConfig")
Waypoint = config_model(t.WaypointSpec, "Waypoint")
PredictorConfig = config_model(t.PredictorSpec, "PredictorConfig")


def _belief_tag(value: Any) -> str | None:
    if isinstance(value, str):
        return "path"
    if isinstance(value, EstimatesConfig) or (isinstance(value, dict) and "estimates" in value):
        return "estimates"  # an estimates file's contents (what a log's config records of a file)
    return "values" if isinstance(value, (dict, BeliefConfig)) else None


PathBelief = Annotated[str, Tag("path")]
EstimatesBelief = Annotated[EstimatesConfig, Tag("estimates")]
ValuesBelief = Annotated[BeliefConfig, Tag("values")]  # type: ignore[valid-type]
BeliefKey = Annotated[
    PathBelief | EstimatesBelief | ValuesBelief,
    Discriminator(
        _belief_tag,
        custom_error_type="belief",
        custom_error_message="expected 'nominal', a path to an estimates YAML, an estimates file's contents "
        "(object, shape, estimates) or a mapping of believed values",
    ),
]
TrialConfig = config_model(t.TrialSpec, "TrialConfig", {"belief": ("belief", BeliefKey, "nominal")})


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


ResampleConfig = config_model(t.ResampleSpec, "ResampleConfig")


def _resample_tag(value: Any) -> str | None:
    if isinstance(value, bool):
        return "flag"
    return "settings" if isinstance(value, (dict, ResampleConfig)) else None


ResampleKey = Annotated[
    Annotated[bool, Tag("flag")] | Annotated[ResampleConfig, Tag("settings")],  # type: ignore[valid-type]
    Discriminator(
        _resample_tag,
        custom_error_type="resample",
        custom_error_message="expected true, false or a mapping {attempts, reachable}",
    ),
]
SweepConfig = config_model(
    t.SweepSpec,
    "SweepConfig",
    {
        "base": ("base", Annotated[str, Field(min_length=1)], ...),
        "vary": ("vary", dict[str, VaryConfig], {}),
        "resample": ("resample", ResampleKey, False),
    },
)
