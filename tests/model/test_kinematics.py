"""Tests of pushcli.model.kinematics: eqs. (6), (9)-(17) and (22) of the paper.

The paper's matrices A (3b), C (6), B (10a) and D (12) are rebuilt here from the printed
equations, with f_max and m_max kept separate, so that the module's closed forms are checked
against the paper's own products.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference_shapes import IRREGULAR_PENTAGON, MCUBE_HEX, PAPER_BOXES, TRIANGLE

from pushcli.errors import GeometryError
from pushcli.model.kinematics import (
    B_matrix,
    C_matrix,
    D_matrix,
    M_matrix,
    contact_point_velocity,
    contact_wrench,
    object_twist,
    pushing_frame_gains,
    table_twist,
    velocity_direction,
)
from pushcli.model.limit_surface import ellipsoid, ellipsoid_normal, mean_distance

SHAPES = [*PAPER_BOXES, MCUBE_HEX, IRREGULAR_PENTAGON, TRIANGLE]


# --- the paper's matrices, as printed ----------------------------------------------------------


def paper_A(fm: float, mm: float) -> np.ndarray:
    return np.diag([2.0 / fm**2, 2.0 / fm**2, 2.0 / mm**2])  # eq. (3b)


def paper_C(c: np.ndarray) -> np.ndarray:
    return np.array([[1.0, 0.0], [0.0, 1.0], [-c[1], c[0]]])  # eq. (6)


def paper_B(c: np.ndarray, fm: float, mm: float) -> np.ndarray:
    cx, cy = c
    k = mm**2 / fm**2
    return np.array([[2 * (k + cy**2), -2 * cx * cy], [-2 * cx * cy, 2 * (k + cx**2)]])  # eq. (10a)


def paper_D(c: np.ndarray) -> np.ndarray:
    return np.array([[1.0, 0.0, -c[1]], [0.0, 1.0, c[0]]])  # eq. (12)


def paper_M(c: np.ndarray, fm: float, mm: float) -> np.ndarray:
    return mm**2 * paper_A(fm, mm) @ paper_C(c) @ np.linalg.inv(paper_B(c, fm, mm))  # eq. (16)


# --- strategies --------------------------------------------------------------------------------

rhos = st.floats(1e-3, 0.5)
f_maxes = st.floats(1e-2, 1e2)
contacts = st.tuples(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3)).map(np.array)
velocities = st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)).map(np.array)
angles = st.floats(-np.pi, np.pi)


@st.composite
def face_points(draw: st.DrawFn) -> tuple[np.ndarray, float]:
    """A point on some face of some shape, and that shape's rho = mean distance (eq. 2, docs/model.md#eq-2a)."""
    shape = draw(st.sampled_from(SHAPES))
    f = shape.faces
    i = draw(st.integers(0, len(f.start) - 1))
    along = draw(st.floats(0.0, 1.0))
    return f.start[i] + along * (f.end[i] - f.start[i]), mean_distance(shape)


# --- the building blocks -----------------------------------------------------------------------


@given(contacts, rhos, f_maxes)
@settings(max_examples=200)
def test_matrices_are_the_printed_ones(c: np.ndarray, rho: float, fm: float) -> None:
    np.testing.assert_allclose(C_matrix(c), paper_C(c), atol=1e-15)
    np.testing.assert_allclose(D_matrix(c), paper_D(c), atol=1e-15)
    np.testing.assert_allclose(B_matrix(c, rho), paper_B(c, fm, rho * fm), rtol=1e-12, atol=1e-15)


@given(contacts, velocities)
@settings(max_examples=200)
def test_contact_wrench_has_no_moment_about_the_contact(c: np.ndarray, F_C: np.ndarray) -> None:
    F_O = contact_wrench(F_C, c)
    np.testing.assert_allclose(F_O, paper_C(c) @ F_C, atol=1e-15)
    # eq. (4a) with M_c = 0 (eq. 5a): M_o - c x F_c = 0.
    assert F_O[2] - (c[0] * F_C[1] - c[1] * F_C[0]) == pytest.approx(0.0, abs=1e-15)


