"""Estimators of the model's parameters from recorded fingertip streams (paper Sec. V, NOTES §4).

Pure functions over arrays, each returning a :class:`Estimate` (value, standard deviation,
sample count) or raising :class:`~pushcli.errors.EstimationError` when the data cannot give a
value. They see only what the robot measures: times, fingertip positions and forces.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.errors import EstimationError
from pushcli.model.limit_surface import normal_force
from pushcli.model.params import Estimate

Array = NDArray[np.float64]
Indices = NDArray[np.intp]
Mask = NDArray[np.bool_]


def combine(repetitions: Sequence[float], trim: float = 0.1) -> Estimate:
    """A robust mean, the sample standard deviation and the count of repeated estimates.

    The mean leaves out ``int(trim * n)`` values at each end (with the default, one at each end of
    10-19 repetitions, none of fewer than ten: a repetition whose slip or break-away was
    misplaced cannot drag the result). The standard deviation is of all values (0 for one).

    Raises
    ------
    EstimationError
        With no repetitions.
    """
    values = np.sort(np.asarray(repetitions, dtype=float))
    if len(values) == 0:
        raise EstimationError("no repetition gave a value")
    std = float(values.std(ddof=1)) if len(values) > 1 else 0.0
    cut = int(trim * len(values)) if len(values) >= 5 else 0
    kept = values[cut : len(values) - cut]
    return Estimate(float(kept.mean()), std, len(values))


@dataclass(frozen=True)
class _Breakaway:
    peak: int  # sample where the force tops out, just before the object gives
    value: Estimate  # the force there (fitted to the ramp)
    sliding: NDArray[np.bool_]  # samples of steady sliding after it
    begin: int  # first sample of the ramp fitted


def _breakaway(
    t: Array, f: Array, x: Array, noise: float, settle: float, window: float, whole: bool = False
) -> _Breakaway:
    smooth_f = np.convolve(f, np.ones(5) / 5.0, mode="same")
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
    smooth = np.convolve(x, np.ones(5) / 5.0, mode="same")
    rest = float(np.median(x[start : start + 5]))
    early = np.flatnonzero(smooth[start : onset + 1] > rest + KNEE_TRAVEL)
    gave, motion = _hinge(t, x, start, start + int(early[0]) if len(early) else onset)
    # The ramp's line starts where the force passed the contact threshold (a pushed object) or at
    # the record's start (``whole``: the ramp begins with the record, so no threshold, which
    # would pick a first sample for being high and tilt the line).
    peak, value = _ramp_top(t, f, start, onset, gave, motion, noise, window, late=not whole)
    sliding = (t > t[peak] + settle) & (True if whole else f > 5.0 * noise)
    if sliding.sum() < 10:
        raise EstimationError("it slid too briefly to measure the sliding force")
    return _Breakaway(peak, value, sliding, max(int(np.searchsorted(t, t[peak] - window)), start))


#: Travel (m) up to which the advance is fitted for the knee where the motion starts.
KNEE_TRAVEL = 0.0008

#: Seconds left out between the ramp's line and the place where the force gives.
RAMP_GAP = 0.05

#: Seconds of the rising force fitted by a line before the break-away: the last, slow part of
#: the table push's load; the whole rise of the finger's (it is even from the start).
TABLE_RAMP = 0.3
FINGER_RAMP = 1.2


class _Lines(NamedTuple):
    """For each candidate change point ``k``: the least-squares line of the force over its window
    ``[lo, k]`` and the level after ``k``, from the cumulative sums of the samples."""

    k: Indices  # the line's last sample
    lo: Indices  # the line's first sample
    sums: tuple[Array, ...]  # cumulative sums of 1, t, f, t^2, t f, f^2 (a leading 0)
    m: Array  # samples on the line, and their sums of t, f, t^2, t f
    st: Array
    sf: Array
    stt: Array
    stf: Array
    det: Array
    slope: Array
    intercept: Array
    line_sse: Array
    level_n: Indices
    level_sum: Array
    level_sse: Array

    @classmethod
    def fit(cls, c: Array, fs: Array, window: float) -> _Lines:
        """Every candidate's line (over the last ``window`` s before it) and level, at once."""
        n = len(c)
        zero = np.zeros(1)
        S1, St, Sf = (np.concatenate([zero, np.cumsum(v)]) for v in (np.ones(n), c, fs))
        Stt, Stf, Sff = (np.concatenate([zero, np.cumsum(v)]) for v in (c * c, c * fs, fs * fs))
        k = np.arange(2, n - 1)  # the line ends at k (>= 3 samples), the level has >= 1 sample
        lo = np.maximum(np.searchsorted(c, c[k] - window), 0)
        hi = k + 1

        def over(S: Array) -> Array:  # a cumulative sum's total over each candidate's line window
            return np.asarray(S[hi] - S[lo], dtype=float)

        m, st, sf, stt, stf, sff = (over(S) for S in (S1, St, Sf, Stt, Stf, Sff))
        det = m * stt - st**2
        slope = np.where(det > 0, (m * stf - st * sf) / np.where(det > 0, det, 1.0), 0.0)
        intercept = (sf - slope * st) / m
        line_sse = sff - intercept * sf - slope * stf
        level_n = n - hi
        level_sum, level_sq = Sf[n] - Sf[hi], Sff[n] - Sff[hi]
        level_sse = level_sq - level_sum**2 / level_n
        sums = (S1, St, Sf, Stt, Stf, Sff)
        return cls(k, lo, sums, m, st, sf, stt, stf, det, slope, intercept, line_sse, level_n, level_sum, level_sse)

    def plausible(self, c: Array, lag: Array, total: Array) -> Mask:
        """Candidates near where the motion started (``lag`` s from it), whose top is not below
        the level after them (static friction holds at least as much as kinetic)."""
        k, n = self.k, len(c)
        top_k = self.intercept + self.slope * c[np.minimum(k + 1, n - 1)]
        level_mean = self.level_sum / self.level_n
        level_error = np.sqrt(np.maximum(self.level_sse, 0.0) / np.maximum(self.level_n - 1, 1) / self.level_n)
        physical = top_k >= level_mean - 2.0 * level_error
        return np.asarray((np.abs(lag) <= 0.15) & np.isfinite(total) & physical)

    def carried_on(self, ts: Array, mid: Array, close: Mask, noise: float) -> tuple[Mask, Array, Array]:
        """The ramp's line fitted up to ``RAMP_GAP`` s before each candidate and carried on to its
        place ``mid``: which candidates it fits (``close`` ones with >= 3 samples), its value
        there, and the cost of the samples left out lying off it (in units of the noise)."""
        S1, St, Sf, Stt, Stf, Sff = self.sums
        k, lo = self.k, self.lo
        gap = max(1, round(RAMP_GAP / max(float(np.median(np.diff(ts))), 1e-9)))
        hi_gap = np.maximum(k + 1 - gap, lo)
        mg = S1[hi_gap] - S1[lo]
        stg, sfg, sttg, stfg = (S[hi_gap] - S[lo] for S in (St, Sf, Stt, Stf))
        detg = mg * sttg - stg**2
        fits = close & (mg >= 3) & (detg > 0)
        if not fits.any():
            fits = close
            mg, stg, sfg, sttg, stfg, detg = self.m, self.st, self.sf, self.stt, self.stf, self.det
        slope_g = np.where(detg > 0, (mg * stfg - stg * sfg) / np.where(detg > 0, detg, 1.0), 0.0)
        intercept_g = (sfg - slope_g * stg) / np.maximum(mg, 1)
        tops = intercept_g + slope_g * mid
        # The samples left out must still lie on the carried-on line if the force rose until k: a
        # place too late has them down at the level already, which costs.
        n_gap = S1[k + 1] - S1[hi_gap]
        sf_gap, st_gap = Sf[k + 1] - Sf[hi_gap], St[k + 1] - St[hi_gap]
        sff_gap, stf_gap, stt_gap = Sff[k + 1] - Sff[hi_gap], Stf[k + 1] - Stf[hi_gap], Stt[k + 1] - Stt[hi_gap]
        a, b = intercept_g, slope_g
        gap_sse = sff_gap - 2 * a * sf_gap - 2 * b * stf_gap + a * a * n_gap + 2 * a * b * st_gap + b * b * stt_gap
        return fits, tops, np.maximum(gap_sse, 0.0) / max(noise, 1e-12) ** 2


