"""Tests of pushcli.model.se2: planar poses, their composition, inversion and action on points."""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from pushcli.errors import GeometryError
from pushcli.model.se2 import (
    compose,
    invert,
    rotate,
    rotate_twist,
    rotation,
    to_frame,
    transform_points,
    wrap_angle,
)

coord = st.floats(-10.0, 10.0, allow_nan=False)
angle = st.floats(-20.0, 20.0, allow_nan=False)  # several turns: inputs need not be wrapped
poses = st.tuples(coord, coord, angle).map(np.array)
points = st.tuples(coord, coord).map(np.array)


def homogeneous(X: np.ndarray) -> np.ndarray:
    """3x3 homogeneous matrix of a pose, built independently of the module."""
    c, s = np.cos(X[2]), np.sin(X[2])
    return np.array([[c, -s, X[0]], [s, c, X[1]], [0.0, 0.0, 1.0]])


def assert_pose_close(X: np.ndarray, Y: np.ndarray, atol: float = 1e-9) -> None:
    np.testing.assert_allclose(X[..., :2], Y[..., :2], atol=atol)
    np.testing.assert_allclose(wrap_angle(X[..., 2] - Y[..., 2]), 0.0, atol=atol)


# --- wrap_angle -------------------------------------------------------------------------------


@given(st.floats(-1e4, 1e4, allow_nan=False))
@settings(max_examples=200)
def test_wrap_angle_lands_in_half_open_interval_and_differs_by_whole_turns(theta: float) -> None:
    wrapped = float(wrap_angle(theta))
    assert -np.pi <= wrapped < np.pi
    turns = (theta - wrapped) / (2.0 * np.pi)
    assert turns == pytest.approx(round(turns), abs=1e-9)


def test_wrap_angle_known_values() -> None:
    # [-pi, pi) is half-open: +pi maps to -pi (module docstring); the others by hand.
    np.testing.assert_allclose(
        wrap_angle([0.0, np.pi, -np.pi, 3.0 * np.pi / 2.0, -3.0 * np.pi / 2.0, 7.0]),
        [0.0, -np.pi, -np.pi, -np.pi / 2.0, np.pi / 2.0, 7.0 - 2.0 * np.pi],
        atol=1e-12,
    )


def test_wrap_angle_keeps_shape() -> None:
    assert wrap_angle(np.zeros((3, 4))).shape == (3, 4)


# --- rotation / rotate ------------------------------------------------------------------------


@given(angle)
@settings(max_examples=100)
def test_rotation_is_a_proper_rotation(theta: float) -> None:
    R = rotation(theta)
    np.testing.assert_allclose(R @ R.T, np.eye(2), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)


@given(angle, points)
@settings(max_examples=100)
def test_rotate_equals_rotation_matrix_product(theta: float, v: np.ndarray) -> None:
    np.testing.assert_allclose(rotate(theta, v), rotation(theta) @ v, atol=1e-12)


def test_rotate_quarter_turn_by_hand() -> None:
    # A quarter turn counter-clockwise maps x to y and y to -x.
    np.testing.assert_allclose(rotate(np.pi / 2.0, [[1.0, 0.0], [0.0, 1.0]]), [[0.0, 1.0], [-1.0, 0.0]], atol=1e-15)


# --- compose / invert -------------------------------------------------------------------------


def test_compose_by_hand() -> None:
    # B sits at (1, 0) turned a quarter turn; C sits 1 m along B's x axis, i.e. along A's y.
    np.testing.assert_allclose(compose([1.0, 0.0, np.pi / 2.0], [1.0, 0.0, 0.0]), [1.0, 1.0, np.pi / 2.0], atol=1e-15)


@given(poses)
@settings(max_examples=200)
def test_compose_with_inverse_is_identity(X_AB: np.ndarray) -> None:
    assert_pose_close(compose(X_AB, invert(X_AB)), np.zeros(3))
    assert_pose_close(compose(invert(X_AB), X_AB), np.zeros(3))


@given(poses)
@settings(max_examples=200)
def test_invert_is_an_involution(X_AB: np.ndarray) -> None:
    assert_pose_close(invert(invert(X_AB)), X_AB)


@given(poses, poses)
@settings(max_examples=200)
def test_compose_matches_homogeneous_matrix_product(X_AB: np.ndarray, X_BC: np.ndarray) -> None:
    expected = homogeneous(X_AB) @ homogeneous(X_BC)
    np.testing.assert_allclose(homogeneous(compose(X_AB, X_BC)), expected, atol=1e-9)
    np.testing.assert_allclose(homogeneous(invert(X_AB)), np.linalg.inv(homogeneous(X_AB)), atol=1e-9)


