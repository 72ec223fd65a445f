"""Tests of pushcli.model.limit_surface: f_max, m_max (eq. 2, corrected), the ellipsoid (1c, 3) and eq. (8).

The m_max closed forms are checked against an independent numerical integration of ``|r|`` over
the support (midpoint/centroid rule with Richardson extrapolation), written here.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushcli.errors import GeometryError
from pushcli.model.kinematics import C_matrix
from pushcli.model.limit_surface import (
    GRAVITY,
    ellipsoid,
    ellipsoid_normal,
    f_max,
    m_max,
    mean_distance,
    normal_force,
    polygon_mean_distance,
    rectangle_mean_distance,
    start_stop_ratio,
)
from pushcli.model.shapes import Polygon, Rectangle

#: MIT push dataset hexagon: circumradius 0.0605 m, corners at k x 60 degrees (docs/model.md#the-mit-push-dataset).
HEXAGON = tuple((0.0605 * np.cos(k * np.pi / 3.0), 0.0605 * np.sin(k * np.pi / 3.0)) for k in range(6))
PENTAGON = ((-0.03, -0.02), (0.05, -0.035), (0.07, 0.01), (0.02, 0.06), (-0.04, 0.03))
TRIANGLE = ((-0.04, -0.03), (0.06, -0.01), (-0.01, 0.05))
QUAD = ((-0.02, -0.05), (0.08, -0.04), (0.05, 0.07), (-0.06, 0.02))

#: Richardson-extrapolated midpoint integration is good to ~2e-8 at these resolutions (measured);
#: the acceptance bound is 1e-6.
REL_TOL = 1e-6

Corners = tuple[tuple[float, float], ...]


# --- independent integrators ------------------------------------------------------------------


def _cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _triangle_integral(p0: np.ndarray, p1: np.ndarray, p2: np.ndarray, about: np.ndarray, n: int) -> float:
    """Signed integral of |r - about| over triangle (p0, p1, p2): n^2 congruent sub-triangles, centroid rule."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    up = i + j < n
    down = i + j < n - 1
    e1, e2 = (p1 - p0) / n, (p2 - p0) / n
    centres = np.concatenate(
        [
            p0 + (i[up, None] + 1.0 / 3.0) * e1 + (j[up, None] + 1.0 / 3.0) * e2,
            p0 + (i[down, None] + 2.0 / 3.0) * e1 + (j[down, None] + 2.0 / 3.0) * e2,
        ]
    )
    sub_area = 0.5 * float(_cross2(p1 - p0, p2 - p0)) / n**2
    return sub_area * float(np.sum(np.hypot(*(centres - about).T)))


def fan_mean_distance(vertices: Corners, about: tuple[float, float] = (0.0, 0.0), n: int = 64) -> float:
    """Mean of |r - about| over a convex polygon: Richardson(n, 2n) of a midpoint rule on fan triangles.

    The fan apex is ``about`` when it lies inside, so the kink of |r| sits on sub-triangle corners
    (the error stays a clean series in h^2); otherwise the corner mean, an interior point, with
    signed triangles.
    """
    v = np.asarray(vertices, dtype=float)
    c = np.asarray(about, dtype=float)
    edges = np.roll(v, -1, axis=0) - v
    inside = np.all(_cross2(edges, c - v) >= 0.0)
    apex = c if inside else v.mean(axis=0)

    def rule(m: int) -> float:
        total = sum(_triangle_integral(apex, a, b, c, m) for a, b in zip(v, np.roll(v, -1, axis=0), strict=True))
        area = 0.5 * float(np.sum(_cross2(v - apex, np.roll(v, -1, axis=0) - apex)))
        return total / area

    coarse, fine = rule(n), rule(2 * n)
    return (4.0 * fine - coarse) / 3.0


def grid_mean_distance(l1: float, l2: float, n: int = 200) -> float:
    """Mean of |r| over an l1 x l2 rectangle centred at 0: Richardson(n, 2n) of the midpoint rule on a grid.

    n is even so the kink at the centre lies on a grid node, not inside a cell.
    """

    def rule(m: int) -> float:
        x = (np.arange(m) + 0.5) / m * l1 - l1 / 2.0
        y = (np.arange(m) + 0.5) / m * l2 - l2 / 2.0
        return float(np.mean(np.hypot(x[:, None], y[None, :])))

    return (4.0 * rule(2 * n) - rule(n)) / 3.0


