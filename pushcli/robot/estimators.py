"""Estimators of the model's parameters from fingertip streams (Sec. V, docs/model.md#friction-and-weight-cancel).

Pure functions over arrays, each returning a :class:`Estimate` (value, standard deviation,
sample count) or raising :class:`~pushcli.errors.EstimationError` when the data cannot give a
value. They see only what the robot measures: times, fingertip positions and forces.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import EstimationError
from pushcli.model._linalg import convolve_same, dot, inverse, lstsq, matmul, matvec, norm
from pushcli.model.limit_surface import normal_force
from pushcli.model.params import Estimate
from pushcli.robot.change_point import hinge, ramp_top

Array = NDArray[np.float64]


#: The estimators' own bias, relative, as a standard deviation: the root mean square over 12
#: objects of each one's mean error over 5 seeds (``make bench-explore``: the paper's boxes, the
#: MIT hexagon and the evaluation objects, default noise). The repetitions' spread cannot show it;
#: the standard error of a combined estimate includes it (without it, the finger friction's error
#: lay within 2 standard errors in 70-73 % of the runs).
SYSTEMATIC = {
    "mass": 0.003,
    "table_static": 0.006,
    "table_kinetic": 0.004,
    "finger_static": 0.011,
    "finger_kinetic": 0.009,
}


def combine(repetitions: Sequence[Estimate], trim: float = 0.1, systematic: float = 0.0) -> Estimate:
    """Repeated estimates of one parameter as one: a robust mean, its standard error, the count and
    the repetitions' spread.

    The mean leaves out ``int(trim * n)`` values at each end (with the default, one at each end of
    10-19 repetitions, none of fewer than five: a repetition whose slip or break-away was
    misplaced cannot drag the result). Its standard error is the trimmed mean's (Tukey and
    McLaughlin: the winsorised standard deviation over ``(1 - 2 g) sqrt(n)``, ``g`` the share
    trimmed at each end), and never less than what the repetitions' own fits say of it
    (``sqrt(mean(std_i^2) / n)``), which is all there is with one repetition; a ``systematic``
    relative error the repetitions share (see :data:`SYSTEMATIC`) adds in quadrature. ``spread``
    is the sample standard deviation of the values (None for one).

    Raises
    ------
    EstimationError
        With no repetitions.
    """
    n = len(repetitions)
    if n == 0:
        raise EstimationError("no repetition gave a value")
    values = np.sort(np.array([e.value for e in repetitions], dtype=float))
    own = math.sqrt(sum(e.std**2 for e in repetitions) / n / n)
    cut = int(trim * n) if n >= 5 else 0
    mean = float(values[cut : n - cut].mean())
    shared = systematic * abs(mean)
    if n == 1:
        return Estimate(mean, math.hypot(own, shared), 1)
    winsorised = np.clip(values, values[cut], values[n - 1 - cut])
    trimmed_error = float(winsorised.std(ddof=1)) / ((1.0 - 2.0 * cut / n) * math.sqrt(n))
    return Estimate(mean, math.hypot(max(trimmed_error, own), shared), n, float(values.std(ddof=1)))


@dataclass(frozen=True)
class _Breakaway:
    peak: int  # sample where the force tops out, just before the object gives
    value: Estimate  # the force there (fitted to the ramp)
    sliding: NDArray[np.bool_]  # samples of steady sliding after it
    begin: int  # first sample of the ramp fitted


def _breakaway(
    t: Array, f: Array, x: Array, noise: float, settle: float, window: float, whole: bool = False
) -> _Breakaway:
    smooth_f = convolve_same(f, np.ones(5) / 5.0)
    if whole:  # the record starts with the ramp, in contact: only a rise must be seen
        if len(f) < 10 or float(smooth_f.max()) <= 5.0 * noise / np.sqrt(5.0):
            raise EstimationError(f"the force never rose above the noise ({noise:.3g} N std)")
        start = 0
    else:
        touching = np.flatnonzero(f > 5.0 * noise)
        if len(touching) == 0:
            raise EstimationError(f"the force never rose above the noise ({5 * noise:.3g} N): no contact")
        start = int(touching[0])
    # The object moves once the fingertip advances steadily: 2 mm beyond where the force rose.
    moved = np.flatnonzero(x[start:] > x[start] + 0.002)
    if len(moved) == 0:
        raise EstimationError("it never moved: the push stayed below its static friction")
    onset = start + int(moved[0])
    # Where it started to move: the knee of the advance, fitted up to its first 0.8 mm (a pusher
    # that speeds up once it sees motion makes a second knee there, which this mostly leaves out).
    smooth = convolve_same(x, np.ones(5) / 5.0)
    rest = float(np.median(x[start : start + 5]))
    early = np.flatnonzero(smooth[start : onset + 1] > rest + KNEE_TRAVEL)
    gave, motion = hinge(t, x, start, start + int(early[0]) if len(early) else onset)
    # The ramp's line starts where the force passed the contact threshold (a pushed object) or at
    # the record's start (``whole``: the ramp begins with the record, so no threshold, which
    # would pick a first sample for being high and tilt the line).
    peak, value = ramp_top(t, f, start, onset, gave, motion, noise, window, late=not whole)
    sliding = (t > t[peak] + settle) & (True if whole else f > 5.0 * noise)
    if sliding.sum() < 10:
        raise EstimationError("it slid too briefly to measure the sliding force")
    return _Breakaway(peak, value, sliding, max(int(np.searchsorted(t, t[peak] - window)), start))


#: Travel (m) up to which the advance is fitted for the knee where the motion starts.
KNEE_TRAVEL = 0.0008

#: Seconds of the rising force fitted by a line before the break-away: the last, slow part of
#: the table push's load; the whole rise of the finger's (it is even from the start).
TABLE_RAMP = 0.3
FINGER_RAMP = 1.2


def _mean(values: Array) -> Estimate:
    return Estimate(float(values.mean()), float(values.std() / np.sqrt(len(values))), len(values))


def breakaway_and_sliding(
    t: ArrayLike, force: ArrayLike, advance: ArrayLike, noise: float, settle: float = 0.3
) -> tuple[Estimate, Estimate]:
    """The force at which a pushed object breaks away, and the force that keeps it sliding.

    A slow push through the centre loads the object until static friction gives (``mu_s m g``,
    the spike the paper looks for, Sec. V); then it slides at ``mu_k m g`` (docs/model.md#friction-and-weight-cancel).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times (s).
    force : array_like, shape (n,)
        Estimate force along the push (N).
    advance : array_like, shape (n,)
        Fingertip travel along the push (m): it stalls against the resting object and moves once
        the object slides.
    noise : float
        Force noise standard deviation (N): a force counts as contact above 5 of these.
    settle : float
        Seconds after the break-away before the sliding force is averaged.

    Returns
    -------
    breakaway, sliding : Estimate
        The peak force before the object moves, and the mean force while it slides (N).

    Raises
    ------
    EstimationError
        If the force never rises above the noise, the object never moves, or it slides too briefly.
    """
    t, f, x = (np.asarray(a, dtype=float) for a in (t, force, advance))
    found = _breakaway(t, f, x, noise, settle, TABLE_RAMP)
    return found.value, _mean(f[found.sliding])


def mass_window(
    t: Array, force: Array, advance: Array, steady: int, sliding: int, lost: float, settle: float, speed: float
) -> tuple[int, int]:
    """The rows of a push on which :func:`mass_from_acceleration` may be fitted: ``F = mu_k m g + m a``
    holds only while the object slides.

    From the steady slide (``settle`` seconds before its end ``steady``, past its speed-up) until the
    push is back to the sliding ``speed`` (row ``sliding``) or the force fell below ``lost`` (the
    finger lost the object). A heavy object may stick and slip in the steady part (the finger's spring
    throws it ahead, it stops, it is loaded again): the window starts after the last moment the finger
    (on the object) was seen nearly still.
    """
    first = int(np.searchsorted(t, t[steady - 1] - settle))
    smooth = convolve_same(advance, np.ones(9) / 9.0)
    speed_now = np.gradient(smooth, t)
    still = np.flatnonzero(speed_now[first : steady - 4] < 0.3 * speed)
    if len(still):
        first += int(still[-1]) + 1
    gone = np.flatnonzero(force[steady:sliding] < lost)
    last = steady + int(gone[0]) if len(gone) else sliding
    return first, last


def mass_from_acceleration(t: ArrayLike, force: ArrayLike, position: ArrayLike) -> tuple[Estimate, Estimate]:
    """Separate mass from friction by pushing with a changing speed: ``F = mu_k m g + m a``.

    While the finger pushes the sliding object, the object moves with the fingertip, so
    integrating Newton's law twice gives the fingertip's travel from the measured force:
    ``x(t) = x0 + v0 t + G(t) / m - (mu_k g) t^2 / 2`` with ``G`` the double time integral of the
    force. A linear least-squares fit of the measured positions gives ``1/m`` and ``mu_k g``.
    Integrating smooths the force noise and no acceleration is differentiated out of noisy
    positions, so a springy finger that makes the force oscillate does no harm (it helps).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times (s) of one push, the finger in contact throughout.
    force : array_like, shape (n,)
        Estimate force along the push (N), each the mean over the interval since the sample
        before (as the fingertip sensor reports it).
    position : array_like, shape (n,)
        Fingertip travel along the push (m).

    Returns
    -------
    mass, friction_force : Estimate
        Mass (kg) and ``mu_k m g`` (N), each with its fit standard error.

    Raises
    ------
    EstimationError
        If the force barely changes (mass and friction cannot be told apart), or the fit gives
        no positive mass.
    """
    t, f, x = (np.asarray(a, dtype=float) for a in (t, force, position))
    if len(t) < 10:
        raise EstimationError("too few samples of the accelerating push")
    tau = t - t[0]
    dt = np.diff(tau)
    # Each force sample is the mean over the interval before it (the sensor integrates): the
    # impulse over an interval is exact, and so is the travel it adds if the force is even.
    impulse = np.concatenate([[0.0], np.cumsum(f[1:] * dt)])
    G = np.concatenate([[0.0], np.cumsum(impulse[:-1] * dt + 0.5 * f[1:] * dt**2)])
    base = np.stack([np.ones_like(tau), tau, -0.5 * tau**2], axis=-1)
    # With a constant force G is a multiple of t^2: the push must change its acceleration.
    along = matvec(base, lstsq(base, G)[0])
    if norm(G - along) < 1e-3 * norm(G):
        raise EstimationError("the push hardly changed its acceleration: mass and friction cannot be told apart")
    design = np.column_stack([base, G])
    solution, residual = lstsq(design, x)
    sigma2 = residual / max(len(x) - 4, 1)
    covariance = sigma2 * inverse(matmul(design.T, design))
    mu_g, inverse_mass = float(solution[2]), float(solution[3])
    if inverse_mass <= 0.0:
        raise EstimationError("the accelerating push gave no positive mass (the finger lost the object?)")
    mass = 1.0 / inverse_mass
    friction = mu_g * mass
    # First-order error propagation through m = 1/w and F = c/w.
    var_w, var_c, cov_cw = covariance[3, 3], covariance[2, 2], covariance[2, 3]
    std_mass = float(np.sqrt(var_w)) * mass**2
    grad = np.array([mass, -mu_g * mass**2])  # dF/dc, dF/dw
    std_friction = float(np.sqrt(max(dot(grad, matvec(np.array([[var_c, cov_cw], [cov_cw, var_w]]), grad)), 0.0)))
    n = len(x)
    return Estimate(mass, std_mass, n), Estimate(friction, std_friction, n)


def coefficient(force: float | Estimate, mass: float | Estimate) -> Estimate:
    """A friction coefficient from a friction force and the mass: ``mu = F / (m g)``, errors propagated."""
    F = force if isinstance(force, Estimate) else Estimate(float(force), 0.0, 1)
    m = mass if isinstance(mass, Estimate) else Estimate(float(mass), 0.0, 1)
    mu = F.value / float(normal_force(m.value))
    relative = np.hypot(F.std / F.value if F.value else 0.0, m.std / m.value)
    return Estimate(float(mu), float(abs(mu) * relative), min(F.n, m.n))


def finger_friction(
    t: ArrayLike, normal: ArrayLike, tangential: ArrayLike, advance: ArrayLike, noise: float, settle: float = 0.2
) -> tuple[Estimate, Estimate]:
    """Finger-object friction from sliding the finger along a pressed face (paper Fig. 5).

    The finger presses the resting object's face and is moved along it: the force along the face
    rises while the finger sticks, up to ``mu_s`` times the pressing force where it slips, then
    stays near ``mu_k`` times it while the finger slides. The same break-away analysis as the
    table's (:func:`breakaway_and_sliding`) runs on the force along the face.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times (s).
    normal : array_like, shape (n,)
        Force pressing into the face (N), > 0 (held about constant by the robot).
    tangential : array_like, shape (n,)
        Force along the face, in the direction the finger is moved (N).
    advance : array_like, shape (n,)
        Fingertip travel along the face (m; the object is at rest): nil while it sticks.
    noise : float
        Force noise standard deviation (N).
    settle : float
        Seconds after the first slip before the sliding ratio is averaged.

    Returns
    -------
    static, kinetic : Estimate
        ``mu_s``: the force along the face at the slip (the ramp's line) over the mean pressing
        force during the ramp; ``mu_k``: the mean force along the face while sliding over the
        mean pressing force (a ratio of means, unbiased by the noise, unlike a mean of ratios).

    Raises
    ------
    EstimationError
        If the force along the face never rises above the noise, or the finger never slips.
    """
    t, n, f, x = (np.asarray(a, dtype=float) for a in (t, normal, tangential, advance))
    found = _breakaway(t, f, x, noise, settle, FINGER_RAMP, whole=True)
    first = found.begin
    pressing = _mean(n[first : found.peak + 1])
    static = found.value.value / pressing.value
    static_std = static * float(np.hypot(found.value.std / found.value.value, pressing.std / pressing.value))
    slide_t, slide_n = _mean(f[found.sliding]), _mean(n[found.sliding])
    kinetic = slide_t.value / slide_n.value
    kinetic_std = kinetic * float(np.hypot(slide_t.std / slide_t.value, slide_n.std / slide_n.value))
    return Estimate(static, static_std, found.value.n), Estimate(kinetic, kinetic_std, slide_t.n)


def resting_motion(positions: Array, sigmas: float, floor: float) -> tuple[float, float]:
    """How far the camera saw a resting object move (its first third of poses to its last), and
    how far the camera's own noise could make it seem to (``sigmas`` deviations of that difference,
    the noise taken from the scatter of the poses about their thirds' means; at least ``floor``)."""
    third = max(len(positions) // 3, 2)
    first, last = positions[:third], positions[-third:]
    moved = float(np.hypot(*(last.mean(axis=0) - first.mean(axis=0))))
    scatter = np.concatenate([first - first.mean(axis=0), last - last.mean(axis=0)])
    sigma = float(np.sqrt((scatter**2).sum() / max(2 * (len(scatter) - 2), 1)))  # per axis
    limit = sigmas * sigma * math.sqrt(2.0 * (1.0 / len(first) + 1.0 / len(last)))
    return moved, max(floor, limit)


def force_ratio(raw: list[tuple[float, float, float, float, float]], normal: Array, along: Array) -> float:
    """The force along the face over the force into it, over a few samples (t, fx, fy, x, y)."""
    force = np.array([r[1:3] for r in raw]).sum(axis=0)
    return dot(force, along) / max(dot(force, normal), 1e-12)


def travel(positions: list[float], window: int = 5) -> float:
    """How far a noisy position has moved: the mean of its last samples less that of its first."""
    if len(positions) < 2 * window:
        return 0.0
    return (sum(positions[-window:]) - sum(positions[:window])) / window
