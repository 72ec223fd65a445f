"""How pushes differ: the finger friction's distribution over pushes, and the final poses it predicts.

A single fitted friction (:func:`pushcli.robot.fit.fit`) predicts the typical push; real pushes
that look alike differ (docs/spread.md). Here each push's own friction is profiled: its open-loop
prediction is scored over a grid of finger friction values (the m_max factor and the rest held at
the pooled fit), which tells how well the push pins its friction down (a push straight at a
face's middle hardly does). A lognormal distribution over pushes is then fitted by its marginal
likelihood (a random-effects estimate: each push's profile, not its best value, so a push that
says little about its friction does not widen the spread). What the distribution still
leaves unexplained of the fitted pushes' final errors (their mean square less the distribution's
own variance, per coordinate: ``_own_error``) is the model's own error, kept beside it
(:class:`~pushcli.model.params.Variation`).

:func:`sample_finals` draws parameter sets from a variation and predicts the push's final pose
under each, with the batched model step the fit uses.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pushcli.errors import InputError
from pushcli.model.params import Variation
from pushcli.model.se2 import wrap_angle
from pushcli.model.shapes import Shape
from pushcli.robot.fit import POINTS_PER_PUSH, Batch, Parameters, RecordedPush, residuals
from pushcli.robot.predict.paper import Contact

Array = NDArray[np.float64]

#: The finger friction values each push is profiled at (the fit's bounds, evenly in log).
MU_GRID = np.exp(np.linspace(math.log(0.01), math.log(2.0), 36))
#: The profiles are interpolated onto this many values for the marginal likelihood.
FINE = 240
#: Bounds of the distribution's log-standard deviation (below the coarse grid's step a narrower
#: one cannot be told apart; above, the friction is as good as unknown).
SIGMA_BOUNDS = (0.05, 3.0)


@dataclass(frozen=True)
class Profiles:
    """Each push's open-loop fit over :data:`MU_GRID`: ``cost`` (k, g) the sum of squared pose
    residuals (m^2, the angle times the footprint's radius), ``finals`` (g, k, 3) the predicted and
    ``recorded`` (k, 3) the recorded final pose (table frame, theta unwrapped along the push),
    ``travel`` (k,) the fingertip's travel while it pushes in the pooled fit's prediction (m)."""

    cost: Array
    finals: Array
    recorded: Array
    travel: Array

    def best(self) -> Array:
        """Each push's own best finger friction (of the fine grid), (k,)."""
        fine, cost = _fine(self)
        return np.asarray(np.exp(fine[cost.argmin(axis=1)]), dtype=float)


@dataclass(frozen=True)
class VariationFit:
    """:func:`estimate_variation`'s result: the variation, each push's own best friction, and the
    per-coordinate residual variance the profiles were scaled with (m^2)."""

    variation: Variation
    per_push_mu: tuple[float, ...]
    residual_variance: float


def profiles(
    pushes: Sequence[RecordedPush], shape: Shape, f_k: float, base: Parameters, contact: Contact = "geometry"
) -> Profiles:
    """Every push predicted at each friction of :data:`MU_GRID`, the rest ``base`` (one batch)."""
    batch = Batch(pushes)
    # base first: its steps say how far each push's fingertip travels while it pushes
    variants = [base, *(dataclasses.replace(base, finger_mu=float(mu)) for mu in MU_GRID)]
    predicted, pushing = batch.predict_pushing(shape, variants, f_k, contact)
    mine, theirs = batch.at_poses(predicted[:, 1:])
    r = residuals(mine, theirs[None], shape.radius)
    ends = np.array([p.poses[-1, 0] for p in pushes])
    return Profiles(
        cost=(r**2).sum(axis=(2, 3)).T,
        finals=mine[:, :, -1],
        recorded=theirs[:, -1],
        travel=batch.pushed_travel(pushing[:, 0], ends),
    )


def _fine(p: Profiles) -> tuple[Array, Array]:
    grid = np.log(MU_GRID)
    fine = np.linspace(grid[0], grid[-1], FINE)
    return fine, np.array([np.interp(fine, grid, c) for c in p.cost])


def estimate_variation(
    pushes: Sequence[RecordedPush],
    shape: Shape,
    f_k: float,
    base: Parameters,
    contact: Contact = "geometry",
    method: str = "profile",
) -> VariationFit:
    """The finger friction's distribution over ``pushes`` and the model's remaining error.

    Parameters
    ----------
    pushes : sequence of RecordedPush
        At least two recorded pushes.
    shape : Rectangle or Polygon
        The object's footprint.
    f_k : float
        Kinetic ``f_max`` (N), for ``contact="force"``.
    base : Parameters
        The pooled fit's values: the m_max factor, centre of friction and radius held fixed.
    contact : {"geometry", "force"}
        The predictor's contact test.
    method : {"profile", "best"}
        ``profile``: the lognormal's median and log-std by marginal likelihood over each push's
        friction profile (each push weighted by how well it pins its friction down). ``best``:
        the mean and standard deviation of the log of each push's own best value (every push
        counted alike; the alternative the benchmark measures it against).

    Raises
    ------
    InputError
        For fewer than two pushes, or an unknown ``method``.
    """
    from scipy.optimize import minimize  # the data extra, as the fit

    if len(pushes) < 2:
        raise InputError("the push-to-push variation needs at least 2 pushes")
    if method not in ("profile", "best"):
        raise InputError(f"unknown variation method {method!r}: profile or best")
    p = profiles(pushes, shape, f_k, base, contact)
    fine, cost = _fine(p)
    k = len(pushes)
    at = cost.argmin(axis=1)
    best = fine[at]
    # Per coordinate, the residuals' variance at each push's own best friction; the push's
    # compared poses follow one another along one path, so they count as one pose's worth.
    variance = float(cost[np.arange(k), at].sum() / (k * POINTS_PER_PUSH * 3))
    loglik = -cost / (2.0 * max(variance, 1e-12) * POINTS_PER_PUSH)
    lo, hi = math.log(SIGMA_BOUNDS[0]), math.log(SIGMA_BOUNDS[1])
    start = np.array([best.mean(), max(min(math.log(max(float(best.std(ddof=1)), 1e-3)), hi), lo)])
    if method == "profile":

        def nll(x: Array) -> float:
            w = -0.5 * ((fine - x[0]) / math.exp(x[1])) ** 2
            w -= _logsumexp(w)
            return -float(_logsumexp(loglik + w[None], axis=1).sum())

        found = minimize(nll, start, method="L-BFGS-B", bounds=[(fine[0], fine[-1]), (lo, hi)])
        median, sigma = math.exp(float(found.x[0])), math.exp(float(found.x[1]))
    else:
        median, sigma = math.exp(float(best.mean())), float(np.clip(best.std(ddof=1), *SIGMA_BOUNDS))
    position, angle = _own_error(p, median, sigma)
    variation = Variation(
        finger_mu_median=median,
        finger_mu_sigma_log=sigma,
        position_std=position,
        angle_std=angle,
        travel=float(p.travel.mean()),
        pushes=k,
    )
    return VariationFit(variation, tuple(float(v) for v in np.exp(best)), variance)


def _own_error(p: Profiles, median: float, sigma: float) -> tuple[float, float]:
    """The model's own error (position per axis, m; angle, rad): what the friction's distribution
    leaves of the fitted pushes' final errors. Under the distribution (weighted on the grid) each
    push's final pose has a mean and a variance; the recorded final's mean squared distance from
    that mean, less the mean of that variance, is the error's variance (moments, per coordinate;
    none below zero). Each push's own best friction would leave less, but that best is fitted to
    the push itself, and the error so measured falls short of what a new push shows."""
    w = np.exp(-0.5 * ((np.log(MU_GRID) - math.log(median)) / sigma) ** 2)
    w = w / w.sum()
    finals = p.finals.copy()
    finals[..., 2] = p.recorded[None, :, 2] + wrap_angle(finals[..., 2] - p.recorded[None, :, 2])
    mean = (w[:, None, None] * finals).sum(axis=0)
    spread = (w[:, None, None] * (finals - mean) ** 2).sum(axis=0)
    d2 = (p.recorded - mean) ** 2
    position = max(float(np.mean(d2[:, :2]) - np.mean(spread[:, :2])), 0.0)
    angle = max(float(np.mean(d2[:, 2]) - np.mean(spread[:, 2])), 0.0)
    return math.sqrt(position), math.sqrt(angle)


def _logsumexp(a: Array, axis: int | None = None) -> Array:
    from scipy.special import logsumexp

    return np.asarray(logsumexp(a, axis=axis))


def draw_parameters(variation: Variation, base: Parameters, n: int, rng: np.random.Generator) -> list[Parameters]:
    """``n`` parameter sets: ``base`` with the finger friction drawn from ``variation`` (within the
    fit's bounds, 0.01 to 2)."""
    mu = variation.finger_mu_median * np.exp(variation.finger_mu_sigma_log * rng.standard_normal(n))
    return [dataclasses.replace(base, finger_mu=float(m)) for m in np.clip(mu, MU_GRID[0], MU_GRID[-1])]


def sample_finals(
    push: RecordedPush,
    shape: Shape,
    f_k: float,
    base: Parameters,
    variation: Variation,
    n: int,
    rng: np.random.Generator,
    until: float | None = None,
    contact: Contact = "geometry",
) -> tuple[Array, Array]:
    """The point prediction (3,) and ``n`` drawn final poses (n, 3) of ``push`` at ``until`` (s;
    default its last fingertip sample), open loop from its first object pose.

    Each draw's friction comes from ``variation`` (:func:`draw_parameters`) and its pose gets the
    model's own error, scaled with the fingertip's travel while it pushes in the point prediction
    (:meth:`~pushcli.robot.fit.Batch.pushed_travel`). Angles are unwrapped about the point
    prediction's. The same ``rng`` state gives the same draws.

    Raises
    ------
    InputError
        For ``n`` < 1.
    """
    if n < 1:
        raise InputError(f"--spread must be at least 1 draw, got {n}")
    end = float(push.tips[-1, 0]) if until is None else until
    variants = [base, *draw_parameters(variation, base, n, rng)]
    batch = Batch([push])
    predicted, pushing = batch.predict_pushing(shape, variants, f_k, contact)
    out = predicted[:, :, 0]  # (samples, v, 3)
    out[..., 2] = np.unwrap(out[..., 2], axis=0)
    t = batch.time[:, 0]
    at = np.array([[np.interp(end, t, out[:, v, c]) for c in range(3)] for v in range(len(variants))])
    point, finals = at[0], at[1:]
    finals[:, 2] = point[2] + wrap_angle(finals[:, 2] - point[2])
    pushed = float(batch.pushed_travel(pushing[:, 0], np.array([end]))[0])
    scale = pushed / variation.travel if variation.travel > 0 else 0.0
    noise = rng.standard_normal((n, 3))
    finals[:, :2] += variation.position_std * scale * noise[:, :2]
    finals[:, 2] += variation.angle_std * scale * noise[:, 2]
    return point, finals
