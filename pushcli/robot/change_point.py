"""Change points of exploration's records: where a rising force stops rising (the break-away of the
object on the table, the finger's slip on the face) and where a resting position starts to move.

Least-squares lines over every candidate window at once, from cumulative sums; the estimators of
:mod:`pushcli.robot.estimators` call these.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from pushcli.model._linalg import dot, matvec
from pushcli.model.params import Estimate

Array = NDArray[np.float64]
Indices = NDArray[np.intp]
Mask = NDArray[np.bool_]

#: Seconds left out between the ramp's line and the place where the force gives.
RAMP_GAP = 0.05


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


def ramp_top(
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
        top = dot(weight, np.where(fits, tops, 0.0) / weight.sum())
        spread_of_place = dot(weight, np.where(fits, (tops - top) ** 2, 0.0) / weight.sum())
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


def hinge(t: Array, x: Array, begin: int, end: int) -> tuple[int, Array]:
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
    sr, srr, srx = ramp.sum(1), (ramp * ramp).sum(1), matvec(ramp, xs)
    det = s1 * srr - sr**2
    ok = det > 1e-18
    v = np.where(ok, (s1 * srx - sr * sx) / np.where(ok, det, 1.0), 0.0)
    c = (sx - v * sr) / s1
    sse = np.where(ok, dot(xs, xs) - c * sx - v * srx, np.inf)
    best = int(np.argmin(sse))
    sigma2 = max(float(sse[best]) / max(n - 3, 1), 1e-18)
    cost[begin : begin + len(knees)] = (sse - sse[best]) / sigma2
    return begin + best, cost
