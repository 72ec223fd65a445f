"""Tests of pushcli.model.contact: friction cone (18), velocity cone (19), scaling (21), stick/slip (20).

Convention (module docstring): ``x_in = -n`` points into the object, ``t_left = rot90(x_in)``;
``SLIDE_LEFT`` means the finger slips towards ``t_left`` relative to the object. The independent
check used throughout is physical: the finger force that causes a contact velocity ``v`` is
``F = B^-1 v`` (eq. 10a, rebuilt here from the paper), and it must lie inside the friction cone
when the finger sticks and on the cone edge of the slip side when it slides.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from reference_shapes import IRREGULAR_PENTAGON, MCUBE_HEX, PAPER_BOXES

from pushcli.model.contact import (
    ContactState,
    contact_axes,
    finger_contact,
    friction_cone_edges,
    inside_friction_cone,
    scale_to_finger,
    velocity_cone_edges,
)
from pushcli.model.limit_surface import mean_distance
from pushcli.model.shapes import Rectangle

SHAPES = [*PAPER_BOXES, MCUBE_HEX, IRREGULAR_PENTAGON]
#: Finger-object coefficients up to 1 cover paper Table I (0.567 to 0.938).
MU = st.floats(0.05, 1.0)
#: Up to 3, where a velocity-cone edge can point out of the face near a corner (mu > ~1.2).
MU_WIDE = st.floats(0.05, 3.0)
#: A contact point, the outward normal of its face (frame O) and the shape's rho (m).
Contact = tuple[np.ndarray, np.ndarray, float]
#: Angle (rad) by which test velocities are turned off a cone edge.
DELTA = 1e-3


def paper_B(c: np.ndarray, rho: float) -> np.ndarray:
    cx, cy = c
    return 2.0 * np.array([[rho**2 + cy**2, -cx * cy], [-cx * cy, rho**2 + cx**2]])  # eq. (10a), rho = m/f


def turn(v: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def cross(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def force_ratio(F: np.ndarray, n: np.ndarray) -> tuple[float, float]:
    """Normal (into the object) and left-tangential parts of a finger force, by hand."""
    x_in = -n
    t_left = np.array([-x_in[1], x_in[0]])
    return float(F @ x_in), float(F @ t_left)


@st.composite
def face_contacts(draw: st.DrawFn) -> Contact:
    """A contact point on some face of some shape, the face's outward normal and the shape's rho."""
    shape = draw(st.sampled_from(SHAPES))
    f = shape.faces
    i = draw(st.integers(0, len(f.start) - 1))
    along = draw(st.floats(0.0, 1.0))
    return f.start[i] + along * (f.end[i] - f.start[i]), f.normal[i], mean_distance(shape)


# --- axes and cones ------------------------------------------------------------------------------


def test_contact_axes_of_the_rectangle_faces() -> None:
    # Module docstring: x_in = -n, t_left = x_in turned +90 degrees.
    n = Rectangle((0.2, 0.1)).faces.normal  # -y, +x, +y, -x
    x_in, t_left = contact_axes(n)
    np.testing.assert_allclose(x_in, [[0.0, 1.0], [-1.0, 0.0], [0.0, -1.0], [1.0, 0.0]], atol=1e-15)
    np.testing.assert_allclose(t_left, [[-1.0, 0.0], [0.0, -1.0], [1.0, 0.0], [0.0, 1.0]], atol=1e-15)


def test_friction_cone_edges_are_eq_18() -> None:
    # On the -x face the inward normal is +x, so eq. (18b) reads F = [F_perp, +-mu F_perp] directly.
    mu = 0.693  # ice tea finger-object static, paper Table I
    F_left, F_right = friction_cone_edges([-1.0, 0.0], mu)
    np.testing.assert_allclose(F_left, [1.0, mu])
    np.testing.assert_allclose(F_right, [1.0, -mu])


@given(face_contacts(), MU)
@settings(max_examples=200)
def test_friction_cone_edges_lie_on_the_cone(contact: Contact, mu: float) -> None:
    _, n, _ = contact
    for F, sign in zip(friction_cone_edges(n, mu), (1.0, -1.0), strict=True):
        normal, tangential = force_ratio(F, n)
        assert normal == pytest.approx(1.0)
        assert tangential == pytest.approx(sign * mu)


def test_inside_friction_cone() -> None:
    n, mu = np.array([-1.0, 0.0]), 0.693  # -x face; ice tea finger-object static, paper Table I
    F_left, F_right = friction_cone_edges(n, mu)
    forces = [
        [1.0, 0.0],  # straight in
        F_left * (1 - 1e-9) + [1e-9, 0.0],  # just inside each edge
        F_right * (1 - 1e-9) + [1e-9, 0.0],
        [1.0, 0.7],  # just beyond each edge: |F_par| / F_perp = 0.7 > 0.693
        [1.0, -0.7],
        [-1.0, 0.0],  # pulling
        [0.0, 0.0],  # no force: does not press into the face
    ]
    np.testing.assert_array_equal(inside_friction_cone(forces, n, mu), [True, True, True, False, False, False, False])


def test_velocity_cone_edges_are_eq_19() -> None:
    # paper eq. (19) for the -x face (inward normal +x), F_perp = 1, rho = m_max / f_max.
    rho, mu = 0.034434, 0.693  # ice tea: docs/model.md#eq-2a and paper Table I
    cx, cy = -0.045, 0.021
    n_max = [2 * (rho**2 + cy**2) - 2 * cx * cy * mu, -2 * cx * cy + 2 * (rho**2 + cx**2) * mu]
    n_min = [2 * (rho**2 + cy**2) + 2 * cx * cy * mu, -2 * cx * cy - 2 * (rho**2 + cx**2) * mu]
    n_left, n_right = velocity_cone_edges([cx, cy], [-1.0, 0.0], rho, mu)
    np.testing.assert_allclose(n_left, n_max, rtol=1e-12)
    np.testing.assert_allclose(n_right, n_min, rtol=1e-12)


@given(face_contacts(), MU, st.floats(-np.pi, np.pi))
@settings(max_examples=200)
def test_velocity_cone_edges_turn_with_the_world(contact: Contact, mu: float, phi: float) -> None:
    c, n, rho = contact
    edges = velocity_cone_edges(c, n, rho, mu)
    turned = velocity_cone_edges(turn(c, phi), turn(n, phi), rho, mu)
    for a, b in zip(edges, turned, strict=True):
        np.testing.assert_allclose(b, turn(a, phi), atol=1e-12)


@given(face_contacts(), st.tuples(st.floats(-1, 1), st.floats(-1, 1)).map(np.array), st.floats(-0.1, 0.1))
@settings(max_examples=200)
def test_scale_to_finger_matches_the_normal_speed(contact: Contact, n_C: np.ndarray, v_in: float) -> None:
    _, n, _ = contact
    x_in = -n
    assume(abs(n_C @ x_in) > 1e-6)
    v_F = v_in * x_in + 0.3 * np.array([-x_in[1], x_in[0]])  # any tangential part
    v_C = scale_to_finger(n_C, n, v_F)
    assert v_C @ x_in == pytest.approx(v_in, abs=1e-12)  # eq. (21a)
    assert cross(v_C, n_C) == pytest.approx(0.0, abs=1e-12)  # eq. (21b): along n_c


def test_scale_to_finger_is_zero_without_an_inward_part() -> None:
    np.testing.assert_array_equal(scale_to_finger([0.0, 1.0], [1.0, 0.0], [-0.01, 0.0]), [0.0, 0.0])


# --- stick or slip at the cone edges --------------------------------------------------------------


@given(face_contacts(), MU, st.floats(1e-4, 0.1))
@settings(max_examples=200)
def test_stick_and_slip_around_each_cone_edge(contact: Contact, mu: float, speed: float) -> None:
    c, n, rho = contact
    x_in = -n
    t_left = np.array([-x_in[1], x_in[0]])
    left, right = (unit(e) for e in velocity_cone_edges(c, n, rho, mu))
    # Keep the turned velocities pushing and the cone wider than the turn (true for mu <= 1 on these shapes).
    assume(left @ x_in > 10 * DELTA and right @ x_in > 10 * DELTA)
    assume(cross(right, left) > 10 * DELTA)  # left is counter-clockwise of right
    B = paper_B(c, rho)
    for edge, outward, slide in ((left, 1.0, ContactState.SLIDE_LEFT), (right, -1.0, ContactState.SLIDE_RIGHT)):
        inside = speed * turn(edge, -outward * DELTA)
        got = finger_contact(c, n, inside, rho, mu)
        assert got.state == ContactState.STICK
        np.testing.assert_allclose(got.v_C, inside, atol=1e-15)
        np.testing.assert_allclose(got.v_slide, 0.0, atol=1e-15)
        F_C = np.linalg.solve(B, got.v_C)
        F_normal, F_tangential = force_ratio(F_C, n)
        assert F_normal > 0.0 and abs(F_tangential) < mu * F_normal  # strictly inside the friction cone
        assert inside_friction_cone(F_C, n, mu)

        outside = speed * turn(edge, outward * DELTA)
        assert not inside_friction_cone(np.linalg.solve(B, outside), n, mu)  # sticking would need this force
        got = finger_contact(c, n, outside, rho, mu)
        assert got.state == slide
        assert got.v_slide @ n == pytest.approx(0.0, abs=1e-12 * speed)  # the slip is tangential
        assert got.v_C @ x_in == pytest.approx(outside @ x_in, rel=1e-12)  # eq. (21): same normal speed
        np.testing.assert_allclose(got.v_C + got.v_slide, outside, atol=1e-15)  # eq. (20)
        assert cross(got.v_C, edge) == pytest.approx(0.0, abs=1e-12 * speed)  # along the edge
        assert got.v_C @ edge > 0.0
        assert np.sign(got.v_slide @ t_left) == outward  # SLIDE_LEFT slips towards t_left
        F_normal, F_tangential = force_ratio(np.linalg.solve(B, got.v_C), n)
        assert F_normal > 0.0
        assert F_tangential == pytest.approx(outward * mu * F_normal, rel=1e-9)  # on that side's cone edge


@given(face_contacts(), MU_WIDE, st.floats(-np.pi / 2 + 1e-3, np.pi / 2 - 1e-3), st.floats(1e-4, 0.1))
@settings(max_examples=300)
def test_state_matches_the_force_that_would_be_needed(
    contact: Contact,
    mu: float,
    heading: float,
    speed: float,
) -> None:
    c, n, rho = contact
    x_in = -n
    v_F = speed * turn(x_in, heading)  # any pushing direction
    B = paper_B(c, rho)
    # Independent classification: angle of F = B^-1 v_F from the inward normal against atan(mu).
    F_normal, F_tangential = force_ratio(np.linalg.solve(B, v_F), n)
    psi = np.arctan2(F_tangential, F_normal)
    assume(abs(abs(psi) - np.arctan(mu)) > 1e-9)  # not on an edge, where rounding decides
    expected = ContactState.STICK
    if psi > np.arctan(mu):
        expected = ContactState.SLIDE_LEFT
    elif psi < -np.arctan(mu):
        expected = ContactState.SLIDE_RIGHT
    got = finger_contact(c, n, v_F, rho, mu)
    assert got.state == expected
    F_normal, F_tangential = force_ratio(np.linalg.solve(B, got.v_C), n)
    assert F_normal > 0.0  # a finger can only push
    if expected == ContactState.STICK:
        np.testing.assert_allclose(got.v_C, v_F, atol=1e-15)
        assert abs(F_tangential) <= mu * F_normal * (1 + 1e-12)
    else:
        assert abs(F_tangential) == pytest.approx(mu * F_normal, rel=1e-9)
        assert np.sign(F_tangential) == (1.0 if expected == ContactState.SLIDE_LEFT else -1.0)
    assert got.v_slide @ n == pytest.approx(0.0, abs=1e-12 * speed)
    assert got.v_C @ x_in == pytest.approx(v_F @ x_in, rel=1e-12)


@given(face_contacts(), MU, st.floats(0.0, 0.1), st.floats(-0.1, 0.1))
@settings(max_examples=200)
def test_separate_when_not_moving_into_the_face(contact: Contact, mu: float, away: float, sideways: float) -> None:
    c, n, rho = contact
    x_in = -n
    v_F = -away * x_in + sideways * np.array([-x_in[1], x_in[0]])
    got = finger_contact(c, n, v_F, rho, mu)
    assert got.state == ContactState.SEPARATE
    np.testing.assert_array_equal(got.v_C, 0.0)  # no push, the object does not move
    np.testing.assert_array_equal(got.v_slide, 0.0)


# --- static vs kinetic finger friction ----------------------------------------------------------


@given(face_contacts(), st.floats(0.1, 1.0), st.floats(0.3, 0.95), st.floats(1e-4, 0.1))
@settings(max_examples=200)
def test_kinetic_coefficient_sets_the_sliding_edge(
    contact: Contact,
    mu_stick: float,
    kinetic_fraction: float,
    speed: float,
) -> None:
    c, n, rho = contact
    x_in = -n
    mu_slide = kinetic_fraction * mu_stick
    B = paper_B(c, rho)
    static_left, static_right = (unit(e) for e in velocity_cone_edges(c, n, rho, mu_stick))
    kinetic_left, kinetic_right = (unit(e) for e in velocity_cone_edges(c, n, rho, mu_slide))
    assume(min(e @ x_in for e in (static_left, static_right)) > 10 * DELTA)
    assume(cross(kinetic_left, static_left) > 2 * DELTA and cross(static_right, kinetic_right) > 2 * DELTA)
    for static_edge, kinetic_edge, outward, slide in (
        (static_left, kinetic_left, 1.0, ContactState.SLIDE_LEFT),
        (static_right, kinetic_right, -1.0, ContactState.SLIDE_RIGHT),
    ):
        # Beyond the static edge: slides, and the object's point moves along the kinetic edge.
        v_F = speed * turn(static_edge, outward * DELTA)
        got = finger_contact(c, n, v_F, rho, mu_stick, mu_slide)
        assert got.state == slide
        assert got.v_C @ x_in == pytest.approx(v_F @ x_in, rel=1e-12)
        assert cross(got.v_C, kinetic_edge) == pytest.approx(0.0, abs=1e-12 * speed)
        F_normal, F_tangential = force_ratio(np.linalg.solve(B, got.v_C), n)
        assert F_tangential == pytest.approx(outward * mu_slide * F_normal, rel=1e-9)
        # The kinetic coefficient changes the motion, not just a label.
        assert not np.allclose(got.v_C, finger_contact(c, n, v_F, rho, mu_stick).v_C, rtol=1e-6, atol=0.0)
        # Between the kinetic and the static edge: still sticks (static friction decides).
        v_between = speed * turn(static_edge, -outward * DELTA)
        got = finger_contact(c, n, v_between, rho, mu_stick, mu_slide)
        assert got.state == ContactState.STICK
        np.testing.assert_allclose(got.v_C, v_between, atol=1e-15)


def test_mu_slide_defaults_to_mu_stick() -> None:
    c, n, rho, mu = np.array([-0.045, 0.03]), np.array([-1.0, 0.0]), 0.034434, 0.693  # docs/model.md#eq-2a, Table I
    v_F = np.array([0.01, 0.02])  # steep: beyond the left cone edge
    a, b = finger_contact(c, n, v_F, rho, mu), finger_contact(c, n, v_F, rho, mu, mu)
    assert a.state == ContactState.SLIDE_LEFT
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)


# --- world rotation, batches --------------------------------------------------------------------


@given(face_contacts(), MU_WIDE, st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi), st.floats(1e-4, 0.1))
@settings(max_examples=200)
def test_finger_contact_turns_with_the_world(
    contact: Contact,
    mu: float,
    heading: float,
    phi: float,
    speed: float,
) -> None:
    c, n, rho = contact
    v_F = speed * turn(-n, heading)
    got = finger_contact(c, n, v_F, rho, mu)
    turned = finger_contact(turn(c, phi), turn(n, phi), turn(v_F, phi), rho, mu)
    # Near an edge or the tangent, rounding may flip the state; otherwise everything turns along.
    F_normal, F_tangential = force_ratio(np.linalg.solve(paper_B(c, rho), v_F), n)
    assume(abs(abs(np.arctan2(F_tangential, F_normal)) - np.arctan(mu)) > 1e-9 and abs(np.cos(heading)) > 1e-9)
    assert turned.state == got.state
    np.testing.assert_allclose(turned.v_C, turn(got.v_C, phi), atol=1e-12 * speed + 1e-15)
    np.testing.assert_allclose(turned.v_slide, turn(got.v_slide, phi), atol=1e-12 * speed + 1e-15)


def test_finger_contact_broadcasts_over_velocities() -> None:
    c, n, rho, mu = np.array([-0.045, 0.03]), np.array([-1.0, 0.0]), 0.034434, 0.693  # docs/model.md#eq-2a, Table I
    v_F = np.array([[0.01, 0.0], [0.01, 0.02], [0.01, -0.02], [-0.01, 0.0]])
    got = finger_contact(c, n, v_F, rho, mu)
    assert got.state.shape == (4,)
    assert got.v_C.shape == got.v_slide.shape == (4, 2)
    for k in range(4):
        one = finger_contact(c, n, v_F[k], rho, mu)
        assert got.state[k] == one.state
        np.testing.assert_allclose(got.v_C[k], one.v_C, atol=1e-15)
    # Straight in: stick; steep either way: slide on that side; pulling away: separate.
    np.testing.assert_array_equal(
        got.state,
        [ContactState.STICK, ContactState.SLIDE_LEFT, ContactState.SLIDE_RIGHT, ContactState.SEPARATE],
    )


# --- high finger friction ---------------------------------------------------------------------------


def test_high_friction_near_a_corner_slides_on_the_side_the_force_says() -> None:
    """With mu_stick above ~1.55 near a corner of the ice tea box, the left velocity-cone edge points
    out of the face. A finger moving in and steeply to the right must then slide RIGHT (the force it
    would need, B^-1 v, lies beyond the right edge of the friction cone) and drive c along the right
    edge; it must never be given a pulling force.
    """
    rho, mu = 0.034434, 2.0  # rho: ice tea, docs/model.md#eq-2a; mu beyond Table I but not rejected anywhere
    c, n = np.array([0.045, 0.04]), np.array([1.0, 0.0])  # +x face, 5 mm from the corner
    v_F = 0.01 * np.array([np.cos(np.radians(95.0)), np.sin(np.radians(95.0))])  # in (-x) and along +y
    x_in = -n
    B = paper_B(c, rho)
    F_normal, F_tangential = force_ratio(np.linalg.solve(B, v_F), n)
    assert np.arctan2(F_tangential, F_normal) < -np.arctan(mu)  # beyond the right edge of the cone
    _, right = velocity_cone_edges(c, n, rho, mu)
    expected_v_C = (v_F @ x_in) / (right @ x_in) * right  # eq. (21) on the right edge

    got = finger_contact(c, n, v_F, rho, mu)
    F_normal, _ = force_ratio(np.linalg.solve(B, got.v_C), n)
    assert F_normal > 0.0, f"finger_contact implies a pulling finger force (normal part {F_normal:.3g})"
    assert got.state == ContactState.SLIDE_RIGHT
    np.testing.assert_allclose(got.v_C, expected_v_C, rtol=1e-12)


def test_kinetic_cone_wider_than_static_is_refused() -> None:
    """mu_slide > mu_stick is unphysical (FrictionPair refuses it too) and could imply a pulling finger."""
    from pushcli.errors import GeometryError

    with pytest.raises(GeometryError, match="mu_slide <= mu_stick"):
        finger_contact([0.045, 0.04], [1.0, 0.0], [-0.005, -0.0087], 0.034434, 1.0, 2.0)
