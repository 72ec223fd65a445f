"""The templated JSON of the 120 Hz messages is json.dumps's text of the same message, to the byte."""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pushcli.errors import LogWriteError
from pushcli.log import encode

finite = st.floats(allow_nan=False, allow_infinity=False)
times = st.integers(min_value=0, max_value=2**62)


def dumps(message: dict[str, Any]) -> str:
    return json.dumps(message, separators=(",", ":"), allow_nan=False)


@given(times, finite, finite, finite)
def test_pose(t: int, x: float, y: float, theta: float) -> None:
    assert encode.pose(t, x, y, theta) == dumps({"t": t, "x": x, "y": y, "theta": theta})


@given(times, finite, finite, finite, finite)
def test_fingertip(t: int, x: float, y: float, fx: float, fy: float) -> None:
    assert encode.fingertip(t, x, y, fx, fy) == dumps({"t": t, "x": x, "y": y, "fx": fx, "fy": fy})


@given(times, st.lists(finite, min_size=2, max_size=4), st.lists(finite, min_size=2, max_size=4))
def test_joints(t: int, q: list[float], qd: list[float]) -> None:
    assert encode.joints(t, q, qd) == dumps({"t": t, "q": q, "qd": qd})


@given(times, finite, finite, finite, finite, st.sampled_from(["look", "push", "recover", 'a "quoted" phase']))
def test_command(t: int, vx: float, vy: float, v_for: float, v_lat: float, phase: str) -> None:
    message = {"t": t, "vx": vx, "vy": vy, "v_for": v_for, "v_lat": v_lat, "phase": phase}
    assert encode.command(t, vx, vy, v_for, v_lat, phase) == dumps(message)


@given(times, st.lists(finite, min_size=9, max_size=9))
def test_covariance(t: int, values: list[float]) -> None:
    assert encode.covariance(t, values) == dumps({"t": t, "covariance": values})


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_numbers_are_refused_as_json_dumps_refuses_them(bad: float) -> None:
    with pytest.raises(ValueError):
        dumps({"x": bad})
    calls = [
        lambda: encode.pose(0, 0.0, bad, 0.0),
        lambda: encode.fingertip(0, 0.0, 0.0, 0.0, bad),
        lambda: encode.joints(0, [0.0, bad], [0.0, 0.0]),
        lambda: encode.joints(0, [0.0, 0.0], [bad, 0.0]),
        lambda: encode.command(0, 0.0, 0.0, bad, 0.0, "push"),
        lambda: encode.covariance(0, [0.0] * 8 + [bad]),
    ]
    for call in calls:
        with pytest.raises(LogWriteError, match="non-finite"):
            call()
