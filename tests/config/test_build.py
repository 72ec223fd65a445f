"""The specs are built from the validated configs by one mechanism (config/build.py's ``built``):
each field from the config's field of the same name, unless its builder says where it comes from.
A field renamed on one side only would be left at its default silently; this catches it."""

from __future__ import annotations

import dataclasses

import pytest
from pydantic import BaseModel

from pushcli.config import schema as s
from pushcli.config import types as t
from pushcli.model.params import Estimate, FrictionPair

#: (spec, config, the fields its builder gives itself: built otherwise, or not in the config)
PAIRS: list[tuple[type, type[BaseModel], set[str]]] = [
    (t.ObjectSpec, s.ObjectConfig, {"shape", "table", "finger"}),
    (FrictionPair, s.FrictionPairConfig, set()),
    (t.RobotSpec, s.RobotConfig, set()),
    (t.ArmSpec, s.ArmConfig, set()),
    (t.FingerSpec, s.FingerConfig, set()),
    (t.SensorsSpec, s.SensorsConfig, set()),
    (t.FingertipSensorSpec, s.FingertipSensorConfig, set()),
    (t.CameraSpec, s.CameraConfig, set()),
    (t.TrialSpec, s.TrialConfig, {"object", "robot", "belief", "predictor", "source", "resolved_yaml"}),
    (t.TableSpec, s.TableConfig, set()),
    (t.SimSpec, s.SimConfig, set()),
    (t.ControllerSpec, s.ControllerConfig, set()),
    (t.PerturbationSpec, s.Perturbation, set()),
    (t.WaypointSpec, s.Waypoint, set()),
    (Estimate, s.Estimate, set()),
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
