"""Run metrics computed from recorded streams (docs/summaries.md#keys-of-every-run).

:class:`Recorded` is what the metrics read: the run's streams as rows, filled online by the trial
loop (``RunStats.recorded``) and offline from the log (``pushcli analyze``); :func:`run_metrics`
gives each command's metrics from it.

The same functions make the summary a run writes when it ends and the numbers ``pushcli
analyze`` recomputes from its log, so the two can never disagree.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from pushcli.analysis.recorded import Recorded
from pushcli.model.se2 import to_frame, wrap_angle

Array = np.ndarray


@dataclass(frozen=True)
class SimulateMetrics:
    """What the truth did in a ``simulate`` run (docs/summaries.md#simulate)."""

    object_travel_m: float  # straight distance from the first true position to the last
    object_rotation_rad: float  # last true orientation minus the first (not wrapped)
    max_finger_force_n: float  # largest measured fingertip force magnitude

    def as_dict(self) -> dict[str, Any]:
        """The summary's ``metrics`` object."""
        return asdict(self)


@dataclass(frozen=True)
class PredictMetrics:
    """A prediction against the truth, and the raw camera's, of a ``predict`` or ``replay`` run
    (docs/summaries.md#predict): m and rad, None where a stream is empty."""

    position_rmse_m: float | None = None
    angle_rmse_rad: float | None = None
    position_max_m: float | None = None
    angle_max_rad: float | None = None
    final_position_error_m: float | None = None
    final_angle_error_rad: float | None = None
    camera_position_rmse_m: float | None = None
    camera_angle_rmse_rad: float | None = None

    def as_dict(self) -> dict[str, Any]:
        """The summary's ``metrics`` object."""
        return asdict(self)


@dataclass(frozen=True)
class PushMetrics:
    """The outcome of a ``push`` run, from the truth (docs/summaries.md#push); None where it could not be had."""

    final_position_error_m: float | None = None
    final_angle_error_rad: float | None = None
    time_to_goal_s: float | None = None
    path_length_m: float | None = None
    max_slip_m: float | None = None
    contact_losses: int | None = None

    def as_dict(self) -> dict[str, Any]:
        """The summary's ``metrics`` object."""
        return asdict(self)


#: Any command's metrics.
Metrics = SimulateMetrics | PredictMetrics | PushMetrics


def run_metrics(
    command: str,
    recorded: Recorded,
    goal: ArrayLike | None = None,
    boundary_gap: Callable[[np.ndarray], ArrayLike] | None = None,
) -> Metrics:
    """The metrics of a ``simulate``, ``predict`` (or ``replay``) or ``push`` run (a push needs its
    goal and the footprint's :func:`push_metrics` gap)."""
    if command == "simulate":
        return simulate_metrics(recorded.truth[:, 1:], recorded.force[:, 1:])
    if command in ("predict", "replay"):
        return predict_metrics(recorded.truth, recorded.prediction, recorded.camera)
    if command == "push":
        assert goal is not None and boundary_gap is not None
        return push_metrics(recorded.truth, recorded.finger, recorded.phases, goal, boundary_gap)
    raise ValueError(f"no metrics for a '{command}' run")


def simulate_metrics(truth_object: ArrayLike, fingertip_force: ArrayLike) -> SimulateMetrics:
    """The metrics of ``pushcli simulate``.

    Parameters
    ----------
    truth_object : array_like, shape (n, 3)
        The object's true pose samples in time order (``/truth/object``).
    fingertip_force : array_like, shape (m, 2)
        The measured fingertip force samples (``/sensors/fingertip``), N.

    Returns
    -------
    SimulateMetrics
        ``object_travel_m`` (straight distance from the first to the last pose),
        ``object_rotation_rad`` (last minus first orientation) and ``max_finger_force_n`` (the
        largest measured force magnitude).
    """
    poses = np.asarray(truth_object, dtype=float).reshape(-1, 3)
    forces = np.asarray(fingertip_force, dtype=float).reshape(-1, 2)
    if len(poses) == 0:
        travel = rotation = 0.0
    else:
        first, last = poses[0], poses[-1]
        travel = math.hypot(float(last[0] - first[0]), float(last[1] - first[1]))
        rotation = float(last[2] - first[2])
    peak = float(np.max(np.hypot(forces[:, 0], forces[:, 1]))) if len(forces) else 0.0
    return SimulateMetrics(travel, rotation, peak)


def _truth_at(truth: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The true pose at times ``t`` (linear between truth samples, angle unwrapped)."""
    theta = np.unwrap(truth[:, 3])
    return np.stack(
        [np.interp(t, truth[:, 0], truth[:, i]) for i in (1, 2)] + [np.interp(t, truth[:, 0], theta)], axis=-1
    )


def _errors(truth: np.ndarray, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position (m) and wrapped angle (rad) errors of timed poses (t, x, y, theta) against truth."""
    true = _truth_at(truth, poses[:, 0])
    position = np.hypot(poses[:, 1] - true[:, 0], poses[:, 2] - true[:, 1])
    angle = np.abs(wrap_angle(poses[:, 3] - true[:, 2]))
    return position, angle


def predict_metrics(truth_object: ArrayLike, prediction: ArrayLike, camera: ArrayLike) -> PredictMetrics:
    """The metrics of ``pushcli predict`` and ``replay`` (docs/summaries.md#predict).

    Parameters
    ----------
    truth_object : array_like, shape (n, 4)
        ``/truth/object`` as (t s, x, y, theta), time order.
    prediction : array_like, shape (p, 4)
        ``/predict/object`` as (t s, x, y, theta).
    camera : array_like, shape (c, 4)
        ``/sensors/camera`` as (capture time s, x, y, theta).

    Returns
    -------
    PredictMetrics
        RMSE, largest and final position (m) and angle (rad) error of the prediction against the
        truth at its own times, and the RMSE of the raw camera poses against the truth at their
        capture times (None where a stream is empty).
    """
    truth = np.asarray(truth_object, dtype=float).reshape(-1, 4)
    pred = np.asarray(prediction, dtype=float).reshape(-1, 4)
    cam = np.asarray(camera, dtype=float).reshape(-1, 4)
    out: dict[str, float] = {}
    if len(truth) and len(pred):
        position, angle = _errors(truth, pred)
        out.update(
            position_rmse_m=float(np.sqrt(np.mean(position**2))),
            angle_rmse_rad=float(np.sqrt(np.mean(angle**2))),
            position_max_m=float(position.max()),
            angle_max_rad=float(angle.max()),
            final_position_error_m=float(position[-1]),
            final_angle_error_rad=float(angle[-1]),
        )
    if len(truth) and len(cam):
        position, angle = _errors(truth, cam)
        out.update(
            camera_position_rmse_m=float(np.sqrt(np.mean(position**2))),
            camera_angle_rmse_rad=float(np.sqrt(np.mean(angle**2))),
        )
    return PredictMetrics(**out)


#: The finger touches the object when its centre is this close to the footprint less its radius (m).
CONTACT_GAP = 1e-3


def _finger_in_object(truth: np.ndarray, finger: np.ndarray) -> np.ndarray:
    """Finger centres (t, x, y rows, table frame) in the object frame of the truth rows at the same index."""
    return to_frame(truth[:, 1:4], finger[:, 1:3])


def closest_gap(
    truth_object: ArrayLike, finger: ArrayLike, boundary_gap: Callable[[np.ndarray], ArrayLike]
) -> float | None:
    """How close the finger came to touching the object over a run (m; <= ``CONTACT_GAP``: it touched).

    Parameters
    ----------
    truth_object : array_like, shape (n, 4)
        ``/truth/object`` as (t s, x, y, theta), time order.
    finger : array_like, shape (k, 3)
        The finger centre as (t s, x, y), table frame: ``/truth/finger``, or the fingertip sensor's
        measured position where there is no truth (imported real data).
    boundary_gap : callable
        ``gap(points_O) -> m``, as for :func:`push_metrics`.

    Returns
    -------
    float or None
        The smallest gap between the finger and the object's outline, the object's pose taken at
        each finger sample's time; None when either stream is empty.
    """
    poses = np.asarray(truth_object, dtype=float).reshape(-1, 4)
    tips = np.asarray(finger, dtype=float).reshape(-1, 3)
    if not len(poses) or not len(tips):
        return None
    at = np.column_stack([tips[:, 0], _truth_at(poses, tips[:, 0])])
    return float(np.min(np.asarray(boundary_gap(_finger_in_object(at, tips)))))


def push_metrics(
    truth_object: ArrayLike,
    truth_finger: ArrayLike,
    phases: list[tuple[float, str]],
    goal: ArrayLike,
    boundary_gap: Callable[[np.ndarray], ArrayLike],
) -> PushMetrics:
    """The metrics of ``pushcli push`` (docs/summaries.md#push).

    Parameters
    ----------
    truth_object : array_like, shape (n, 4)
        ``/truth/object`` as (t s, x, y, theta), time order.
    truth_finger : array_like, shape (n, 3)
        ``/truth/finger`` as (t s, x, y), at the same times.
    phases : list of (t s, phase)
        The pushing program's phase at each ``/control/command``.
    goal : array_like, shape (3,)
        The goal pose, table frame.
    boundary_gap : callable
        ``gap(points_O) -> m``: the finger centre's distance outside the footprint less the finger's
        radius, for points in the object frame (contact: gap <= 1 mm).

    Returns
    -------
    PushMetrics
        ``final_position_error_m`` and ``final_angle_error_rad`` (the last true pose against the
        goal), ``time_to_goal_s`` (when the program believed the object at the goal and stopped;
        None if it never did), ``path_length_m`` (the true centre's path), ``max_slip_m`` (the
        farthest the finger moved over the object's surface during one contact) and
        ``contact_losses`` (contacts that ended while the program was pushing).
    """
    truth = np.asarray(truth_object, dtype=float).reshape(-1, 4)
    finger = np.asarray(truth_finger, dtype=float).reshape(-1, 3)
    g = np.asarray(goal, dtype=float)
    done = [t for t, phase in phases if phase == "done"]
    time_to_goal = float(done[0]) if done else None
    if not len(truth):
        return PushMetrics(time_to_goal_s=time_to_goal)
    last = truth[-1]
    position = math.hypot(float(last[1] - g[0]), float(last[2] - g[1]))
    angle = abs(float(wrap_angle(last[3] - g[2])))
    path = float(np.sum(np.hypot(np.diff(truth[:, 1]), np.diff(truth[:, 2]))))
    n = min(len(truth), len(finger))
    if n == 0:
        return PushMetrics(position, angle, time_to_goal, path, 0.0, 0)
    finger_O = _finger_in_object(truth[:n], finger[:n])
    touching = np.asarray(boundary_gap(finger_O)) <= CONTACT_GAP
    times = np.array([t for t, _ in phases])
    names = [p for _, p in phases]
    slip, losses, began = 0.0, 0, None
    for i in range(n):
        if touching[i] and began is None:
            began = i
        elif not touching[i] and began is not None:
            at = int(np.searchsorted(times, truth[i, 0], side="right")) - 1
            if at >= 0 and names[at] == "push":
                losses += 1
            began = None
        if began is not None:
            slip = max(slip, float(np.hypot(*(finger_O[i] - finger_O[began]))))
    return PushMetrics(position, angle, time_to_goal, path, slip, losses)