@given(contacts, velocities, rhos, f_maxes)
@settings(max_examples=200)
def test_velocity_direction_is_the_gradient_of_eq_8(c: np.ndarray, F: np.ndarray, rho: float, fm: float) -> None:
    mm = rho * fm

    def eq_8(F_: np.ndarray) -> float:  # right side of eq. (8), as printed
        return (
            (mm**2 / fm**2 + c[1] ** 2) * F_[0] ** 2
            + (mm**2 / fm**2 + c[0] ** 2) * F_[1] ** 2
            - 2 * c[0] * c[1] * F_[0] * F_[1]
        )

    h = 1e-3
    fd = np.array([(eq_8(F + h * e) - eq_8(F - h * e)) / (2 * h) for e in np.eye(2)])  # exact for a quadratic
    n_c = velocity_direction(F, c, rho)
    np.testing.assert_allclose(n_c, fd, rtol=1e-7, atol=1e-9)  # eq. (9)


# --- eq. (16): M, its defining identities ------------------------------------------------------


@given(contacts, rhos, f_maxes)
@settings(max_examples=200)
def test_M_is_the_papers_product(c: np.ndarray, rho: float, fm: float) -> None:
    # eq. (16): M = m_max^2 A C B^-1, with f_max and m_max = rho f_max chosen freely.
    M = M_matrix(c, rho)
    np.testing.assert_allclose(M, paper_M(c, fm, rho * fm), rtol=1e-9, atol=1e-9 * np.abs(M).max())


@given(contacts, rhos, f_maxes, st.floats(1e-3, 1e3))
@settings(max_examples=200)
def test_only_the_ratio_of_f_max_and_m_max_matters(c: np.ndarray, rho: float, fm: float, k: float) -> None:
    # End of paper Sec. IV: mu_ot and f_n cancel; scaling both semi-axes leaves the motion unchanged.
    reference = paper_M(c, fm, rho * fm)
    np.testing.assert_allclose(paper_M(c, k * fm, k * rho * fm), reference, rtol=1e-8, atol=1e-9)


def test_changing_the_ratio_changes_the_motion() -> None:
    # Counterpart of the test above: rho = m_max / f_max does shape the motion (omega halves or so here).
    c, v_C = np.array([-0.045, 0.02]), np.array([0.01, 0.0])
    omega = object_twist(c, v_C, 0.034434)[2]  # ice tea rho, docs/model.md#eq-2a
    omega_stiffer = object_twist(c, v_C, 2 * 0.034434)[2]
    assert omega < omega_stiffer < 0.0
    assert omega_stiffer / omega < 0.6


@given(face_points(), st.floats(0.25, 4.0))
@settings(max_examples=200)
def test_D_M_is_identity_on_every_face(contact: tuple[np.ndarray, float], rho_factor: float) -> None:
    # docs/model.md#eq-14d: D M = I, the object's contact point moves as the finger does.
    c, rho = contact
    rho *= rho_factor  # a range of rho around the shape's own value
    np.testing.assert_allclose(paper_D(c) @ M_matrix(c, rho), np.eye(2), atol=1e-12)
    np.testing.assert_allclose(D_matrix(c) @ M_matrix(c, rho), np.eye(2), atol=1e-12)


@given(contacts, rhos, velocities)
@settings(max_examples=200)
def test_contact_point_velocity_inverts_object_twist(c: np.ndarray, rho: float, v_C: np.ndarray) -> None:
    np.testing.assert_allclose(contact_point_velocity(object_twist(c, v_C, rho), c), v_C, atol=1e-12)


@given(contacts, rhos, f_maxes, velocities.filter(lambda v: np.hypot(*v) > 1e-6))
@settings(max_examples=200)
def test_alpha_of_eq_15(c: np.ndarray, rho: float, fm: float, v_C: np.ndarray) -> None:
    # eq. (14e) simplifies to alpha = 1 / m_max^2 (eq. 15).
    mm = rho * fm
    alpha = np.linalg.norm(paper_D(c) @ paper_A(fm, mm) @ paper_C(c) @ np.linalg.solve(paper_B(c, fm, mm), v_C))
    assert alpha / np.linalg.norm(v_C) == pytest.approx(1.0 / mm**2, rel=1e-8)


