"""Estimators on synthetic streams with known parameters and noise: unbiased within 1 %."""

from __future__ import annotations

import numpy as np
import pytest

from pushcli.errors import EstimationError
from pushcli.model.limit_surface import GRAVITY
from pushcli.model.params import Estimate
from pushcli.robot.estimators import (
    breakaway_and_sliding,
    coefficient,
    combine,
    finger_friction,
    mass_from_acceleration,
)

RATE = 120.0  # Hz, the fingertip sensor
NOISE = 0.02  # N, default force noise (docs/config.md#robots)
MASS, MU_S, MU_K = 0.4, 0.298, 0.269  # ice tea: scale weight, paper Table I


def ramp_push(rng: np.random.Generator, ramp: float = 0.8, speed: float = 0.005) -> tuple[np.ndarray, ...]:
    """Force rising at `ramp` N/s until mu_s m g, then mu_k m g while the finger advances at `speed`.

    Each force sample is the mean over the interval before it, as the fingertip sensor reports it.
    """
    fine = 10  # sub-steps per sample
    t_fine = np.arange(1, int(5.0 * RATE) * fine + 1) / (RATE * fine)
    contact, peak = 0.5, 0.5 + MU_S * MASS * GRAVITY / ramp
    force = np.where(t_fine < contact, 0.0, np.where(t_fine < peak, ramp * (t_fine - contact), MU_K * MASS * GRAVITY))
    t = t_fine.reshape(-1, fine)[:, -1]
    force = force.reshape(-1, fine).mean(axis=1)
    advance = np.where(t < peak, 0.0, speed * (t - peak))
    return t, force + rng.normal(0, NOISE, t.shape), advance + rng.normal(0, 2e-4, t.shape)


def test_breakaway_and_sliding_are_unbiased() -> None:
    rng = np.random.default_rng(1)
    runs = [breakaway_and_sliding(*ramp_push(rng), noise=NOISE) for _ in range(50)]
    breakaway = np.mean([b.value for b, _ in runs])
    sliding = np.mean([s.value for _, s in runs])
    assert breakaway == pytest.approx(MU_S * MASS * GRAVITY, rel=0.01)
    assert sliding == pytest.approx(MU_K * MASS * GRAVITY, rel=0.01)


def test_mass_and_friction_from_an_accelerating_push_are_unbiased() -> None:
    rng = np.random.default_rng(2)
    t = np.arange(0.0, 0.6, 1 / RATE)
    jerk = 3.0  # m/s^3: the acceleration grows from 0 to 1.8 m/s^2 over the push
    position = 0.01 * t + jerk * t**3 / 6
    # The sensor reports each force as the mean over the interval before the sample: for a
    # linear force, its value half an interval earlier.
    acceleration = jerk * (t - 0.5 / RATE)
    force = MU_K * MASS * GRAVITY + MASS * acceleration
    masses, frictions = [], []
    for _ in range(50):
        m, f = mass_from_acceleration(t, force + rng.normal(0, NOISE, t.shape), position + rng.normal(0, 2e-4, t.shape))
        masses.append(m.value)
        frictions.append(f.value)
    assert np.mean(masses) == pytest.approx(MASS, rel=0.01)
    assert np.mean(frictions) == pytest.approx(MU_K * MASS * GRAVITY, rel=0.01)


def test_mass_from_a_springy_push_is_unbiased() -> None:
    """The finger is a spring: on a heavy object the force oscillates about the mean push."""
    rng = np.random.default_rng(4)
    mass, mu = 2.0, 0.6
    t = np.arange(0.0, 0.8, 1 / RATE)
    omega = np.sqrt(400.0 / mass)  # finger stiffness 400 N/m
    amplitude = 0.8  # m/s^2
    dt = 1 / RATE  # the mean acceleration over the interval before each sample (the sensor's)
    acceleration = amplitude * (np.cos(omega * (t - dt)) - np.cos(omega * t)) / (omega * dt)
    position = 0.01 * t + amplitude / omega * (t - np.sin(omega * t) / omega)
    force = mu * mass * GRAVITY + mass * acceleration
    masses = [
        mass_from_acceleration(t, force + rng.normal(0, NOISE, t.shape), position + rng.normal(0, 2e-4, t.shape))[
            0
        ].value
        for _ in range(50)
    ]
    assert np.mean(masses) == pytest.approx(mass, rel=0.01)


