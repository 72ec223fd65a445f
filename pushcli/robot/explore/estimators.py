"""Estimators of the model's parameters from recorded fingertip streams (paper Sec. V, NOTES §4).

Pure functions over arrays, each returning a :class:`Measured` (value, standard deviation,
sample count) or raising :class:`~pushcli.errors.EstimationError` when the data cannot give a
value. They see only what the robot measures: times, fingertip positions and forces.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import EstimationError
from pushcli.model.limit_surface import GRAVITY

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Measured:
    """An estimate: its value, standard deviation and the number of samples behind it."""

    value: float
    std: float
    n: int


def combine(repetitions: Sequence[float]) -> Measured:
    """Mean, sample standard deviation and count of repeated estimates.

    Raises
    ------
    EstimationError
        With no repetitions.
    """
    values = np.asarray(repetitions, dtype=float)
    if len(values) == 0:
        raise EstimationError("no repetition gave a value")
    std = float(values.std(ddof=1)) if len(values) > 1 else 0.0
    return Measured(float(values.mean()), std, len(values))


def _ramp_end(t: Array, y: Array, end: int, window: float) -> Measured:
    """The value a rising ramp reaches at sample ``end``: a line fitted over the ``window`` before it.

    The largest noisy sample would overshoot by about two noise deviations; the fit does not.
    """
    first = int(np.searchsorted(t, t[end] - window))
    ts, ys = t[first : end + 1], y[first : end + 1]
    if len(ts) < 3:
        return Measured(float(y[end]), 0.0, 1)
    design = np.stack([ts - t[end], np.ones_like(ts)], axis=-1)
    (_, value), residuals, _, _ = np.linalg.lstsq(design, ys, rcond=None)
    sigma2 = float(residuals[0]) / max(len(ts) - 2, 1) if len(residuals) else 0.0
    return Measured(float(value), float(np.sqrt(sigma2 * np.linalg.inv(design.T @ design)[1, 1])), len(ts))


def _ramp_slope(t: Array, y: Array, end: int, window: float) -> float:
    """The slope of the line :func:`_ramp_end` fits."""
    first = int(np.searchsorted(t, t[end] - window))
    if end - first < 2:
        return 0.0
    return float(np.polyfit(t[first : end + 1], y[first : end + 1], 1)[0])


def breakaway_and_sliding(
    t: ArrayLike, force: ArrayLike, advance: ArrayLike, noise: float, settle: float = 0.3
) -> tuple[Measured, Measured]:
    """The force at which a pushed object breaks away, and the force that keeps it sliding.

    A slow push through the centre loads the object until static friction gives (``mu_s m g``,
    the spike the paper looks for, Sec. V); then it slides at ``mu_k m g`` (NOTES §4).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times (s).
    force : array_like, shape (n,)
        Measured force along the push (N).
    advance : array_like, shape (n,)
        Fingertip travel along the push (m): it stalls against the resting object and moves once
        the object slides.
    noise : float
        Force noise standard deviation (N): a force counts as contact above 5 of these.
    settle : float
        Seconds after the break-away before the sliding force is averaged.

    Returns
    -------
    breakaway, sliding : Measured
        The peak force before the object moves, and the mean force while it slides (N).

    Raises
    ------
    EstimationError
        If the force never rises above the noise, the object never moves, or it slides too briefly.
    """
    t, f, x = (np.asarray(a, dtype=float) for a in (t, force, advance))
    touching = np.flatnonzero(f > 5.0 * noise)
    if len(touching) == 0:
        raise EstimationError(f"the force never rose above the noise ({5 * noise:.3g} N): no contact")
    start = int(touching[0])
    # The object moves once the fingertip advances steadily: 2 mm beyond where the force rose.
    moved = np.flatnonzero(x[start:] > x[start] + 0.002)
    if len(moved) == 0:
        raise EstimationError("the object never moved: the push stayed below its static friction")
    onset = start + int(moved[0])
    # The force peaks where the object gives: the top of the ramp, found on a smoothed force and
    # valued by a line fitted to the ramp (unbiased by the noise).
    smooth = np.convolve(f, np.ones(5) / 5.0, mode="same")
    peak = start + int(np.argmax(smooth[start : onset + 1]))
    # Smoothing puts the top a little early: follow the ramp's line on to where the force drops.
    ramp = _ramp_end(t, f, peak, window=0.5)
    slope = _ramp_slope(t, f, peak, window=0.5)
    while peak + 1 < len(f) and f[peak + 1] > ramp.value + slope * (t[peak + 1] - t[peak]) - 3.0 * noise:
        peak += 1
        ramp = Measured(ramp.value + slope * (t[peak] - t[peak - 1]), ramp.std, ramp.n)
    breakaway = _ramp_end(t, f, peak, window=0.5)
    sliding = (t > t[peak] + settle) & (f > 5.0 * noise)
    if sliding.sum() < 10:
        raise EstimationError("the object slid too briefly to measure its sliding force")
    values = f[sliding]
    return breakaway, Measured(float(values.mean()), float(values.std() / np.sqrt(len(values))), len(values))


def mass_from_acceleration(
    t: ArrayLike, force: ArrayLike, position: ArrayLike, degree: int = 3
) -> tuple[Measured, Measured]:
    """Separate mass from friction by pushing with a changing speed: ``F = mu_k m g + m a``.

    While the finger sticks to the sliding object, the object's acceleration is the fingertip's;
    the position is fitted with a polynomial (smoothing its noise) and differentiated twice.
    A straight-line fit of force against acceleration gives the mass (slope) and the sliding
    friction force (intercept).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times (s) of one accelerating push.
    force : array_like, shape (n,)
        Measured force along the push (N).
    position : array_like, shape (n,)
        Fingertip travel along the push (m).
    degree : int
        Degree of the polynomial fitted to the position.

    Returns
    -------
    mass, friction_force : Measured
        Mass (kg) and ``mu_k m g`` (N), each with its fit standard error.

    Raises
    ------
    EstimationError
        If the acceleration barely changes (the slope is undetermined).
    """
    t, f, x = (np.asarray(a, dtype=float) for a in (t, force, position))
    tc = t - t.mean()
    coefficients = np.polynomial.polynomial.polyfit(tc, x, degree)
    acceleration = np.polynomial.polynomial.polyval(tc, np.polynomial.polynomial.polyder(coefficients, 2))
    spread = float(np.ptp(acceleration))
    if spread < 1e-3:
        raise EstimationError(f"the push hardly changed its acceleration ({spread:.2g} m/s^2): mass undetermined")
    design = np.stack([acceleration, np.ones_like(acceleration)], axis=-1)
    (mass, friction), residuals, _, _ = np.linalg.lstsq(design, f, rcond=None)
    dof = max(len(f) - 2, 1)
    sigma2 = float(residuals[0]) / dof if len(residuals) else 0.0
    covariance = sigma2 * np.linalg.inv(design.T @ design)
    n = len(f)
    return (
        Measured(float(mass), float(np.sqrt(covariance[0, 0])), n),
        Measured(float(friction), float(np.sqrt(covariance[1, 1])), n),
    )


def coefficient(force: float | Measured, mass: float | Measured) -> Measured:
    """A friction coefficient from a friction force and the mass: ``mu = F / (m g)``, errors propagated."""
    F = force if isinstance(force, Measured) else Measured(float(force), 0.0, 1)
    m = mass if isinstance(mass, Measured) else Measured(float(mass), 0.0, 1)
    mu = F.value / (m.value * GRAVITY)
    relative = np.hypot(F.std / F.value if F.value else 0.0, m.std / m.value)
    return Measured(float(mu), float(abs(mu) * relative), min(F.n, m.n))


def finger_friction(
    normal: ArrayLike, tangential: ArrayLike, slipping: ArrayLike, window: int = 30
) -> tuple[Measured, Measured]:
    """Finger-object friction from sliding the finger along a pressed face (paper Fig. 5).

    Parameters
    ----------
    normal : array_like, shape (n,)
        Force pressing into the face (N), > 0.
    tangential : array_like, shape (n,)
        Force along the face (N).
    slipping : array_like of bool, shape (n,)
        Whether the finger slid along the face at each sample (from its motion relative to the
        object, which stays put).
    window : int
        Samples of the rising force ratio fitted to find its value at the first slip.

    Returns
    -------
    static, kinetic : Measured
        ``mu_s`` from the force ratio at the first slip (the top of its ramp, fitted); ``mu_k``
        the mean ratio while slipping.

    Raises
    ------
    EstimationError
        If the finger never slipped, or slipped from the first sample (no static phase seen).
    """
    n, tan, slip = (
        np.asarray(normal, dtype=float),
        np.abs(np.asarray(tangential, dtype=float)),
        np.asarray(slipping, bool),
    )
    if not slip.any():
        raise EstimationError("the finger never slipped along the face")
    first = int(np.argmax(slip))
    if first == 0:
        raise EstimationError("the finger slipped from the start: no static phase to measure")
    ratio = tan / np.maximum(n, 1e-12)
    samples = np.arange(len(ratio), dtype=float)
    static = _ramp_end(samples, ratio, first - 1, window=window)
    sliding = ratio[slip]
    return static, Measured(float(sliding.mean()), float(sliding.std() / np.sqrt(len(sliding))), int(slip.sum()))
