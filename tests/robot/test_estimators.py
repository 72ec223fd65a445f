"""Estimators on synthetic streams with known parameters and noise: unbiased within 1 %."""

from __future__ import annotations

import numpy as np
import pytest

from pushcli.errors import EstimationError
from pushcli.model.limit_surface import GRAVITY
from pushcli.robot.explore.estimators import (
    breakaway_and_sliding,
    coefficient,
    combine,
    finger_friction,
    mass_from_acceleration,
)

RATE = 120.0  # Hz, the fingertip sensor
NOISE = 0.02  # N, default force noise (DESIGN §4)
MASS, MU_S, MU_K = 0.4, 0.298, 0.269  # ice tea: scale weight, paper Table I


def ramp_push(rng: np.random.Generator, ramp: float = 0.8, speed: float = 0.005) -> tuple[np.ndarray, ...]:
    """Force rising at `ramp` N/s until mu_s m g, then mu_k m g while the finger advances at `speed`."""
    t = np.arange(0.0, 5.0, 1 / RATE)
    contact, peak = 0.5, 0.5 + MU_S * MASS * GRAVITY / ramp
    force = np.where(t < contact, 0.0, np.where(t < peak, ramp * (t - contact), MU_K * MASS * GRAVITY))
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
    acceleration = jerk * t
    force = MU_K * MASS * GRAVITY + MASS * acceleration
    masses, frictions = [], []
    for _ in range(50):
        m, f = mass_from_acceleration(t, force + rng.normal(0, NOISE, t.shape), position + rng.normal(0, 2e-4, t.shape))
        masses.append(m.value)
        frictions.append(f.value)
    assert np.mean(masses) == pytest.approx(MASS, rel=0.01)
    assert np.mean(frictions) == pytest.approx(MU_K * MASS * GRAVITY, rel=0.01)


def test_finger_friction_is_unbiased() -> None:
    rng = np.random.default_rng(3)
    mu_s, mu_k = 0.693, 0.567  # ice tea finger, paper Table I
    n = 400
    normal = np.full(n, 0.8)
    ratio = np.concatenate([np.linspace(0.0, mu_s, 200), np.full(200, mu_k)])
    slipping = np.arange(n) >= 200
    statics, kinetics = [], []
    for _ in range(50):
        s, k = finger_friction(normal + rng.normal(0, NOISE, n), ratio * 0.8 + rng.normal(0, NOISE, n), slipping)
        statics.append(s.value)
        kinetics.append(k.value)
    assert np.mean(statics) == pytest.approx(mu_s, rel=0.01)
    assert np.mean(kinetics) == pytest.approx(mu_k, rel=0.01)


def test_coefficient_and_combination() -> None:
    mu = coefficient(MU_K * MASS * GRAVITY, MASS)
    assert mu.value == pytest.approx(MU_K, rel=1e-12)
    together = combine([1.0, 2.0, 3.0])
    assert (together.value, together.std, together.n) == (2.0, 1.0, 3)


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
    with pytest.raises(EstimationError, match="never slipped"):
        finger_friction(np.ones(10), np.zeros(10), np.zeros(10, bool))
    with pytest.raises(EstimationError, match="mass undetermined"):
        t = np.arange(0, 1, 1 / RATE)
        mass_from_acceleration(t, np.ones_like(t), 0.01 * t)