def finger_slide(rng: np.random.Generator, mu_s: float, mu_k: float, press: float) -> tuple[np.ndarray, ...]:
    """A pressed finger moved along a face, as the robot records it from the start of the move:
    the force along the face ramps up to mu_s press, then stays at mu_k press while the finger
    slides. Each force sample is the mean over the interval before it (the fingertip sensor's)."""
    fine = 10  # sub-steps per sample
    t_fine = np.arange(1, int(2.5 * RATE) * fine + 1) / (RATE * fine)
    ramp = 400.0 * 0.001  # finger stiffness 400 N/m, moved at 1 mm/s
    slip = mu_s * press / ramp
    tangential = np.where(t_fine < slip, ramp * t_fine, mu_k * press).reshape(-1, fine).mean(axis=1)
    t = t_fine.reshape(-1, fine)[:, -1]
    advance = np.where(t < slip, 0.0, 0.004 * (t - slip))  # it slides at 4 mm/s
    noisy = (rng.normal(0, NOISE, t.shape) for _ in range(3))
    return t, press + next(noisy), tangential + next(noisy), advance + 2e-4 * next(noisy) / NOISE


def test_finger_friction_is_unbiased() -> None:
    rng = np.random.default_rng(3)
    mu_s, mu_k = 0.693, 0.567  # ice tea finger, paper Table I
    runs = [finger_friction(*finger_slide(rng, mu_s, mu_k, 0.4), noise=NOISE) for _ in range(50)]
    assert np.mean([s.value for s, _ in runs]) == pytest.approx(mu_s, rel=0.01)
    assert np.mean([k.value for _, k in runs]) == pytest.approx(mu_k, rel=0.01)


def test_coefficient_and_combination() -> None:
    mu = coefficient(MU_K * MASS * GRAVITY, MASS)
    assert mu.value == pytest.approx(MU_K, rel=1e-12)
    together = combine([Estimate(v, 0.1, 50) for v in (1.0, 2.0, 3.0)])
    # The mean's standard error, s / sqrt(n); the repetitions' own spread beside it.
    assert (together.value, together.n, together.spread) == (2.0, 3, 1.0)
    assert together.std == pytest.approx(1.0 / np.sqrt(3.0))
    # Ten repetitions: the highest and the lowest are left out of the mean, not of the spread;
    # the trimmed mean's error (winsorised: nil here) is never below what the fits say of it.
    ten = [1.0] * 8 + [0.0, 11.0]
    robust = combine([Estimate(v, 0.1, 50) for v in ten])
    assert robust.value == 1.0 and robust.n == 10
    assert robust.spread == pytest.approx(np.std(ten, ddof=1))
    assert robust.std == pytest.approx(0.1 / np.sqrt(10.0))
    # One repetition: its fit's own standard error, no spread.
    one = combine([Estimate(2.0, 0.3, 50)])
    assert (one.value, one.std, one.n, one.spread) == (2.0, 0.3, 1, None)


@pytest.mark.parametrize("n", [3, 10])
def test_the_combined_standard_error_covers_the_truth_as_often_as_it_says(n: int) -> None:
    # Repetitions scattered about the truth: the truth lies within 2 standard errors of the robust
    # mean as often as Student's t with n - 1 degrees of freedom says (P(|t| < 2): 81.6 % for 3,
    # 92.3 % for 10; the trimmed mean of 10 a little less, 90.7 % in these draws).
    rng = np.random.default_rng(7)
    hits = []
    for _ in range(4000):
        values = 0.5 + 0.02 * rng.standard_normal(n)
        found = combine([Estimate(float(v), 0.005, 50) for v in values])
        hits.append(abs(found.value - 0.5) <= 2.0 * found.std)
    low, high = {3: (0.79, 0.85), 10: (0.88, 0.94)}[n]
    assert low <= np.mean(hits) <= high


@pytest.mark.parametrize(
    ("stream", "words"),
    [
        ((np.arange(0, 2, 1 / RATE), np.zeros(240), np.zeros(240)), "never rose above the noise"),
        ((np.arange(0, 2, 1 / RATE), np.full(240, 1.0), np.zeros(240)), "never moved"),
    ],
)
def test_no_made_up_values(stream: tuple[np.ndarray, ...], words: str) -> None:
    with pytest.raises(EstimationError, match=words):
        breakaway_and_sliding(*stream, noise=NOISE)
    t, force, advance = stream
    with pytest.raises(EstimationError, match=words):
        finger_friction(t, np.full_like(t, 0.4), force, advance, noise=NOISE)
    with pytest.raises(EstimationError, match="cannot be told apart"):
        t = np.arange(0, 1, 1 / RATE)
        mass_from_acceleration(t, np.ones_like(t), 0.01 * t)