def test_the_integrators_reproduce_known_mean_distances() -> None:
    # Check the checkers on values known without this package.
    square = ((-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5))
    expected = (np.sqrt(2.0) + np.arcsinh(1.0)) / 6.0  # docs/model.md#eq-2a, unit square
    assert fan_mean_distance(square) == pytest.approx(expected, rel=REL_TOL)
    assert grid_mean_distance(1.0, 1.0) == pytest.approx(expected, rel=REL_TOL)
    # A 256-gon inscribed in the unit circle is nearly the unit disc, whose mean distance is 2/3.
    ngon = tuple((np.cos(t), np.sin(t)) for t in np.linspace(0.0, 2.0 * np.pi, 256, endpoint=False))
    assert fan_mean_distance(ngon, n=8) == pytest.approx(2.0 / 3.0, rel=1e-3)


# --- m_max: closed forms against the integrators ----------------------------------------------


@pytest.mark.parametrize(
    ("size", "expected", "half_digit"),
    [
        ((1.0, 1.0), 0.38260, 5e-6),  # docs/model.md#eq-2a: (sqrt(2) + asinh(1)) / 6
        ((0.09, 0.09), 0.034434, 5e-7),  # docs/model.md#eq-2a
        ((0.2, 0.1), 0.059323, 5e-7),  # docs/model.md#eq-2a
    ],
)
def test_rectangle_mean_distance_reference_values(
    size: tuple[float, float], expected: float, half_digit: float
) -> None:
    # Agree to the digits docs/model.md#eq-2a prints (half a unit of the last one).
    assert float(rectangle_mean_distance(size)) == pytest.approx(expected, abs=half_digit)


def test_unit_square_mean_distance_closed_form() -> None:
    exact = (np.sqrt(2.0) + np.arcsinh(1.0)) / 6.0  # docs/model.md#eq-2a
    assert float(rectangle_mean_distance((1.0, 1.0))) == pytest.approx(exact, rel=1e-14)


@pytest.mark.parametrize(
    "size",
    [
        (1.0, 1.0),
        (0.09, 0.09),  # ice tea, docs/model.md#reference-objects
        (0.062, 0.093),  # coffee, docs/model.md#reference-objects
        (0.052, 0.192),  # cereal, docs/model.md#reference-objects
        (0.2, 0.1),
        (0.13501, 0.08994),  # MIT rect3, docs/model.md#the-mit-push-dataset
        (1.0, 0.02),  # very slender
    ],
)
def test_rectangle_mean_distance_matches_grid_integration(size: tuple[float, float]) -> None:
    closed = float(rectangle_mean_distance(size))
    assert closed == pytest.approx(grid_mean_distance(*size), rel=REL_TOL)
    assert mean_distance(Rectangle(size)) == pytest.approx(closed, rel=1e-15)


@pytest.mark.parametrize(
    ("corners", "about"),
    [
        (((-0.1, -0.05), (0.1, -0.05), (0.1, 0.05), (-0.1, 0.05)), (0.0, 0.0)),  # 0.2 x 0.1 m as a polygon
        (HEXAGON, (0.0, 0.0)),
        (PENTAGON, (0.0, 0.0)),
        (TRIANGLE, (0.0, 0.0)),
        (QUAD, (0.0, 0.0)),
        (PENTAGON, (0.01, 0.005)),  # off-centre reference point inside
        (PENTAGON, (-0.03, -0.02)),  # at a corner: two edges have h = 0
        (PENTAGON, (0.01, -0.0275)),  # on an edge (midpoint of edge 0)
        (QUAD, (0.2, -0.1)),  # outside: fan triangles of both signs
    ],
    ids=["rect-as-polygon", "hexagon", "pentagon", "triangle", "quad", "off-centre", "corner", "edge", "outside"],
)
def test_polygon_mean_distance_matches_fan_integration(corners: Corners, about: tuple[float, float]) -> None:
    assert polygon_mean_distance(corners, about) == pytest.approx(fan_mean_distance(corners, about), rel=REL_TOL)