def _ramp_top(
    t: Array, f: Array, begin: int, end: int, near: int, motion: Array, noise: float, window: float, late: bool
) -> tuple[int, Estimate]:
    """Where a rising force stops rising, and its value there.

    A change point: the force in ``[begin, end]`` is a line (the ramp, fitted over the last
    ``window`` s) up to sample ``k`` and about constant after it (the object, or the finger,
    slides), while the position rests until ``k`` and then moves. ``k``, searched within 0.15 s
    of sample ``near`` (the position's own knee), minimises both misfits together, each in units
    of its noise (``motion``: the position's, per sample; ``noise``: the force's deviation). The
    position places the change when the force hardly drops at it (static and kinetic friction
    alike); the force when the position creeps. Static friction is never below kinetic: a
    candidate whose top lies below the level after it is no break-away. The line's value at ``k`` is the break-away
    force: the largest noisy sample would overshoot it by about two noise deviations.
    """
    ts, fs = t[begin : end + 1], f[begin : end + 1]
    n = len(ts)
    if n < 4:
        return end, Estimate(float(f[end]), 0.0, 1)
    c = ts - ts[0]  # centred times keep the sums well conditioned
    lines = _Lines.fit(c, fs, window)
    k, m = lines.k, lines.m
    # Samples before the line's window (the ramp's start) are not part of either model; score
    # each candidate per sample it explains, so that shorter lines are not favoured.
    force_cost = (lines.line_sse + lines.level_sse) / (m + lines.level_n) * n / max(noise, 1e-12) ** 2
    total = force_cost + motion[begin + k]
    # Near where the motion started only: a noise spike far along the level, or early on the
    # ramp, cannot pass for the top.
    close = lines.plausible(c, c[k] - (t[near] - ts[0]), total)
    best = int(np.argmin(np.where(close, total, np.inf))) if close.any() else int(np.argmin(force_cost))
    # The force gave somewhere in the interval after sample k, in the middle on average. Each
    # sample is the mean force over the interval before it, so the ramp's line, drawn through
    # the samples at their times, runs half an interval late: the middle of the next interval is
    # where the line reads the force at the give, which is sample k + 1's time. A pushed object
    # (``late``) gets going only gradually, its force still rising a little after it gave: the
    # change is seen about an interval late, and sample k's time is the one.
    mid = c[k] if late else c[np.minimum(k + 1, n - 1)]
    # The value there comes from the ramp's line fitted a little before the place, then carried
    # on to it: a place a little early or late then reads the top low or high by the same amount
    # (the line through the place itself would bend down to the level if late, and so read low
    # either way). Where the place is ambiguous (the force hardly drops, the finger creeps) the
    # value is averaged over the places, each weighted by its likelihood exp(-misfit / 2).
    fits, tops, gap_cost = lines.carried_on(ts, mid, close, noise)
    total = total + gap_cost
    best = int(np.argmin(np.where(fits, total, np.inf))) if fits.any() else best
    kb, mb = int(k[best]), int(m[best])
    if fits.any():
        with np.errstate(invalid="ignore", over="ignore"):
            weight = np.where(fits, np.exp(-0.5 * np.where(fits, total - total[best], 0.0)), 0.0)
        top = float(weight @ np.where(fits, tops, 0.0) / weight.sum())
        spread_of_place = float(weight @ np.where(fits, (tops - top) ** 2, 0.0) / weight.sum())
    else:
        top, spread_of_place = float(lines.intercept[best] + lines.slope[best] * mid[best]), 0.0
    at = float(mid[best])
    dof = max(mb - 2, 1)
    sigma2 = max(float(lines.line_sse[best]), 0.0) / dof
    # Standard error of the full line's value at the place (a rough stand-in for the carried-on
    # line's), and the spread over the plausible places.
    mean_c = float(lines.st[best] / mb)
    spread = float(lines.stt[best] - mb * mean_c**2)
    var = sigma2 * (1.0 / mb + (at - mean_c) ** 2 / spread) if spread > 0 else sigma2
    return begin + kb, Estimate(top, float(np.sqrt(var + spread_of_place)), mb)