@given(poses, poses, poses)
@settings(max_examples=200)
def test_compose_is_associative(X_AB: np.ndarray, X_BC: np.ndarray, X_CD: np.ndarray) -> None:
    assert_pose_close(compose(compose(X_AB, X_BC), X_CD), compose(X_AB, compose(X_BC, X_CD)), atol=1e-8)


@given(poses)
@settings(max_examples=100)
def test_compose_wraps_its_angle(X_AB: np.ndarray) -> None:
    theta = float(compose(X_AB, X_AB)[2])
    assert -np.pi <= theta < np.pi


# --- transform_points / rotate_twist ---------------------------------------------------------


@given(poses, poses, points)
@settings(max_examples=200)
def test_transform_points_is_consistent_with_compose(X_AB: np.ndarray, X_BC: np.ndarray, p_C: np.ndarray) -> None:
    via_B = transform_points(X_AB, transform_points(X_BC, p_C))
    np.testing.assert_allclose(transform_points(compose(X_AB, X_BC), p_C), via_B, atol=1e-9)
    expected = (homogeneous(X_AB) @ homogeneous(X_BC) @ np.append(p_C, 1.0))[:2]
    np.testing.assert_allclose(via_B, expected, atol=1e-9)


@given(poses, points)
@settings(max_examples=200)
def test_transform_points_round_trip(X_AB: np.ndarray, p_B: np.ndarray) -> None:
    np.testing.assert_allclose(transform_points(invert(X_AB), transform_points(X_AB, p_B)), p_B, atol=1e-9)


@given(angle, st.tuples(coord, coord, coord).map(np.array))
@settings(max_examples=100)
def test_rotate_twist_is_the_block_rotation_of_eq_17(theta: float, V_B: np.ndarray) -> None:
    # paper eq. (17): R = [[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]]
    R = np.array([[np.cos(theta), -np.sin(theta), 0.0], [np.sin(theta), np.cos(theta), 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(rotate_twist(theta, V_B), R @ V_B, atol=1e-12)


@given(arrays(float, (4, 5, 3), elements=st.floats(-5.0, 5.0)), arrays(float, (5, 3), elements=st.floats(-5.0, 5.0)))
@settings(max_examples=30)
def test_functions_broadcast_over_batch_dimensions(X_AB: np.ndarray, X_BC: np.ndarray) -> None:
    batch = compose(X_AB, X_BC)
    assert batch.shape == (4, 5, 3)
    assert invert(X_AB).shape == (4, 5, 3)
    assert transform_points(X_AB, X_BC[..., :2]).shape == (4, 5, 2)
    for i in range(4):
        for j in range(5):
            np.testing.assert_allclose(batch[i, j], compose(X_AB[i, j], X_BC[j]), atol=1e-12)


@pytest.mark.parametrize(
    ("call", "shape"),
    [
        (lambda: compose([0.0, 0.0], [0.0, 0.0, 0.0]), "(2,)"),
        (lambda: invert(1.0), "()"),
        (lambda: rotate(0.0, [1.0, 2.0, 3.0]), "(3,)"),
        (lambda: transform_points(np.zeros((2, 4)), [0.0, 0.0]), "(2, 4)"),
        (lambda: rotate_twist(0.0, [0.0, 0.0]), "(2,)"),
    ],
)
def test_bad_shapes_raise_geometry_error_quoting_the_shape(call: Callable[[], object], shape: str) -> None:
    with pytest.raises(GeometryError, match=re.escape(f"got {shape}")):
        call()
    assert issubclass(GeometryError, ValueError)


def test_to_frame_is_the_inverse_of_transform_points() -> None:
    rng = np.random.default_rng(4)
    X_AB = np.column_stack([rng.uniform(-1, 1, (50, 2)), rng.uniform(-np.pi, np.pi, 50)])
    p_A = rng.uniform(-1, 1, (50, 2))
    p_B = to_frame(X_AB, p_A)
    np.testing.assert_allclose(transform_points(X_AB, p_B), p_A, atol=1e-12)
    # A point one unit along B's x axis, seen from A, is (1, 0) in B.
    X = np.array([0.3, -0.2, np.pi / 2])
    np.testing.assert_allclose(to_frame(X, [0.3, 0.8]), [1.0, 0.0], atol=1e-12)
