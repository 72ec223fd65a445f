"""Tests of pushcli.model.params: friction pairs and the derived quantities of an object."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushcli.errors import GeometryError
from pushcli.model.limit_surface import GRAVITY
from pushcli.model.params import FrictionPair, ObjectModel
from pushcli.model.shapes import Rectangle

# paper Table I, ice tea: 0.419 kg; object-table 0.298 / 0.269; finger-object 0.693 / 0.567.
# Footprint 0.09 x 0.09 m (docs/model.md#reference-objects).
ICE_TEA = ObjectModel(Rectangle((0.09, 0.09)), 0.419, FrictionPair(0.298, 0.269), FrictionPair(0.693, 0.567))


def test_ice_tea_derived_quantities() -> None:
    assert ICE_TEA.normal_force == pytest.approx(0.419 * 9.80665)  # m g, standard gravity
    assert ICE_TEA.f_max() == pytest.approx(0.298 * 0.419 * GRAVITY)  # eq. (2b), static
    assert ICE_TEA.f_max(kinetic=True) == pytest.approx(0.269 * 0.419 * GRAVITY)  # eq. (2b), kinetic
    assert ICE_TEA.rho == pytest.approx(0.034434, abs=5e-7)  # docs/model.md#eq-2a, 0.09 x 0.09 m
    assert ICE_TEA.m_max() == pytest.approx(ICE_TEA.f_max() * 0.034434, rel=2e-5)  # docs/model.md#eq-2a


@given(
    mass=st.floats(0.01, 10.0),
    static=st.floats(0.05, 1.5),
    kinetic_fraction=st.floats(0.05, 1.0),
    scale=st.floats(0.25, 4.0),
    l1=st.floats(0.01, 0.5),
    l2=st.floats(0.01, 0.5),
)
@settings(max_examples=200)
def test_rho_is_the_ratio_for_either_coefficient_and_ignores_mass_and_friction(
    mass: float, static: float, kinetic_fraction: float, scale: float, l1: float, l2: float
) -> None:
    # End of paper Sec. IV / docs/model.md#friction-and-weight-cancel: only m_max / f_max shapes the
    # motion; mu and f_n cancel.
    table = FrictionPair(static, kinetic_fraction * static)
    obj = ObjectModel(Rectangle((l1, l2)), mass, table, FrictionPair(0.9, 0.6), m_max_scale=scale)
    assert obj.rho == pytest.approx(obj.m_max() / obj.f_max(), rel=1e-12)
    assert obj.rho == pytest.approx(obj.m_max(kinetic=True) / obj.f_max(kinetic=True), rel=1e-12)
    reference = ObjectModel(Rectangle((l1, l2)), 1.0, FrictionPair(0.5, 0.4), FrictionPair(0.9, 0.6), scale)
    assert obj.rho == pytest.approx(reference.rho, rel=1e-12)
    unscaled = ObjectModel(Rectangle((l1, l2)), mass, table, FrictionPair(0.9, 0.6))
    assert obj.m_max() == pytest.approx(scale * unscaled.m_max(), rel=1e-12)
    assert obj.f_max() == pytest.approx(unscaled.f_max(), rel=1e-15)  # the scale is on m_max only


def test_friction_pair_picks_and_validates() -> None:
    pair = FrictionPair(0.693, 0.567)  # paper Table I, ice tea finger-object
    assert pair.pick(kinetic=False) == 0.693
    assert pair.pick(kinetic=True) == 0.567
    with pytest.raises(GeometryError, match=r"kinetic 0\.7 and static 0\.5"):
        FrictionPair(0.5, 0.7)
    with pytest.raises(GeometryError, match="kinetic"):
        FrictionPair(0.5, -0.1)
    with pytest.raises(GeometryError, match="finite"):
        FrictionPair(float("nan"), 0.1)


@pytest.mark.parametrize(
    ("mass", "scale", "match"), [(0.0, 1.0, "mass"), (-1.0, 1.0, "mass"), (1.0, 0.0, "m_max_scale")]
)
def test_object_model_validates(mass: float, scale: float, match: str) -> None:
    with pytest.raises(GeometryError, match=match):
        ObjectModel(Rectangle((0.1, 0.1)), mass, FrictionPair(0.3, 0.2), FrictionPair(0.9, 0.6), scale)