def _hinge(t: Array, x: Array, begin: int, end: int) -> tuple[int, Array]:
    """Where a position at rest starts to move: the knee of ``x = c + v max(0, t - t_k)`` fitted
    to samples ``begin..end`` (least squares over every candidate knee).

    Returns the best knee's sample and, for every sample of ``t``, how much worse a knee there
    fits, in units of the position noise variance (``inf`` outside the candidates).
    """
    cost = np.full(len(t), np.inf)
    ts, xs = t[begin : end + 1], x[begin : end + 1]
    n = len(ts)
    if n < 4:
        cost[begin] = 0.0
        return begin, cost
    knees = ts[:-2]
    ramp = np.maximum(ts[None, :] - knees[:, None], 0.0)  # (candidates, samples)
    s1, sx = float(n), float(xs.sum())
    sr, srr, srx = ramp.sum(1), (ramp * ramp).sum(1), ramp @ xs
    det = s1 * srr - sr**2
    ok = det > 1e-18
    v = np.where(ok, (s1 * srx - sr * sx) / np.where(ok, det, 1.0), 0.0)
    c = (sx - v * sr) / s1
    sse = np.where(ok, float(xs @ xs) - c * sx - v * srx, np.inf)
    best = int(np.argmin(sse))
    sigma2 = max(float(sse[best]) / max(n - 3, 1), 1e-18)
    cost[begin : begin + len(knees)] = (sse - sse[best]) / sigma2
    return begin + best, cost