@given(contacts, rhos, velocities, velocities, st.floats(-10.0, 10.0), st.floats(-10.0, 10.0))
@settings(max_examples=200)
def test_twist_is_linear_in_the_push_velocity(
    c: np.ndarray, rho: float, v1: np.ndarray, v2: np.ndarray, a: float, b: float
) -> None:
    # eq. (16) is linear while c does not change: scaling and superposition.
    V1, V2 = object_twist(c, v1, rho), object_twist(c, v2, rho)
    np.testing.assert_allclose(object_twist(c, a * v1, rho), a * V1, atol=1e-12)
    np.testing.assert_allclose(object_twist(c, a * v1 + b * v2, rho), a * V1 + b * V2, atol=1e-10)


@given(contacts, rhos, velocities, angles)
@settings(max_examples=200)
def test_rotating_the_contact_rotates_the_twist(c: np.ndarray, rho: float, v_C: np.ndarray, phi: float) -> None:
    # The limit surface (1c) is isotropic in force: turning contact and push by R turns the twist's linear part.
    R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    V = object_twist(c, v_C, rho)
    V_rot = object_twist(R @ c, R @ v_C, rho)
    np.testing.assert_allclose(V_rot[:2], R @ V[:2], atol=1e-12)
    assert V_rot[2] == pytest.approx(V[2], abs=1e-9)


