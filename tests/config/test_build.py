"""The specs are built from the validated configs by one mechanism (config/build.py's ``built``):
each field from the config's field of the same name, unless its builder says where it comes from.
Most configs are made from their specs (config/schema.py's ``config_model``); the ones written by
hand (a friction pair, an estimate) or with keys of their own (an object's ``friction``) could
drift: a field renamed on one side only would be left at its default silently; this catches it."""

from __future__ import annotations

import dataclasses

import pytest
from pydantic import BaseModel

from pushcli.config import schema as s
from pushcli.config import types as t
from pushcli.model.params import Estimate

#: (spec, config, the fields its builder gives itself: built otherwise, or not in the config)
PAIRS: list[tuple[type, type[BaseModel], set[str]]] = [
    (t.ObjectSpec, s.ObjectConfig, {"shape"}),
    (t.FrictionPairSpec, s.FrictionPairConfig, set()),
    (t.FrictionSpec, s.FrictionConfig, set()),
    (t.RobotSpec, s.RobotConfig, set()),
    (t.ArmSpec, s.ArmConfig, set()),
    (t.FingerSpec, s.FingerConfig, set()),
    (t.SensorsSpec, s.SensorsConfig, set()),
    (t.FingertipSensorSpec, s.FingertipSensorConfig, set()),
    (t.CameraSpec, s.CameraConfig, set()),
    (t.TrialSpec, s.TrialConfig, {"object", "robot", "belief", "predictor", "source", "plugins", "resolved_yaml"}),
    (t.TableSpec, s.TableConfig, set()),
    (t.SimSpec, s.SimConfig, set()),
    (t.ControllerSpec, s.ControllerConfig, set()),
    (t.PerturbationSpec, s.Perturbation, set()),
    (t.WaypointSpec, s.Waypoint, set()),
    (Estimate, s.Estimate, set()),
    (t.SweepSpec, s.SweepConfig, {"base", "vary", "resample", "source"}),
    (t.ResampleSpec, s.ResampleConfig, {"where"}),
]


@pytest.mark.parametrize(("spec", "config", "given"), PAIRS, ids=lambda x: getattr(x, "__name__", ""))
def test_every_spec_field_has_its_config_field_or_its_builder(
    spec: type, config: type[BaseModel], given: set[str]
) -> None:
    fields = {f.name for f in dataclasses.fields(spec)}
    assert fields - set(config.model_fields) <= given  # nothing left at a default unnoticed
    assert given <= fields


def test_the_estimates_spec_takes_every_estimate_of_the_file() -> None:
    fields = {f.name for f in dataclasses.fields(t.EstimatesSpec)}
    assert fields - set(s.EstimatesConfig.model_fields["estimates"].annotation.model_fields) == {  # type: ignore[union-attr]
        "object",
        "shape",
        "source",
    }


@pytest.mark.parametrize(
    ("spec", "config"),
    [
        (t.SensorsSpec, s.SensorsConfig),
        (t.FingertipSensorSpec, s.FingertipSensorConfig),
        (t.CameraSpec, s.CameraConfig),
        (t.TableSpec, s.TableConfig),
        (t.SimSpec, s.SimConfig),
        (t.ControllerSpec, s.ControllerConfig),
        (t.PredictorSpec, s.PredictorConfig),
    ],
    ids=lambda x: getattr(x, "__name__", ""),
)
def test_an_empty_section_builds_the_specs_defaults(spec: type, config: type[BaseModel]) -> None:
    # The schema takes its defaults from the spec (lists for tuples, nested sections as their models):
    # a section the file leaves out is the spec's own default, to the last field.
    from pushcli.config.build import built

    assert built(spec, config.model_validate({})) == spec()


def test_a_spec_field_of_a_type_the_files_cannot_give_is_refused() -> None:
    @dataclasses.dataclass(frozen=True)
    class Odd:
        when: complex

    with pytest.raises(TypeError, match="no config type"):
        s.config_model(Odd, "OddConfig")
