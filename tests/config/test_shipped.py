"""Every shipped config validates, and the shipped robot does what its comment promises."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pushcli.config import load, load_object, load_robot, load_trial
from pushcli.config.types import ObjectSpec, RobotSpec, SweepSpec, TrialSpec
from pushcli.model.arm import fingertip, reachable, within_limits
from pushcli.model.shapes import Polygon, Rectangle

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
SHIPPED = sorted(CONFIGS.rglob("*.yaml"))


def test_configs_are_shipped() -> None:
    kinds = {p.parent.name for p in SHIPPED}
    assert {"objects", "robots", "trials", "sweeps"} <= kinds


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(CONFIGS)))
def test_shipped_config_validates(path: Path) -> None:
    spec = load(path)
    expected = {"objects": ObjectSpec, "robots": RobotSpec, "trials": TrialSpec, "sweeps": SweepSpec}[path.parent.name]
    assert isinstance(spec, expected)


def test_trials_cover_every_task() -> None:
    tasks = {load_trial(p).task for p in sorted((CONFIGS / "trials").glob("*.yaml"))}
    assert tasks == {"explore", "predict", "push"}


@pytest.mark.parametrize(
    ("name", "size", "mass", "table", "finger"),
    [
        # docs/model.md#reference-objects: footprint, scale weight, Table I coefficients
        ("icetea", (0.090, 0.090), 0.400, (0.298, 0.269), (0.693, 0.567)),
        ("coffee", (0.062, 0.093), 0.520, (0.313, 0.240), (0.885, 0.733)),
        ("cereal", (0.052, 0.192), 0.268, (0.343, 0.292), (0.938, 0.660)),
        # docs/model.md#the-mit-push-dataset: MIT push dataset rect1
        ("mcube-rect1", (0.090, 0.090), 0.8374, None, None),
    ],
)
def test_reference_objects(
    name: str,
    size: tuple[float, float],
    mass: float,
    table: tuple[float, float] | None,
    finger: tuple[float, float] | None,
) -> None:
    obj = load_object(CONFIGS / "objects" / f"{name}.yaml")
    assert isinstance(obj.shape, Rectangle)
    assert obj.shape.size == size
    assert obj.mass == mass
    if table is not None and finger is not None:
        assert (obj.table.static, obj.table.kinetic) == table
        assert (obj.finger.static, obj.finger.kinetic) == finger


def test_mcube_hex_is_the_dataset_hexagon() -> None:
    obj = load_object(CONFIGS / "objects" / "mcube-hex.yaml")
    assert isinstance(obj.shape, Polygon)
    angles = np.arange(6) * np.pi / 3  # docs/model.md#the-mit-push-dataset: corners at k x 60 degrees
    expected = 0.0605 * np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # circumradius 0.0605 m
    np.testing.assert_allclose(obj.shape.vertices, expected, atol=1e-6)
    assert obj.mass == 0.9827


def test_robot_reaches_the_patch_in_front_of_it() -> None:
    """The 0.4 x 0.6 m patch x in [0.40, 0.80], y in [-0.30, 0.30] (base frame) is reachable."""
    robot = load_robot(CONFIGS / "robots" / "rosie.yaml")
    arm = robot.arm.geometry
    xs, ys = np.meshgrid(np.linspace(0.40, 0.80, 41), np.linspace(-0.30, 0.30, 61))
    patch = np.stack([xs, ys], axis=-1)
    assert robot.arm.base == (0.0, 0.0, 0.0)  # so base frame == table frame here
    assert reachable(arm, patch).all()
    # The check can fail: a point beyond the stretched arm is not reachable.
    assert not reachable(arm, np.array([arm.reach + 0.01, 0.0]))


def test_robot_home_is_clear_of_the_default_start() -> None:
    robot = load_robot(CONFIGS / "robots" / "rosie.yaml")
    assert within_limits(robot.arm.geometry, robot.arm.home)
    trial = load_trial(CONFIGS / "trials" / "push-icetea.yaml")
    tip = fingertip(robot.arm.geometry, robot.arm.home)
    gap = trial.object.shape.closest_boundary_point(tip - np.array(trial.start[:2])).distance
    assert gap > 0.1  # m: the finger starts well away from the box