def test_polygon_formula_agrees_with_rectangle_closed_form() -> None:
    for l1, l2 in [(1.0, 1.0), (0.2, 0.1), (0.052, 0.192)]:
        poly = Polygon(((-l1 / 2, -l2 / 2), (l1 / 2, -l2 / 2), (l1 / 2, l2 / 2), (-l1 / 2, l2 / 2)))
        assert mean_distance(poly) == pytest.approx(float(rectangle_mean_distance((l1, l2))), rel=1e-12)
    # docs/model.md#eq-2a: 0.2 x 0.1 m -> 0.059323 m, through the polygon path too.
    assert mean_distance(Polygon(((-0.1, -0.05), (0.1, -0.05), (0.1, 0.05), (-0.1, 0.05)))) == pytest.approx(
        0.059323, abs=5e-7
    )


@given(
    l1=st.floats(1e-3, 10.0),
    l2=st.floats(1e-3, 10.0),
    k=st.floats(1e-2, 1e2),
)
@settings(max_examples=200)
def test_rectangle_mean_distance_is_a_symmetric_length(l1: float, l2: float, k: float) -> None:
    d = float(rectangle_mean_distance((l1, l2)))
    assert float(rectangle_mean_distance((l2, l1))) == pytest.approx(d, rel=1e-12)
    assert float(rectangle_mean_distance((k * l1, k * l2))) == pytest.approx(k * d, rel=1e-12)
    # Bounds: at least the mean distance of the longer side's segment (l/4), at most the half-diagonal.
    assert max(l1, l2) / 4.0 <= d * (1 + 1e-12)
    assert d <= np.hypot(l1, l2) / 2.0


def test_rectangle_mean_distance_broadcasts() -> None:
    sizes = np.array([[[1.0, 1.0], [0.2, 0.1]], [[0.09, 0.09], [0.1, 0.2]]])
    out = rectangle_mean_distance(sizes)
    assert out.shape == (2, 2)
    np.testing.assert_allclose(out[0, 1], out[1, 1], rtol=1e-14)


def test_printed_eq_2a_is_not_what_is_implemented() -> None:
    """The printed eq. (2a) divides by l1 l2^2 and so is a force, not a moment (docs/model.md#eq-2a)."""

    def printed_2a(mu: float, f_n: float, l1: float, l2: float) -> float:  # paper eq. (2a) as printed
        bracket = l2**3 * np.arcsinh(l1 / l2) + l1**3 * np.arcsinh(l2 / l1) + 2 * l1 * l2 * np.sqrt(l2**2 + l1**2)
        return mu * f_n / (l1 * l2**2) * bracket

    mu, f_n, l1, l2 = 0.3, 4.0, 0.2, 0.1
    implemented = float(m_max(mu, f_n, Rectangle((l1, l2))))
    # Dimension check: scaling every length by k scales a moment by k; the printed form does not change.
    k = 3.0
    assert float(m_max(mu, f_n, Rectangle((k * l1, k * l2)))) == pytest.approx(k * implemented, rel=1e-12)
    assert printed_2a(mu, f_n, k * l1, k * l2) == pytest.approx(printed_2a(mu, f_n, l1, l2), rel=1e-12)
    # The correction replaces 1 / (l1 l2^2) by 1 / (12 l1 l2): a factor l2 / 12 (docs/model.md#eq-2a).
    assert implemented == pytest.approx(printed_2a(mu, f_n, l1, l2) * l2 / 12.0, rel=1e-12)
    assert implemented != pytest.approx(printed_2a(mu, f_n, l1, l2), rel=0.5)


def test_mean_distance_is_not_one_of_the_common_shortcuts() -> None:
    # docs/model.md#eq-2a: for a square the polar radius of gyration is +6.7 % and sqrt(2 I / m) +51 %.
    d = float(rectangle_mean_distance((1.0, 1.0)))
    radius_of_gyration = np.sqrt(2.0 / 12.0)
    box2d = np.sqrt(2.0 * 2.0 / 12.0)
    assert radius_of_gyration / d - 1.0 == pytest.approx(0.067, abs=1e-3)
    assert box2d / d - 1.0 == pytest.approx(0.51, abs=5e-3)


