"""The simulated object against an exact quasi-static solution (docs/model.md#the-exact-quasi-static-oracle).

The oracle and its cases are in ``oracle.py`` (``bench/gym_rates.py`` runs the same cases at other
physics rates); here the simulator at the trials' rate must match it within the Simulator issue's
bars: 2 mm + 3 % of the travel in position, max(1 deg, 5 % of the rotation) in angle.
"""

from __future__ import annotations

import pytest
from oracle import BOX_CASES, SHAPE_CASES, box_trial, oracle_push, shape_trial


@pytest.mark.parametrize(("obj", "offset", "theta"), BOX_CASES)
def test_simulator_matches_the_quasi_static_oracle(obj: str, offset: float, theta: float) -> None:
    push = oracle_push(box_trial(obj, theta), offset)  # 2 cm/s for 2.5 s: about 4.5 cm of pushing
    assert push.touched, "the finger never touched the object"
    assert push.sticking, "the oracle assumes a sticking finger"
    assert push.position_error <= push.position_tolerance
    assert push.angle_error <= push.angle_tolerance
    assert push.travel > 0.03  # the push really moved the object


@pytest.mark.parametrize(("shape", "offset", "theta"), SHAPE_CASES)
def test_oracle_on_other_shapes_masses_and_friction(shape: str, offset: float, theta: float) -> None:
    push = oracle_push(shape_trial(shape, theta), offset)
    assert push.sticking, "the oracle assumes a sticking finger"
    assert push.travel > 0.03
    assert push.position_error <= push.position_tolerance
    assert push.angle_error <= push.angle_tolerance