def _mean(values: Array) -> Estimate:
    return Estimate(float(values.mean()), float(values.std() / np.sqrt(len(values))), len(values))


def breakaway_and_sliding(
    t: ArrayLike, force: ArrayLike, advance: ArrayLike, noise: float, settle: float = 0.3
) -> tuple[Estimate, Estimate]:
    """The force at which a pushed object breaks away, and the force that keeps it sliding.

    A slow push through the centre loads the object until static friction gives (``mu_s m g``,
    the spike the paper looks for, Sec. V); then it slides at ``mu_k m g`` (NOTES §4).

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
    smooth = np.convolve(advance, np.ones(9) / 9.0, mode="same")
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
    along = base @ np.linalg.lstsq(base, G, rcond=None)[0]
    if float(np.linalg.norm(G - along)) < 1e-3 * float(np.linalg.norm(G)):
        raise EstimationError("the push hardly changed its acceleration: mass and friction cannot be told apart")
    design = np.column_stack([base, G])
    solution, residuals, _, _ = np.linalg.lstsq(design, x, rcond=None)
    sigma2 = float(residuals[0]) / max(len(x) - 4, 1) if len(residuals) else 0.0
    covariance = sigma2 * np.linalg.inv(design.T @ design)
    mu_g, inverse_mass = float(solution[2]), float(solution[3])
    if inverse_mass <= 0.0:
        raise EstimationError("the accelerating push gave no positive mass (the finger lost the object?)")
    mass = 1.0 / inverse_mass
    friction = mu_g * mass
    # First-order error propagation through m = 1/w and F = c/w.
    var_w, var_c, cov_cw = covariance[3, 3], covariance[2, 2], covariance[2, 3]
    std_mass = float(np.sqrt(var_w)) * mass**2
    grad = np.array([mass, -mu_g * mass**2])  # dF/dc, dF/dw
    std_friction = float(np.sqrt(max(grad @ np.array([[var_c, cov_cw], [cov_cw, var_w]]) @ grad, 0.0)))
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
    return float(force @ along) / max(float(force @ normal), 1e-12)


def travel(positions: list[float], window: int = 5) -> float:
    """How far a noisy position has moved: the mean of its last samples less that of its first."""
    if len(positions) < 2 * window:
        return 0.0
    return (sum(positions[-window:]) - sum(positions[:window])) / window
