"""Exploration near its sensing limits (the issue on light objects and honest stds): actions that
adapt, uncertainties that mean what they say, and refusals where the robot config makes an estimate
unreliable. Each run is seeded, so each assertion checks one fixed, reproducible run."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pushcli.config import load_estimates, load_trial, parse_override
from pushcli.model.shapes import Rectangle
from pushcli.robot.programs.explore_record import faces_to_push
from pushcli.runner.explore import explore

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TRIAL = CONFIGS / "trials" / "explore-icetea.yaml"
#: A light 7 cm square with a grippy finger: 4 of 8 seeds failed before the actions adapted
#: (bench/objects/light-square.yaml; 8 of 8 now, `python bench/explore.py`).
LIGHT = "object={name: light-square, shape: {type: rectangle, size: [0.07, 0.07]}, height: 0.06, mass: 0.15, \
friction: {table: {static: 0.21, kinetic: 0.16}, finger: {static: 0.80, kinetic: 0.70}}}"


def trial_with(*overrides: str):  # type: ignore[no-untyped-def]
    return load_trial(TRIAL, [parse_override(o) for o in overrides])


def test_the_safe_friction_of_a_press_inverts_the_safe_press() -> None:
    face = faces_to_push(Rectangle((0.07, 0.07)), np.zeros(3), margin=0.02)[0]
    shape = Rectangle((0.07, 0.07))
    for mu in (0.3, 0.8, 1.2, 2.5):
        press = face.safe_press(shape, 0.3, mu, 0.006, 0.6)
        assert face.safe_friction(shape, 0.3, press, 0.006, 0.6) == pytest.approx(mu, rel=1e-6)
    # A press too strong to keep the object put even without friction allows none.
    assert face.safe_friction(shape, 0.3, 10.0, 0.006, 0.6) == 0.0


@pytest.mark.parametrize("seed", [1, 5])
def test_a_light_grippy_object_is_explored_where_it_failed(tmp_path: Path, seed: int) -> None:
    # Seed 1 failed with "the finger did not slip at a friction ratio of 1.2" (a noisy ratio over 5
    # samples), seed 5 after a first slip misplaced at 0.42 (the press then made safe for 0.85 only).
    summary = explore(trial_with(LIGHT, f"seed={seed}"), tmp_path / "light.mcap", seed)
    assert summary.success is True, summary.failure
    for key, truth in summary.truth.items():
        found = summary.estimates[key]
        # Every estimate within 4 of its standard errors (which are never 0) and 7 % of the truth.
        assert found.std > 0.0 and abs(found.value - truth) <= 4.0 * found.std, key
        assert found.value == pytest.approx(truth, rel=0.07), key
    if seed == 5:
        assert [r.action for r in summary.retried] == ["finger friction"]
        assert "misplaced" in summary.retried[0].reason


def test_estimates_report_their_standard_error_and_their_spread(tmp_path: Path) -> None:
    summary = explore(trial_with("repetitions=4"), tmp_path / "four.mcap", seed=0)
    assert summary.success is True
    for key, found in summary.estimates.items():
        assert found.n == 4 and found.spread > 0.0
        # The mean's error: the spread over sqrt(n) (never below what the fits say of it).
        assert found.std >= found.spread / 2.0 * (1 - 1e-12), key
    written = load_estimates(tmp_path / "four.estimates.yaml")  # next to the log
    assert written.mass is not None and written.mass.spread == summary.estimates["mass"].spread
    one = explore(trial_with("repetitions=1"), tmp_path / "one.mcap", seed=0)
    assert one.success is True
    for key, found in one.estimates.items():
        # One repetition: no spread, and the std is its fits' own (from their residuals), not 0.
        assert found.spread is None and found.std > 0.0, key


def test_a_finger_too_soft_for_the_press_is_refused(tmp_path: Path) -> None:
    # At 100 N/m the finger's force into the face swings by 40 % of the press and mu_s read -21 %.
    summary = explore(trial_with("robot.finger.stiffness=100", "repetitions=2"), tmp_path / "soft.mcap", seed=0)
    assert summary.success is False
    failure = summary.failure
    assert failure is not None
    # The press swings (or, swinging, never settles) on each of the three attempts.
    assert failure.action == "finger friction" and "100 N/m is too soft for this press" in failure.reason
    assert summary.estimates_file is None


def test_a_noiseless_force_sensor_is_warned_of(tmp_path: Path) -> None:
    trial = trial_with("robot.sensors.fingertip.force_noise=0.0", "repetitions=2")
    summary = explore(trial, tmp_path / "quiet.mcap", seed=0)
    assert summary.success is True
    assert any("noiseless sensor" in w and "understate" in w for w in summary.warnings)
    noisy = explore(trial_with("repetitions=2"), tmp_path / "noisy.mcap", seed=0)
    assert noisy.warnings == ()


def test_exploring_a_trial_of_another_task_says_what_it_explored(tmp_path: Path) -> None:
    trial = load_trial(CONFIGS / "trials" / "push-icetea.yaml", [parse_override("repetitions=2")])
    summary = explore(trial, tmp_path / "push-trial.mcap", seed=0)
    assert summary.success is True
    assert summary.warnings[0].startswith("the trial's task is push: explored its object and robot")
    assert math.isclose(summary.estimates["mass"].value, 0.4, rel_tol=0.02)