def test_special_pushes() -> None:
    rho = 0.034434  # ice tea, docs/model.md#eq-2a
    # Push at the centre: pure translation at the finger's velocity.
    np.testing.assert_allclose(M_matrix([0.0, 0.0], rho), [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    # Push along the line through the centre: no rotation, the object follows the finger.
    np.testing.assert_allclose(object_twist([-0.045, 0.0], [0.01, 0.0], rho), [0.01, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(object_twist([0.03, 0.04], [-0.03, -0.04], rho), [-0.03, -0.04, 0.0], atol=1e-15)
    # Push the -x face above the centre towards +x: the box turns clockwise (omega < 0).
    assert object_twist([-0.045, 0.02], [0.01, 0.0], rho)[2] < 0.0


# --- the twist is normal to the limit surface --------------------------------------------------


@given(contacts, rhos, f_maxes, velocities.filter(lambda v: np.hypot(*v) > 1e-6))
@settings(max_examples=200)
def test_twist_is_normal_to_the_limit_surface(c: np.ndarray, rho: float, fm: float, v_C: np.ndarray) -> None:
    mm = rho * fm
    V_O = object_twist(c, v_C, rho)
    # The wrench on the ellipsoid (1c) whose gradient A F_o (3b) is parallel to V_O: F_o = A^-1 V_O, scaled.
    F_O = np.linalg.solve(paper_A(fm, mm), V_O)
    F_O /= np.sqrt(float(ellipsoid(F_O, fm, mm)))
    assert float(ellipsoid(F_O, fm, mm)) == pytest.approx(1.0)
    # Its moment about c is zero: it is C F_c for the finger force F_c = F_o[:2] (eqs. 4a, 5a, 6).
    moment_about_c = F_O[2] - (c[0] * F_O[1] - c[1] * F_O[0])
    assert moment_about_c == pytest.approx(0.0, abs=1e-9 * mm)
    np.testing.assert_allclose(paper_C(c) @ F_O[:2], F_O, rtol=1e-9, atol=1e-9 * mm)
    # A finite-difference gradient of the ellipsoid function at F_o is parallel to V_O.
    steps = np.array([fm, fm, mm]) * 1e-5
    grad = np.array(
        [
            (ellipsoid(F_O + h * e, fm, mm) - ellipsoid(F_O - h * e, fm, mm)) / (2 * h)
            for h, e in zip(steps, np.eye(3), strict=True)
        ]
    )
    weights = np.array([fm, fm, mm])  # compare in units where both semi-axes are 1
    g_unit = grad * weights / np.linalg.norm(grad * weights)
    V_unit = V_O * weights / np.linalg.norm(V_O * weights)
    np.testing.assert_allclose(g_unit, V_unit, atol=1e-6)
    n_o = ellipsoid_normal(F_O, fm, mm)
    np.testing.assert_allclose(n_o * weights / np.linalg.norm(n_o * weights), V_unit, atol=1e-9)
    # And that finger force drives c along v_c (eq. 10a): B F_c is parallel to v_c.
    n_c = velocity_direction(F_O[:2], c, rho)
    assert n_c[0] * v_C[1] - n_c[1] * v_C[0] == pytest.approx(0.0, abs=1e-9 * np.linalg.norm(n_c) * np.linalg.norm(v_C))
    assert n_c @ v_C > 0.0


# --- eq. (22): the pushing frame ---------------------------------------------------------------


@given(contacts.filter(lambda c: np.hypot(*c) > 1e-4), rhos, f_maxes, st.sampled_from([1.0, -1.0]))
@settings(max_examples=200)
def test_eq_22_is_M_in_the_rotated_frame(c: np.ndarray, rho: float, fm: float, side: float) -> None:
    # Rotate the frame (Fig. 9) so that c lies on the new x axis, at +|c| or (turned half a turn) -|c|.
    beta = np.arctan2(c[1], c[0]) + (0.0 if side > 0 else np.pi)
    c_x = side * np.hypot(*c)
    R2 = np.array([[np.cos(beta), -np.sin(beta)], [np.sin(beta), np.cos(beta)]])
    R3 = np.eye(3)
    R3[:2, :2] = R2
    np.testing.assert_allclose(R2 @ [c_x, 0.0], c, atol=1e-12)
    t1, t2 = pushing_frame_gains(c_x, rho)
    M_pushing = np.array([[1.0, 0.0], [0.0, float(t1)], [0.0, float(t2)]])  # eq. (22a)
    M = M_matrix(c, rho)
    np.testing.assert_allclose(R3 @ M_pushing @ R2.T, M, atol=1e-9 * np.abs(M).max())
    # eq. (22b) as printed, with f_max and m_max separate.
    mm = rho * fm
    assert float(t1) == pytest.approx(1.0 / (1.0 + fm**2 * c_x**2 / mm**2), rel=1e-12)
    assert float(t2) == pytest.approx(c_x / (mm**2 / fm**2 + c_x**2), rel=1e-12)
    assert 0.0 < float(t1) <= 1.0
    assert np.sign(float(t2)) == np.sign(c_x)


def test_pushing_frame_gains_broadcast() -> None:
    t1, t2 = pushing_frame_gains(np.array([[-0.045], [0.0]]), np.array([0.03, 0.04, 0.05]))
    assert t1.shape == t2.shape == (2, 3)
    np.testing.assert_allclose(t1[1], 1.0)
    np.testing.assert_allclose(t2[1], 0.0)


# --- eq. (17) and shapes ------------------------------------------------------------------------


@given(contacts, rhos, velocities, angles)
@settings(max_examples=200)
def test_table_twist_is_eq_17(c: np.ndarray, rho: float, v_C: np.ndarray, phi: float) -> None:
    R = np.array([[np.cos(phi), -np.sin(phi), 0.0], [np.sin(phi), np.cos(phi), 0.0], [0.0, 0.0, 1.0]])  # eq. (17)
    np.testing.assert_allclose(table_twist(phi, object_twist(c, v_C, rho)), R @ M_matrix(c, rho) @ v_C, atol=1e-12)


def test_functions_broadcast_over_batches() -> None:
    rng = np.random.default_rng(1)
    c = rng.uniform(-0.1, 0.1, (4, 3, 2))
    v = rng.uniform(-0.1, 0.1, (4, 3, 2))
    rho = rng.uniform(0.01, 0.1, (3,))
    V = object_twist(c, v, rho)
    assert V.shape == (4, 3, 3)
    assert M_matrix(c, rho).shape == (4, 3, 3, 2)
    assert B_matrix(c, rho).shape == (4, 3, 2, 2)
    assert C_matrix(c).shape == (4, 3, 3, 2)
    assert D_matrix(c).shape == (4, 3, 2, 3)
    for i in range(4):
        for j in range(3):
            np.testing.assert_allclose(V[i, j], M_matrix(c[i, j], rho[j]) @ v[i, j], atol=1e-15)


def test_bad_shapes_raise_geometry_error() -> None:
    with pytest.raises(GeometryError, match=r"p_OC must have shape \(\.\.\., 2\), got \(3,\)"):
        M_matrix([0.0, 0.0, 0.0], 0.03)
    with pytest.raises(GeometryError, match="F_C"):
        contact_wrench([1.0], [0.0, 0.0])
