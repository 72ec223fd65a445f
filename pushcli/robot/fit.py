"""Fast adaptation from pushes: the model's parameters that make it predict recorded pushes.

The paper adapts its model by probing the object (Sec. V); on recorded pushes (real ones, or the
simulator's) the same parameters show in how the object moved. Each push is predicted open loop
from its first object pose through the fingertip stream, by the predictor's own model step
(:func:`~pushcli.robot.predict.paper.push_steps`, all pushes and parameter variants in one batch),
and the parameters that bring the predicted poses closest to the recorded ones are found by
least squares:

* ``m_max_scale``: the factor on the uniform-pressure ``m_max / f_max`` (the limit surface's
  shape: how the pressure is spread, the one length that shapes the motion);
* the finger-object friction coefficient (one value: the fit cannot tell static from kinetic);
* the centre of friction's offset from the footprint's centroid (an uneven pressure), optional;
* (the probe radius, when it is not known, is measured directly by the runner: the median distance
  of the fingertip's centre from the outline while the object moves, ``pushcli.data.outline_fit``).

Each value's standard deviation comes from the data: the parameter covariance of the least-squares
fit, clustered by push (residuals of one push are not independent), so it shrinks with the number
of pushes, not with their sampling rate.

It sees only sensor streams (fingertip positions, object poses) and the object's footprint.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pushcli.errors import InputError
from pushcli.model.limit_surface import mean_distance
from pushcli.model.se2 import wrap_angle
from pushcli.model.shapes import Shape
from pushcli.robot.predict.paper import SMOOTHING, Contact, Rows, finger_motion, push_steps

Array = NDArray[np.float64]

#: Object poses per push that the fit compares (evenly spaced in time, the last one included).
POINTS_PER_PUSH = 10
#: Finite-difference steps of the parameters (log m_max_scale, mu, cof x, cof y in m).
STEPS = {"m_max_scale": 1e-3, "finger_mu": 1e-3, "cof_x": 1e-4, "cof_y": 1e-4}
PARAMETERS = tuple(STEPS)
#: Starting points of a fit's least squares (the given start, then points spread over the bounds).
STARTS = 3


@dataclass(frozen=True)
class RecordedPush:
    """One recorded push, as the robot saw it.

    ``tips`` (n, 5): fingertip samples t (s), x, y (m), fx, fy (N) in the table frame;
    ``poses`` (k, 4): object poses t (s), x, y (m), theta (rad), sorted by time.
    """

    name: str
    tips: Array
    poses: Array
    radius: float | None = None  # m: the fingertip's radius, where the recording says it

    def __post_init__(self) -> None:
        if self.tips.ndim != 2 or self.tips.shape[1] != 5 or len(self.tips) < 2:
            raise InputError(f"{self.name}: needs at least 2 fingertip samples (t, x, y, fx, fy)")
        if self.poses.ndim != 2 or self.poses.shape[1] != 4 or len(self.poses) < 2:
            raise InputError(f"{self.name}: needs at least 2 object poses (t, x, y, theta)")


@dataclass(frozen=True)
class Parameters:
    """The model parameters a fit adjusts (the rest of the model is the object config's)."""

    m_max_scale: float = 1.0
    finger_mu: float = 0.3
    cof_x: float = 0.0  # m, object frame
    cof_y: float = 0.0
    radius: float = 0.00475  # m

    def vector(self, names: Sequence[str]) -> Array:
        return np.array([math.log(self.m_max_scale) if n == "m_max_scale" else getattr(self, n) for n in names])

    def with_vector(self, names: Sequence[str], x: Array) -> Parameters:
        values = {n: math.exp(v) if n == "m_max_scale" else float(v) for n, v in zip(names, x, strict=True)}
        return Parameters(**{**self.__dict__, **values})


@dataclass(frozen=True)
class Fit:
    """A fit's result: the values, their standard deviations, and how well it predicts."""

    parameters: Parameters
    std: dict[str, float]  # of each fitted parameter (m_max_scale: of the factor, not its log)
    fitted: tuple[str, ...]
    pushes: int
    rms_position: float  # m, over the compared poses
    rms_angle: float  # rad
    iterations: int
    #: Each start's final cost (half the sum of squared residuals) and values, in start order.
    starts: tuple[tuple[float, Parameters], ...] = ()


class Batch:
    """Pushes laid out for the batched open-loop prediction: the fingertip streams padded to one
    length, with the predictor's smoothing (``SMOOTHING`` samples) applied per push."""

    def __init__(self, pushes: Sequence[RecordedPush]) -> None:
        if not pushes:
            raise InputError("no pushes to fit")
        self.pushes = list(pushes)
        n = max(len(p.tips) for p in pushes)
        k = len(pushes)
        self.length = n
        self.finger = np.zeros((n, k, 2))
        self.velocity = np.zeros((n, k, 2))
        self.force = np.zeros((n, k, 2))
        self.dt = np.zeros((n, k))
        self.time = np.zeros((n, k))
        self.active = np.zeros((n, k), dtype=bool)
        self.start = np.array([p.poses[0, 1:] for p in pushes])
        for j, p in enumerate(pushes):
            t, xy = p.tips[:, 0], p.tips[:, 1:3]
            m = len(t)
            self.finger[:m, j], self.finger[m:, j] = xy, xy[-1]
            self.time[:m, j], self.time[m:, j] = t, t[-1]
            for i in range(1, m):
                # The predictor's own smoothing, over the samples its window holds at sample i.
                self.dt[i, j], self.velocity[i, j], self.force[i, j] = finger_motion(
                    p.tips[max(0, i - SMOOTHING) : i + 1]
                )
            # The predictor steps at every sample after the first object pose (its start).
            self.active[1:m, j] = (t[1:] > p.poses[0, 0]) & (self.dt[1:m, j] > 0)

    def predict(self, shape: Shape, variants: Sequence[Parameters], f_k: float, contact: Contact = "geometry") -> Array:
        """Open-loop poses (n, v, k, 3) of every push under each parameter variant (v of them)."""
        return self.predict_pushing(shape, variants, f_k, contact)[0]

    def predict_pushing(
        self, shape: Shape, variants: Sequence[Parameters], f_k: float, contact: Contact = "geometry"
    ) -> tuple[Array, NDArray[np.bool_]]:
        """:meth:`predict`'s poses (n, v, k, 3), and where the finger pushes in each step (n, v, k)."""
        v, k = len(variants), len(self.pushes)
        rows = _rows(shape, variants, f_k, k)
        pose = np.tile(self.start, (v, 1))
        out = np.empty((self.length, v, k, 3))
        pushes = np.zeros((self.length, v, k), dtype=bool)
        out[0] = pose.reshape(v, k, 3)
        for i in range(1, self.length):
            active = np.tile(self.active[i], v)
            if active.any():
                force = (f_k, np.tile(self.force[i], (v, 1))) if contact == "force" else None
                moved, pushing, _ = push_steps(
                    shape,
                    rows,
                    pose,
                    np.tile(self.finger[i], (v, 1)),
                    np.tile(self.velocity[i], (v, 1)),
                    np.tile(self.dt[i], v),
                    force,
                )
                pose = np.where(active[:, None], moved, pose)
                pushes[i] = (active & pushing).reshape(v, k)
            out[i] = pose.reshape(v, k, 3)
        return out, pushes

    def pushed_travel(self, pushing: NDArray[np.bool_], until: Array | None = None) -> Array:
        """Each push's fingertip travel (k,) (m) over the steps where ``pushing`` (n, k) holds, up to
        ``until`` (k,) (s; default the whole push): the smoothed velocity times the step's
        duration, so the travel towards the object, the travel after it and a sensor's
        sample-to-sample jitter do not count."""
        step = np.hypot(self.velocity[..., 0], self.velocity[..., 1]) * self.dt
        keep = pushing if until is None else pushing & (self.time <= until[None, :])
        return np.asarray(np.where(keep, step, 0.0).sum(axis=0), dtype=float)

    def at_poses(self, predicted: Array, points: int = POINTS_PER_PUSH) -> tuple[Array, Array]:
        """Predicted (v, k, points, 3) and recorded (k, points, 3) poses at each push's comparison
        times: evenly spaced over its object poses, the last one included."""
        v, k = predicted.shape[1], predicted.shape[2]
        predicted = predicted.copy()
        predicted[..., 2] = np.unwrap(predicted[..., 2], axis=0)
        mine = np.empty((v, k, points, 3))
        theirs = np.empty((k, points, 3))
        for j, p in enumerate(self.pushes):
            times = np.linspace(p.poses[0, 0], p.poses[-1, 0], points + 1)[1:]
            theirs[j] = np.column_stack(
                [np.interp(times, p.poses[:, 0], p.poses[:, c]) for c in (1, 2)]
                + [np.interp(times, p.poses[:, 0], np.unwrap(p.poses[:, 3]))]
            )
            t = self.time[:, j]
            for c in range(3):
                mine[:, j, :, c] = np.stack([np.interp(times, t, predicted[:, q, j, c]) for q in range(v)])
        return mine, theirs


def _rows(shape: Shape, variants: Sequence[Parameters], f_k: float, k: int) -> Rows:
    """The model-step rows of ``k`` pushes under each variant (variant-major)."""
    rho = np.repeat([mean_distance(shape, (p.cof_x, p.cof_y)) * p.m_max_scale for p in variants], k)
    return Rows(
        rho=rho,
        m_k=f_k * rho,
        cof=np.repeat([[p.cof_x, p.cof_y] for p in variants], k, axis=0),
        mu_s=np.repeat([p.finger_mu for p in variants], k),
        mu_k=np.repeat([p.finger_mu for p in variants], k),
        radius=np.repeat([p.radius for p in variants], k),
    )


def residuals(mine: Array, theirs: Array, length: float) -> Array:
    """Pose errors (..., k, points, 3): position (m) and angle times ``length`` (m)."""
    d = mine - theirs
    d[..., 2] = wrap_angle(d[..., 2]) * length
    return d


def require_scipy() -> None:
    """Raise :class:`InputError` saying what to install when scipy (the ``data`` extra) is missing."""
    try:
        import scipy.optimize  # noqa: F401
    except ImportError:
        raise InputError("pushcli fit needs scipy: pip install 'pushcli[data]'") from None


def fit(
    pushes: Sequence[RecordedPush],
    shape: Shape,
    f_k: float,
    start: Parameters,
    names: Sequence[str] = ("m_max_scale", "finger_mu"),
    contact: Contact = "geometry",
    progress: Callable[[int, float], None] | None = None,
    starts: int = STARTS,
) -> Fit:
    """Fit ``names`` (of :data:`PARAMETERS`) to ``pushes`` by least squares, from ``start`` and
    ``starts - 1`` more starting points spread over the parameters' bounds; the lowest cost wins.

    Parameters
    ----------
    pushes : sequence of RecordedPush
        The recorded pushes.
    shape : Rectangle or Polygon
        The object's footprint, in the frame of its recorded poses.
    f_k : float
        Kinetic ``f_max`` (N), only for ``contact="force"``.
    start : Parameters
        Initial values (and the values of what is not fitted).
    names : sequence of str
        What to fit.
    contact : {"geometry", "force"}
        The predictor's contact test (:func:`~pushcli.robot.predict.paper.push_steps`).
    progress : callable, optional
        Called with (iteration, cost) after each evaluation.
    starts : int
        How many starting points (at least 1: ``start`` alone).
    """
    from scipy.optimize import least_squares  # the data extra; imported by the runner's check

    batch = Batch(pushes)
    names = tuple(names)
    unknown = [n for n in names if n not in PARAMETERS]
    if unknown:
        raise InputError(f"cannot fit {', '.join(unknown)}; choose from {', '.join(PARAMETERS)}")
    if starts < 1:
        raise InputError(f"a fit needs at least 1 starting point, got {starts}")
    length = shape.radius
    steps = np.array([STEPS[n] for n in names])
    cache: dict[bytes, tuple[Array, Array]] = {}
    calls = [0]

    def evaluate(x: Array) -> tuple[Array, Array]:
        key = x.tobytes()
        if key not in cache:
            variants = [start.with_vector(names, x)] + [start.with_vector(names, x + dx) for dx in np.diag(steps)]
            mine, theirs = batch.at_poses(batch.predict(shape, variants, f_k, contact))
            r = residuals(mine, theirs[None], length).reshape(len(variants), -1)
            jac = ((r[1:] - r[0]) / steps[:, None]).T
            cache.clear()
            cache[key] = (r[0], jac)
            calls[0] += 1
            if progress is not None:
                progress(calls[0], float(0.5 * r[0] @ r[0]))
        return cache[key]

    lower, upper = _bounds(names, shape)
    ends = []
    for x0 in _starts(start.vector(names), lower, upper, starts):
        solution = least_squares(
            lambda x: evaluate(x)[0], x0, jac=lambda x: evaluate(x)[1], bounds=(lower, upper), x_scale=steps * 100
        )
        ends.append((float(solution.cost), solution.x))
    # The lowest cost wins; of equal costs the earliest start (the given one first).
    x_best = min(ends, key=lambda end: end[0])[1]
    r, jac = evaluate(x_best)
    best = start.with_vector(names, x_best)
    std = _stds(names, best, r, jac, len(pushes))
    per = r.reshape(len(pushes), -1, 3)
    return Fit(
        parameters=best,
        std=std,
        fitted=names,
        pushes=len(pushes),
        rms_position=float(np.sqrt(np.mean(per[..., :2] ** 2))),
        rms_angle=float(np.sqrt(np.mean(per[..., 2] ** 2)) / length),
        iterations=calls[0],
        starts=tuple((cost, start.with_vector(names, x)) for cost, x in ends),
    )


def _starts(given: Array, lower: Array, upper: Array, count: int) -> list[Array]:
    """``count`` starting points of the least squares: the given one (clipped inside the bounds),
    then the first points of the Halton sequence (unscrambled: the same on every machine) spread
    over the box of the bounds, so that a local minimum near the given start is not taken for the
    best one."""
    from scipy.stats import qmc

    inside = lower + 1e-9, upper - 1e-9
    out = [np.clip(given, *inside)]
    if count > 1:
        # The sequence's first point is the box's corner (all zeros): skip it.
        spread = qmc.Halton(len(given), scramble=False).random(count)[1:]
        out += [np.clip(lower + u * (upper - lower), *inside) for u in spread]
    return out


def _bounds(names: Sequence[str], shape: Shape) -> tuple[Array, Array]:
    reach = 0.3 * shape.radius  # the centre of friction stays well inside the footprint
    table = {
        "m_max_scale": (math.log(0.2), math.log(5.0)),
        "finger_mu": (0.01, 2.0),
        "cof_x": (-reach, reach),
        "cof_y": (-reach, reach),
    }
    return np.array([table[n][0] for n in names]), np.array([table[n][1] for n in names])


def _stds(names: Sequence[str], best: Parameters, r: Array, jac: Array, pushes: int) -> dict[str, float]:
    """Standard deviations of the fitted values: the least-squares covariance, clustered by push
    (sandwich) when there are at least two pushes, else from the residuals' own spread with the
    push counted as one pose (its poses are not independent). Neither knows how differently the
    model errs from one push to the next: with fewer than about five pushes that spread is larger
    than the std says (README, Real pushes)."""
    p = len(names)
    bread = np.linalg.pinv(jac.T @ jac)
    if pushes >= 2:
        per_r = r.reshape(pushes, -1)
        per_j = jac.reshape(pushes, -1, p)
        scores = np.einsum("kn,knp->kp", per_r, per_j)
        meat = scores.T @ scores * pushes / (pushes - 1)
        cov = bread @ meat @ bread
    else:
        # One push: its compared poses follow one another along one path, so they are not
        # independent measurements; count the push as one pose's worth (x, y, theta).
        dof = max(len(r) - p, 1)
        cov = bread * float(r @ r) / dof * (len(r) // 3)
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    out = {}
    for n, s in zip(names, sd, strict=True):
        out[n] = float(s * best.m_max_scale) if n == "m_max_scale" else float(s)
    return out