# --- f_max, m_max, normal force ----------------------------------------------------------------


def test_gravity_and_normal_force() -> None:
    assert pytest.approx(9.80665) == GRAVITY  # standard gravity, ISO 80000-3
    assert float(normal_force(0.419)) == pytest.approx(0.419 * 9.80665)  # ice tea weight, paper Table I
    np.testing.assert_allclose(normal_force([1.0, 2.0]), [GRAVITY, 2.0 * GRAVITY])


def test_f_max_and_m_max_ice_tea() -> None:
    # paper Table I: ice tea 0.419 kg, mu_s object-table 0.298; footprint 0.09 x 0.09 m
    # (docs/model.md#reference-objects).
    f_n = 0.419 * GRAVITY
    assert float(f_max(0.298, f_n)) == pytest.approx(0.298 * f_n)  # eq. (2b)
    assert float(m_max(0.298, f_n, Rectangle((0.09, 0.09)))) == pytest.approx(0.298 * f_n * 0.034434, rel=2e-5)
    # Only the ratio is a shape property: m_max / f_max = mean distance (docs/model.md#friction-and-weight-cancel).
    assert float(m_max(0.7, 3.0, Polygon(HEXAGON)) / f_max(0.7, 3.0)) == pytest.approx(
        polygon_mean_distance(HEXAGON), rel=1e-14
    )


def test_mean_distance_rejects_unknown_shapes() -> None:
    with pytest.raises(GeometryError, match="unknown support shape"):
        mean_distance("square")  # type: ignore[arg-type]
    with pytest.raises(GeometryError, match=r"got \(2, 2\)"):
        polygon_mean_distance([[0.0, 0.0], [1.0, 0.0]])


# --- the ellipsoid (1c) and its normal (3) -----------------------------------------------------

finite = st.floats(-10.0, 10.0, allow_nan=False)
wrenches = st.tuples(finite, finite, finite).map(np.array)
semi_axes = st.tuples(st.floats(0.1, 10.0), st.floats(0.001, 1.0))


def test_ellipsoid_is_one_on_its_semi_axes() -> None:
    fm, mm = 2.0, 0.05
    np.testing.assert_allclose(
        ellipsoid([[fm, 0.0, 0.0], [0.0, -fm, 0.0], [0.0, 0.0, mm], [fm / np.sqrt(2), 0.0, mm / np.sqrt(2)]], fm, mm),
        1.0,
        rtol=1e-14,
    )
    with pytest.raises(GeometryError, match=r"got \(2,\)"):
        ellipsoid([1.0, 2.0], fm, mm)


@given(wrenches, semi_axes)
@settings(max_examples=200)
def test_ellipsoid_normal_is_eq_3b_and_the_finite_difference_gradient(
    F_O: np.ndarray, axes: tuple[float, float]
) -> None:
    fm, mm = axes
    A = np.diag([2.0 / fm**2, 2.0 / fm**2, 2.0 / mm**2])  # paper eq. (3b)
    n_o = ellipsoid_normal(F_O, fm, mm)
    np.testing.assert_allclose(n_o, A @ F_O, rtol=1e-12, atol=1e-12)
    # Central differences are exact for a quadratic up to rounding; step per axis in that axis's units.
    steps = np.array([fm, fm, mm]) * 1e-4
    fd = np.array(
        [
            (ellipsoid(F_O + h * e, fm, mm) - ellipsoid(F_O - h * e, fm, mm)) / (2 * h)
            for h, e in zip(steps, np.eye(3), strict=True)
        ]
    )
    np.testing.assert_allclose(fd, n_o, rtol=1e-6, atol=1e-6 * np.max(np.abs(n_o)) + 1e-9)


# --- eq. (8) and the start/stop threshold ------------------------------------------------------


def eq_8_right_side(F: np.ndarray, c: np.ndarray, fm: float, mm: float) -> float:
    """Right side of paper eq. (8), exactly as printed (its left side is m_max^2)."""
    Fx, Fy = F
    cx, cy = c
    return (mm**2 / fm**2 + cy**2) * Fx**2 + (mm**2 / fm**2 + cx**2) * Fy**2 - 2 * cx * cy * Fx * Fy


