"""The simulator stays sane over the config space: light and heavy, slippery and grippy, long and thin."""

from __future__ import annotations

import numpy as np
import pytest
from simdrive import approach, behind, drive, trial

from pushcli.model.se2 import invert, transform_points
from pushcli.sim.world import World


@pytest.mark.parametrize("mass", [0.01, 0.4, 10.0])
@pytest.mark.parametrize("mu", [0.05, 1.2])
@pytest.mark.parametrize("size", [(0.09, 0.09), (0.03, 0.18), (0.18, 0.03)])
def test_scripted_push_does_not_diverge(mass: float, mu: float, size: tuple[float, float]) -> None:
    spec = trial(
        "start=[0.6, 0.0, 0.0]",
        f"object.mass={mass}",
        f"object.shape={{type: rectangle, size: [{size[0]}, {size[1]}]}}",
        f"object.friction={{table: {{static: {mu}, kinetic: {0.8 * mu}}}, finger: {{static: 0.7, kinetic: 0.6}}}}",
    )
    world = World(spec)
    approach(world, behind(spec, 0.3 * size[1] / 2))
    samples = drive(world, np.array([0.03, 0.01]), 2.0)
    assert np.isfinite(samples).all()
    radius = spec.robot.finger.radius
    for row in samples[::6]:
        finger_O = transform_points(invert(row[1:4]), row[4:6])
        gap = float(spec.object.shape.closest_boundary_point(finger_O).distance)
        assert gap > 0.5 * radius, f"the finger sank {radius - gap:.4f} m into the object"
    speed = np.hypot(*np.diff(samples[:, 1:3], axis=0).T) / np.diff(samples[:, 0])
    assert speed.max() < 0.5  # m/s: the finger moves at 3 cm/s; nothing may fly off
