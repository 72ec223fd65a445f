"""Tests of pushcli.model.arm: forward kinematics, Jacobian, joint limits and reachability."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushcli.errors import GeometryError
from pushcli.model.arm import ArmGeometry, fingertip, jacobian, link_points, reachable, within_limits

FULL = (-np.pi, np.pi)
TWO_LINK = ArmGeometry(base=(0.1, -0.2, np.pi / 2.0), links=(0.3, 0.2), joint_limits=((-2.0, 2.5), (-2.6, 2.6)))
THREE_LINK = ArmGeometry(
    base=(-0.3, 0.4, -0.7), links=(0.3, 0.25, 0.1), joint_limits=((-2.0, 2.5), (-2.6, 2.6), (-1.5, 1.5))
)
FOUR_LINK = ArmGeometry(base=(0.0, 0.0, 0.3), links=(0.3, 0.25, 0.1, 0.05), joint_limits=(FULL, FULL, FULL, FULL))


def test_forward_kinematics_of_a_known_posture() -> None:
    # By hand: link angles pi/2 + pi/6 = 120 deg and 120 - 90 = 30 deg.
    # elbow = (0.1, -0.2) + 0.3 (cos 120, sin 120) = (-0.05, -0.2 + 0.15 sqrt 3)
    # tip = elbow + 0.2 (cos 30, sin 30) = (-0.05 + 0.1 sqrt 3, -0.1 + 0.15 sqrt 3)
    q = [np.pi / 6.0, -np.pi / 2.0]
    s3 = np.sqrt(3.0)
    np.testing.assert_allclose(
        link_points(TWO_LINK, q),
        [[0.1, -0.2], [-0.05, -0.2 + 0.15 * s3], [-0.05 + 0.1 * s3, -0.1 + 0.15 * s3]],
        atol=1e-15,
    )
    np.testing.assert_allclose(fingertip(TWO_LINK, q), [-0.05 + 0.1 * s3, -0.1 + 0.15 * s3], atol=1e-15)


def test_stretched_arm_reaches_its_full_length_along_the_base_axis() -> None:
    theta = THREE_LINK.base[2]
    expected = np.array(THREE_LINK.base[:2]) + 0.65 * np.array([np.cos(theta), np.sin(theta)])  # 0.3 + 0.25 + 0.1
    np.testing.assert_allclose(fingertip(THREE_LINK, [0.0, 0.0, 0.0]), expected, atol=1e-15)
    assert THREE_LINK.reach == pytest.approx(0.65)


@pytest.mark.parametrize("arm", [TWO_LINK, THREE_LINK, FOUR_LINK], ids=["2", "3", "4"])
@given(data=st.data())
@settings(max_examples=50)
def test_jacobian_matches_finite_differences(arm: ArmGeometry, data: st.DataObject) -> None:
    n = len(arm.links)
    q = np.array(data.draw(st.lists(st.floats(-np.pi, np.pi), min_size=n, max_size=n)))
    h = 1e-6
    fd = np.stack([(fingertip(arm, q + h * e) - fingertip(arm, q - h * e)) / (2 * h) for e in np.eye(n)], axis=-1)
    np.testing.assert_allclose(jacobian(arm, q), fd, atol=1e-9)  # central differences: O(h^2) ~ 1e-12


def test_kinematics_broadcast_over_postures() -> None:
    rng = np.random.default_rng(3)
    q = rng.uniform(-1.0, 1.0, (4, 5, 3))
    assert link_points(THREE_LINK, q).shape == (4, 5, 4, 2)
    assert fingertip(THREE_LINK, q).shape == (4, 5, 2)
    J = jacobian(THREE_LINK, q)
    assert J.shape == (4, 5, 2, 3)
    np.testing.assert_allclose(J[2, 3], jacobian(THREE_LINK, q[2, 3]), atol=1e-15)
    np.testing.assert_allclose(fingertip(THREE_LINK, q)[1, 4], fingertip(THREE_LINK, q[1, 4]), atol=1e-15)


def test_within_limits() -> None:
    q = [[0.0, 0.0], [2.5, -2.6], [2.51, 0.0], [0.0, -2.7]]
    np.testing.assert_array_equal(within_limits(TWO_LINK, q), [True, True, False, False])
    np.testing.assert_array_equal(within_limits(TWO_LINK, q, tol=0.2), [True, True, True, True])


# --- reachability ----------------------------------------------------------------------------------


def _random_postures(arm: ArmGeometry, count: int, margin: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = rng.uniform(arm.lower + margin, arm.upper - margin, (count, len(arm.links)))
    return q[np.abs(np.sin(q[:, 1])) > 0.3]  # keep the elbow away from straight/folded (singular)


def test_fk_of_in_limit_postures_is_reachable_two_links() -> None:
    # Two links are solved in closed form: every in-limit posture must be found.
    q = _random_postures(TWO_LINK, 500, margin=1e-3, seed=0)
    assert within_limits(TWO_LINK, q).all()
    assert reachable(TWO_LINK, fingertip(TWO_LINK, q)).all()


@pytest.mark.parametrize(("arm", "steps"), [(THREE_LINK, 360), (FOUR_LINK, 72)], ids=["3", "4"])
def test_fk_of_in_limit_postures_is_reachable_more_links(arm: ArmGeometry, steps: int) -> None:
    # Extra links are scanned on a grid of angle_steps absolute angles; postures 0.1 rad inside the limits
    # and away from the elbow singularity leave a range of wrist angles much wider than the grid step.
    q = _random_postures(arm, 100, margin=0.1, seed=1)
    assert reachable(arm, fingertip(arm, q), angle_steps=steps).all()


@pytest.mark.parametrize(("arm", "steps"), [(TWO_LINK, 360), (THREE_LINK, 360), (FOUR_LINK, 36)], ids=["2", "3", "4"])
def test_points_beyond_full_reach_are_unreachable(arm: ArmGeometry, steps: int) -> None:
    directions = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
    p = np.array(arm.base[:2]) + arm.reach * (1.0 + 1e-3) * np.stack([np.cos(directions), np.sin(directions)], -1)
    assert not reachable(arm, p, angle_steps=steps).any()


def test_joint_limits_and_the_inner_hole_make_points_unreachable() -> None:
    narrow = ArmGeometry(base=(0.0, 0.0, 0.0), links=(0.3, 0.2), joint_limits=((-0.5, 0.5), (-0.5, 0.5)))
    free = ArmGeometry(base=(0.0, 0.0, 0.0), links=(0.3, 0.2), joint_limits=(FULL, FULL))
    behind = [-0.45, 0.0]  # within reach, but only with the first joint turned half a turn
    inner = [0.05, 0.0]  # closer than l1 - l2 = 0.1 m: no posture gets there
    np.testing.assert_array_equal(reachable(narrow, [behind, inner]), [False, False])
    np.testing.assert_array_equal(reachable(free, [behind, inner]), [True, False])


def test_reachable_keeps_the_batch_shape_and_checks_it() -> None:
    assert reachable(TWO_LINK, np.zeros((3, 4, 2))).shape == (3, 4)
    with pytest.raises(GeometryError, match=r"got \(3,\)"):
        reachable(TWO_LINK, [0.0, 0.0, 0.0])


@pytest.mark.parametrize(
    ("links", "limits", "match"),
    [
        ((0.3,), ((-1.0, 1.0),), "2 to 4 links"),
        ((0.3, 0.2, 0.1, 0.1, 0.1), ((-1.0, 1.0),) * 5, "2 to 4 links"),
        ((0.3, 0.2), ((-1.0, 1.0),), "one joint limit per link"),
        ((0.3, 0.0), ((-1.0, 1.0), (-1.0, 1.0)), "link lengths must be > 0"),
        ((0.3, 0.2), ((1.0, -1.0), (-1.0, 1.0)), "lower < upper"),
    ],
)
def test_arm_geometry_validates(links: tuple[float, ...], limits: tuple[tuple[float, float], ...], match: str) -> None:
    with pytest.raises(GeometryError, match=match):
        ArmGeometry(base=(0.0, 0.0, 0.0), links=links, joint_limits=limits)
