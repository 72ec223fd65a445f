"""Estimates files: written for exploration results, read as a trial's belief."""

from __future__ import annotations

from pathlib import Path

import pytest

from pushcli.config import estimates_text, load, load_estimates, load_object, load_trial, parse_override
from pushcli.config.types import Estimate, EstimatesSpec
from pushcli.errors import ConfigError

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TRIAL = CONFIGS / "trials" / "push-icetea.yaml"
VALUES = {
    "mass": Estimate(0.404, 0.002, 10),
    "table_static": Estimate(0.301, 0.004, 10),
    "table_kinetic": Estimate(0.268, 0.002, 10),
    "finger_static": Estimate(0.70, 0.01, 10),
    "finger_kinetic": Estimate(0.57, 0.01, 10),
}


def write(tmp_path: Path, name: str = "icetea", values: dict[str, Estimate] = VALUES) -> Path:
    obj = load_object(CONFIGS / "objects" / f"{name}.yaml")
    path = tmp_path / f"{name}-estimates.yaml"
    path.write_text(estimates_text(obj, values, {"trial": "explore-icetea", "seed": 0}), encoding="utf-8")
    return path


def test_written_estimates_read_back(tmp_path: Path) -> None:
    spec = load_estimates(write(tmp_path))
    assert isinstance(spec, EstimatesSpec) and spec.object == "icetea"
    assert (spec.mass, spec.finger_kinetic) == (VALUES["mass"], VALUES["finger_kinetic"])
    assert isinstance(load(write(tmp_path)), EstimatesSpec)  # told apart by its 'estimates' key


def test_a_trial_believes_its_estimates(tmp_path: Path) -> None:
    path = write(tmp_path)
    trial = load_trial(TRIAL, [parse_override(f"belief={path}")])
    assert trial.belief.kind == "file" and trial.belief.estimates is not None
    believed = trial.belief.model(trial.object)
    assert believed.mass == 0.404 and believed.table.static == 0.301 and believed.finger.kinetic == 0.57
    assert trial.object.mass == 0.400  # the truth is untouched


def test_nominal_and_inline_beliefs() -> None:
    trial = load_trial(TRIAL)
    assert trial.belief.model(trial.object) == trial.object.nominal_model()
    wrong = load_trial(TRIAL, [parse_override("belief={mass: 0.5, m_max_scale: 1.2}")])
    model = wrong.belief.model(wrong.object)
    assert (model.mass, model.table.static, model.m_max_scale) == (0.5, 0.298, 1.2)


def test_estimates_of_another_object_are_refused(tmp_path: Path) -> None:
    path = write(tmp_path, "coffee")
    with pytest.raises(ConfigError, match="the estimates are for 'coffee', but the trial's object is 'icetea'"):
        load_trial(TRIAL, [parse_override(f"belief={path}")])


def test_a_bad_estimates_file_is_located(tmp_path: Path) -> None:
    bad = dict(VALUES, table_kinetic=Estimate(0.4, 0.01, 10))  # kinetic > static
    path = write(tmp_path, values=bad)
    with pytest.raises(ConfigError) as exc:
        load_trial(TRIAL, [parse_override(f"belief={path}")])
    lines = [str(i) for i in exc.value.issues]
    assert lines[0].endswith("belief: the estimates file is not valid:")
    assert any(
        f"{path}:" in line and "estimates.table_kinetic.value: kinetic 0.4 > static 0.301" in line for line in lines
    )


def test_missing_values_are_refused() -> None:
    obj = load_object(CONFIGS / "objects" / "icetea.yaml")
    with pytest.raises(ConfigError, match="no value for mass"):
        estimates_text(obj, {k: v for k, v in VALUES.items() if k != "mass"}, {})


FITTED = {
    "finger_static": Estimate(0.21, 0.05, 20),
    "finger_kinetic": Estimate(0.21, 0.05, 20),
    "m_max_scale": Estimate(1.24, 0.05, 20),
    "cof_x": Estimate(0.004, 0.001, 20),
    "cof_y": Estimate(-0.002, 0.001, 20),
    "finger_radius": Estimate(0.0046, 0.0001, 20),
}


def test_a_fit_belief_holds_some_values_and_the_object_config_gives_the_rest(tmp_path: Path) -> None:
    obj = load_object(CONFIGS / "objects" / "icetea.yaml")
    path = tmp_path / "fit.yaml"
    path.write_text(estimates_text(obj, FITTED, {"command": "fit"}, by="fit"), encoding="utf-8")
    assert "pushcli fit" in path.read_text()
    trial = load_trial(TRIAL, [parse_override(f"belief={path}")])
    model = trial.belief.model(trial.object)
    assert (model.mass, model.table.static) == (obj.mass, obj.table.static)  # not in the file
    assert (model.finger.static, model.m_max_scale, model.cof) == (0.21, 1.24, (0.004, -0.002))
    assert trial.belief.finger_radius(trial.robot.finger.radius) == 0.0046
    assert load_trial(TRIAL).belief.finger_radius(0.008) == 0.008


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"cof_x": Estimate(0.004, 0.001, 3)}, "cof_x and cof_y go together"),
        ({"finger_radius": Estimate(-0.001, 0.001, 3)}, "estimates.finger_radius.value: must be > 0 m"),
        ({"m_max_scale": Estimate(0.0, 0.1, 3)}, "estimates.m_max_scale.value: must be > 0"),
        ({"finger_static": Estimate(-0.1, 0.1, 3)}, "estimates.finger_static.value: must be >= 0"),
    ],
)
def test_bad_fit_values_are_refused_with_their_key(tmp_path: Path, values: dict[str, Estimate], message: str) -> None:
    obj = load_object(CONFIGS / "objects" / "icetea.yaml")
    path = tmp_path / "fit.yaml"
    path.write_text(estimates_text(obj, values, {"command": "fit"}, by="fit"), encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_estimates(path)
    assert any(message in str(issue) for issue in info.value.issues), info.value.issues


def test_a_centre_of_friction_outside_the_footprint_is_refused(tmp_path: Path) -> None:
    obj = load_object(CONFIGS / "objects" / "icetea.yaml")
    path = tmp_path / "fit.yaml"
    far = {"cof_x": Estimate(0.2, 0.001, 3), "cof_y": Estimate(0.0, 0.001, 3)}
    path.write_text(estimates_text(obj, far, {"command": "fit"}, by="fit"), encoding="utf-8")
    trial = load_trial(TRIAL, [parse_override(f"belief={path}")])
    with pytest.raises(ValueError, match="centre of friction must lie in the footprint"):
        trial.belief.model(trial.object)