contacts = st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2)).map(np.array)
forces = st.tuples(finite, finite).map(np.array).filter(lambda F: np.hypot(*F) > 1e-3)


@given(forces, contacts, semi_axes)
@settings(max_examples=200)
def test_start_stop_ratio_is_eq_8_over_m_max_squared(
    F_C: np.ndarray,
    p_OC: np.ndarray,
    axes: tuple[float, float],
) -> None:
    fm, mm = axes
    ratio = float(start_stop_ratio(F_C, p_OC, fm, mm))
    assert ratio == pytest.approx(eq_8_right_side(F_C, p_OC, fm, mm) / mm**2, rel=1e-8)
    # ... which is the ellipsoid (1c) at the wrench C F_c of eq. (6).
    assert ratio == pytest.approx(float(ellipsoid(C_matrix(p_OC) @ F_C, fm, mm)), rel=1e-12)


@given(forces, contacts, semi_axes)
@settings(max_examples=200)
def test_start_stop_threshold_on_both_sides_of_one(
    F_C: np.ndarray,
    p_OC: np.ndarray,
    axes: tuple[float, float],
) -> None:
    fm, mm = axes
    # Scale the force so that eq. (8) as printed holds with m_max^2 (1 -+ 1e-6) on its left.
    base = eq_8_right_side(F_C, p_OC, fm, mm)
    for target in (1.0 - 1e-6, 1.0 + 1e-6):
        scale = mm * np.sqrt(target / base)
        ratio = float(start_stop_ratio(scale * F_C, p_OC, fm, mm))
        assert ratio == pytest.approx(target, rel=1e-8)  # rounding in eq. (8), far below the 1e-6 margin
        assert (ratio < 1.0) == (target < 1.0)


def test_start_stop_ratio_with_static_and_kinetic_coefficients() -> None:
    # paper Table I, ice tea: mu_s 0.298, mu_k 0.269, 0.419 kg; footprint 0.09 x 0.09 m
    # (docs/model.md#reference-objects).
    # A force between the kinetic and the static thresholds keeps a sliding box sliding but cannot start it.
    shape, f_n = Rectangle((0.09, 0.09)), 0.419 * GRAVITY
    p_OC, direction = np.array([-0.045, 0.01]), np.array([1.0, 0.0])
    ratios = {}
    for name, mu in (("static", 0.298), ("kinetic", 0.269)):
        ratios[name] = float(start_stop_ratio(direction, p_OC, f_max(mu, f_n), m_max(mu, f_n, shape)))
    magnitude = 1.0 / np.sqrt(0.5 * (ratios["static"] + ratios["kinetic"]))  # ratio scales with |F|^2
    assert magnitude**2 * ratios["static"] < 1.0 < magnitude**2 * ratios["kinetic"]
    # Pushing through the centre, the threshold is exactly f_max (the moment is zero).
    assert float(start_stop_ratio([f_max(0.298, f_n), 0.0], [-0.045, 0.0], f_max(0.298, f_n), 1.0)) == pytest.approx(
        1.0
    )
    assert start_stop_ratio(np.ones((4, 2)), np.zeros((4, 2)), 1.0, 1.0).shape == (4,)


@pytest.mark.parametrize("about", [(0.01, -0.004), (-0.02, 0.015)])
def test_mean_distance_about_a_centre_of_friction_off_the_centroid(about: tuple[float, float]) -> None:
    # A rectangle about an offset point: the grid integration about that point (independent numerics).
    l1, l2 = 0.09, 0.07
    n = 1200
    x = (np.arange(n) + 0.5) / n * l1 - l1 / 2
    y = (np.arange(n) + 0.5) / n * l2 - l2 / 2
    X, Y = np.meshgrid(x, y)
    grid = float(np.mean(np.hypot(X - about[0], Y - about[1])))
    assert mean_distance(Rectangle((l1, l2)), about) == pytest.approx(grid, rel=1e-5)
    # Off the centroid the mean distance only grows (the centroid minimises the mean squared one,
    # and for these shapes the mean one too).
    assert mean_distance(Rectangle((l1, l2)), about) > mean_distance(Rectangle((l1, l2)))
