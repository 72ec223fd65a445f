"""What a recorded push must satisfy physically, as array functions: when the probe pushes, which
way its force points, and how far its centre stays from the object's outline.

Every stream is an array of rows ``[t, ...]`` with ``t`` in seconds, sorted, one frame (the
dataset's table frame). Nothing here reads files; :mod:`pushcli.data.mcube` applies these checks
to a file's streams.

- **Pushing**: the object's speed from its poses and the probe's speed both above
  :data:`PUSH_SPEED`, each measured as the displacement over :data:`SPEED_WINDOW` either side of
  the instant (motion capture jitters by about 0.1 mm, which sample to sample at 250 Hz would be
  25 mm/s).
- **Force convention**: while the probe pushes, the force it applies to the object points along
  its motion (the probe does positive work: the power into the object and the friction at the
  contact are both >= 0, so ``F . v_probe >= 0`` whatever the contact does).
- **Tare**: the probe rests before it moves and after it stops. In the MIT push dataset it
  starts touching the object (the object moves within 1-3 mm of probe travel), so either rest
  can hold a contact force (up to 5 N in the ABS files) besides the sensor's offset. A contact
  force lies between the offset and the pushing force, so of the two rests the one farther from
  the (median) force while pushing is taken as the offset.
- **Outline**: the probe centre stays at least the probe radius outside the outline; evaluated at
  the object poses (the probe's regular stream interpolated there), its depth smoothed by a
  running median of :data:`DEPTH_MEDIAN` poses: poses that arrive in a burst after a gap carry
  late timestamps (up to about 40 ms in the plywood copies) and put a moving probe a few mm
  "inside" for one or two poses, where a wrong outline puts it inside at every pose.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

from pushcli.model.se2 import to_frame
from pushcli.model.shapes import Shape

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
Force = Literal["applied", "reaction", "contradicts"]

PUSH_SPEED = 0.005  # m/s: object and probe both faster: the probe pushes
SPEED_WINDOW = 0.02  # s: speeds are displacements over this much time either side, / (2 x this)
REST_TRAVEL = 0.0002  # m: the probe rests while within this of its first (or last) position
SETTLE = 0.05  # s after the probe stops before its force counts as at rest
TARE_SAMPLES = 10  # force samples a rest needs to serve as the offset
FORCE_FLOOR = 0.1  # N: a tared force smaller than this has no direction worth counting
FORCE_SAMPLES = 10  # pushing samples with a force above the floor needed to decide anything
FORCE_SHARE = 0.5  # ... and the share of the pushing samples they must be
AGREE = 0.8  # share of those samples along the motion for "applied" (<= 1 - AGREE: "reaction")
DEPTH_MEDIAN = 5  # object poses in the running median of the outline depth


def velocity(stream: Array, t: Array, half: float = SPEED_WINDOW) -> Array:
    """Velocity of a stream's position at times ``t``, from its displacement over ``t +- half``.

    Parameters
    ----------
    stream : ndarray, shape (n, >= 3)
        Rows ``[t, x, y, ...]`` (s, m, m), sorted by time.
    t : ndarray, shape (k,)
        Query times (s); outside the stream's span its end positions hold.
    half : float
        Half-width of the window (s).

    Returns
    -------
    ndarray, shape (k, 2)
        ``[vx, vy]`` (m/s), table frame.
    """
    ts = stream[:, 0]
    moved = [np.interp(t + half, ts, stream[:, c]) - np.interp(t - half, ts, stream[:, c]) for c in (1, 2)]
    return np.stack(moved, axis=-1) / (2.0 * half)


def pushing(tip: Array, obj: Array, t: Array) -> Mask:
    """Whether the probe pushes at times ``t``: inside both streams, object and probe both moving.

    Parameters
    ----------
    tip : ndarray, shape (n, 3)
        Probe centre rows ``[t, x, y]`` (s, m, m).
    obj : ndarray, shape (k, 4)
        Object pose rows ``[t, x, y, theta]`` (s, m, m, rad).
    t : ndarray, shape (m,)
        Query times (s).
    """
    inside = (t >= max(tip[0, 0], obj[0, 0])) & (t <= min(tip[-1, 0], obj[-1, 0]))
    moving_obj = np.hypot(*velocity(obj, t).T) > PUSH_SPEED
    moving_tip = np.hypot(*velocity(tip, t).T) > PUSH_SPEED
    return np.asarray(inside & moving_obj & moving_tip)


def rests(tip: Array, t: Array) -> tuple[Mask, Mask]:
    """Times ``t`` at which the probe rests before it moves, and after it has stopped and settled.

    Parameters
    ----------
    tip : ndarray, shape (n, 3)
        Probe centre rows ``[t, x, y]``.
    t : ndarray, shape (m,)
        Query times (s), e.g. the force samples'.
    """
    xy = tip[:, 1:3]
    away_first = np.hypot(*(xy - xy[0]).T) > REST_TRAVEL
    away_last = np.hypot(*(xy - xy[-1]).T) > REST_TRAVEL
    if not away_first.any():  # the probe never moves: no push, no rest to tell apart
        return np.zeros(len(t), bool), np.zeros(len(t), bool)
    starts = tip[int(np.argmax(away_first)), 0]
    stops = tip[len(tip) - 1 - int(np.argmax(away_last[::-1])), 0]
    return np.asarray(t < starts), np.asarray(t > stops + SETTLE)


def tare(wrench: Array, tip: Array, obj: Array) -> tuple[Array, dict[str, float]]:
    """The force sensor's offset: the median force of one of the probe's rests (see the module).

    Medians, not means: some files carry single spikes of -30 N in an otherwise constant stream.

    Parameters
    ----------
    wrench : ndarray, shape (m, 3)
        Force rows ``[t, fx, fy]`` (s, N, N) as recorded.
    tip, obj : ndarray
        The probe's and the object's streams (see :func:`pushing`).

    Returns
    -------
    offset : ndarray, shape (2,)
        ``[fx, fy]`` (N) to subtract; zero when neither rest has :data:`TARE_SAMPLES` samples.
    check : dict
        ``tare_fx``, ``tare_fy`` (N), ``tare_samples``, ``tare_at_end`` (1 when the rest after the
        push was used, 0 before it, -1 neither).
    """
    t, force = wrench[:, 0], wrench[:, 1:3]
    candidates = [(end, mask) for end, mask in enumerate(rests(tip, t)) if mask.sum() >= TARE_SAMPLES]
    offset, used, samples = np.zeros(2), -1, 0
    if candidates:
        push = pushing(tip, obj, t)
        reference = np.median(force[push], axis=0) if push.any() else None

        def farness(candidate: tuple[int, Mask]) -> float:
            return 0.0 if reference is None else float(np.hypot(*(np.median(force[candidate[1]], axis=0) - reference)))

        used, mask = max(candidates, key=farness)  # ties: the first, the rest before the push
        offset, samples = np.median(force[mask], axis=0), int(mask.sum())
    check = {"tare_fx": float(offset[0]), "tare_fy": float(offset[1]), "tare_samples": float(samples)}
    check["tare_at_end"] = float(used)
    return offset, check


def force_convention(wrench: Array, tip: Array, obj: Array) -> tuple[Force, dict[str, float]]:
    """Tell from the data how a tared force stream is signed: on the object, on the probe, or neither.

    Parameters
    ----------
    wrench : ndarray, shape (m, 3)
        Tared force rows ``[t, fx, fy]`` (s, N, N).
    tip, obj : ndarray
        The probe's and the object's streams (see :func:`pushing`).

    Returns
    -------
    force : str
        ``applied`` (the share of pushing samples whose force points along the probe's motion is
        at least :data:`AGREE`), ``reaction`` (at most ``1 - AGREE``), or ``contradicts`` (in
        between, or too few pushing samples with a force above :data:`FORCE_FLOOR`: a flat or
        missing force).
    check : dict
        ``pushing_samples``, ``force_samples`` (those above the floor), ``agree_share``,
        ``median_cosine`` (force vs probe motion; nan without force samples).
    """
    t, force = wrench[:, 0], wrench[:, 1:3]
    push = pushing(tip, obj, t)
    v = velocity(tip, t)[push]
    f = force[push]
    magnitude = np.hypot(*f.T)
    strong = magnitude > FORCE_FLOOR
    dot = np.sum(f * v, axis=1)[strong]
    cosine = dot / (magnitude[strong] * np.hypot(*v[strong].T))
    share = float(np.mean(dot > 0.0)) if dot.size else float("nan")
    check = {
        "pushing_samples": float(push.sum()),
        "force_samples": float(strong.sum()),
        "agree_share": share,
        "median_cosine": float(np.median(cosine)) if cosine.size else float("nan"),
    }
    if strong.sum() < max(FORCE_SAMPLES, FORCE_SHARE * push.sum()):
        return "contradicts", check
    if share >= AGREE:
        return "applied", check
    return ("reaction" if share <= 1.0 - AGREE else "contradicts"), check


def running_median(values: Array, n: int = DEPTH_MEDIAN) -> Array:
    """Median of each value and its neighbours, ``n`` (odd) at a time; the ends repeat."""
    if len(values) < n:
        return values.copy()
    padded = np.pad(values, n // 2, mode="edge")
    return np.asarray(np.median(np.lib.stride_tricks.sliding_window_view(padded, n), axis=1))


def outline_depths(tip: Array, obj: Array, shape: Shape, radius: float) -> tuple[Array, Array, Array, Mask]:
    """How deep the probe reaches into the object's outline grown by its radius, at the object poses.

    Parameters
    ----------
    tip : ndarray, shape (n, 3)
        Probe centre rows ``[t, x, y]`` (s, m, m), table frame.
    obj : ndarray, shape (k, 4)
        Object pose rows ``[t, x, y, theta]``: ``X_TO``, the object frame O in the table frame.
    shape : Shape
        The object's outline in O.
    radius : float
        Probe radius (m).

    Returns
    -------
    t : ndarray, shape (j,)
        The object poses' times inside the probe's span (s).
    depth : ndarray, shape (j,)
        ``radius - distance`` (m), smoothed by :func:`running_median`; > 0: too close.
    distance : ndarray, shape (j,)
        Signed distance (m) of the probe centre from the outline (> 0 outside), unsmoothed.
    push : ndarray of bool, shape (j,)
        Whether the probe pushes then.
    """
    inside = (obj[:, 0] >= tip[0, 0]) & (obj[:, 0] <= tip[-1, 0])
    poses = obj[inside]
    t = poses[:, 0]
    p_T = np.stack([np.interp(t, tip[:, 0], tip[:, c]) for c in (1, 2)], axis=-1)
    p_O = to_frame(poses[:, 1:4], p_T)
    distance = np.asarray(shape.closest_boundary_point(p_O).distance, dtype=float)
    return t, running_median(radius - distance), distance, pushing(tip, obj, t)
