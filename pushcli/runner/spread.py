"""A predicted spread of final poses, for each command that draws one (docs/spread.md).

``replay --spread`` draws it for a log's recorded fingertip stream, ``predict --spread`` for the
simulated run's own stream (both through :func:`trial_spread`), and ``model --spread`` for a
straight push at a constant velocity (:func:`straight_push`, :func:`straight_final`). All three go
through :func:`pushcli.robot.spread.sample_finals`, the batched model step of the fit, and give the
same :class:`~pushcli.analysis.spread.FinalSpread`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pushcli.analysis.spread import COORDS, FinalSpread
from pushcli.config import load_estimates
from pushcli.config.types import BeliefSpec, ObjectSpec, TrialSpec
from pushcli.data.mcube import PROBE_RADIUS
from pushcli.errors import InputError
from pushcli.model.contact import ContactState
from pushcli.model.params import ObjectModel, Variation
from pushcli.model.query import PushAnswer
from pushcli.model.se2 import wrap_angle
from pushcli.robot.fit import Batch, Parameters, RecordedPush
from pushcli.robot.predict.paper import Contact
from pushcli.robot.spread import sample_finals

Array = NDArray[np.float64]

#: The sample rate (Hz) of the fingertip stream :func:`straight_push` makes: the MIT push
#: dataset's (its streams run at about 250 Hz), the pushes a fit's variation comes from.
TIP_RATE = 250.0


def variation_of(belief: BeliefSpec, draws: int, how: str) -> Variation:
    """The variation ``belief`` holds (a fit's ``estimates.variation``) to draw ``draws`` from.

    Raises
    ------
    InputError
        For fewer than 1 draw, or a belief without a variation (``how``: how to give one).
    """
    if draws < 1:
        raise InputError(f"--spread must be at least 1 draw, got {draws}")
    estimates = belief.estimates if belief.kind == "file" else None
    if estimates is None or estimates.variation is None:
        raise InputError(f"--spread {draws}: the belief holds no variation to draw from; {how}")
    return estimates.variation


def base_parameters(model: ObjectModel, radius: float) -> Parameters:
    """The believed model's values as the fit's parameters (the point prediction's), the finger
    friction the static one (a fit writes one coefficient into both)."""
    return Parameters(model.m_max_scale, model.finger.static, model.cof[0], model.cof[1], radius)


def spread_of(
    model: ObjectModel,
    radius: float,
    variation: Variation,
    tips: Array,
    start: ArrayLike,
    end: float,
    draws: int,
    rng: np.random.Generator,
    contact: Contact = "geometry",
    recorded: ArrayLike | None = None,
) -> FinalSpread:
    """``draws`` final poses at ``end`` (s) of the push of fingertip stream ``tips`` (n, 5: t s,
    x, y m, fx, fy N; table frame), open loop from ``start`` (t s, x, y, theta), under ``model``
    with its finger friction and the model's own error drawn from ``variation``; scored against
    ``recorded`` (x, y, theta; its angle unwrapped about the point prediction's) where given."""
    t0, x0, y0, theta0 = (float(v) for v in np.asarray(start, dtype=float))
    # Only the start pose is the robot's (open loop); the second row only closes the record.
    push = RecordedPush("spread", tips, np.array([[t0, x0, y0, theta0], [max(end, t0), x0, y0, theta0]]))
    base = base_parameters(model, radius)
    f_k = model.f_max(kinetic=True)
    point, finals = sample_finals(push, model.shape, f_k, base, variation, draws, rng, end, contact)
    pose = None
    if recorded is not None:
        x, y, theta = (float(v) for v in np.asarray(recorded, dtype=float))
        pose = (x, y, point[2] + wrap_angle(theta - point[2]))
    return FinalSpread.of(point, finals, pose)


def trial_spread(
    trial: TrialSpec,
    tips: Array,
    start: ArrayLike,
    truth: Array,
    draws: int,
    rng: np.random.Generator,
    how: str,
) -> FinalSpread:
    """A trial's push drawn as :func:`spread_of` draws it, under the trial's belief and its
    predictor's contact test: ``tips`` (n, 5) its fingertip stream, ``start`` its first camera
    pose (t, x, y, theta), ``truth`` (k, 4) its true poses (t, x, y, theta), the last of which,
    where there is one, the spread is taken at and scored against (else the last fingertip
    sample's time).

    Raises
    ------
    InputError
        For fewer than 1 draw or a belief without a variation (``how``: how to give one).
    """
    variation = variation_of(trial.belief, draws, how)
    model = trial.belief.model(trial.object)
    radius = trial.belief.finger_radius(trial.robot.finger.radius)
    end = float(truth[-1, 0]) if len(truth) else float(tips[-1, 0])
    contact: Contact = "force" if trial.predictor.contact == "force" else "geometry"
    last = truth[-1, 1:4] if len(truth) else None
    return spread_of(model, radius, variation, tips, start, end, draws, rng, contact, last)


def straight_push(
    pose: Sequence[float],
    contact: Sequence[float],
    normal: Sequence[float],
    velocity: Sequence[float],
    travel: float,
    radius: float,
    rate: float = TIP_RATE,
) -> Array:
    """A fingertip stream (n, 5: t s, x, y m, fx, fy N; table frame) of a straight push: the finger
    centre ``radius`` outside the boundary point ``contact`` along its outward ``normal`` (object
    frame, the object at ``pose`` in the table frame) at t = 0, moving at ``velocity`` (object frame,
    m/s) over ``travel`` m, sampled at ``rate`` Hz (the last sample where the travel ends). The
    force columns are zero: the push is predicted with the geometric contact test.

    Raises
    ------
    InputError
        For a travel that is not > 0 m, or a finger that does not move.
    """
    if not (travel > 0 and math.isfinite(travel)):
        raise InputError(f"--travel must be > 0 m, got {travel:g}")
    speed = math.hypot(velocity[0], velocity[1])
    if not speed > 0:
        raise InputError("--push 0 0: the finger does not move, so there is no push to predict")
    x, y, theta = pose
    c, s = math.cos(theta), math.sin(theta)
    px, py = contact[0] + radius * normal[0], contact[1] + radius * normal[1]
    start = (x + c * px - s * py, y + s * px + c * py)
    v = (c * velocity[0] - s * velocity[1], s * velocity[0] + c * velocity[1])
    duration = travel / speed
    n = max(2, math.ceil(duration * rate - 1e-9))
    t = np.linspace(0.0, duration, n + 1)
    tips = np.zeros((n + 1, 5))
    tips[:, 0] = t
    tips[:, 1] = start[0] + v[0] * t
    tips[:, 2] = start[1] + v[1] * t
    return tips


def point_final(model: ObjectModel, radius: float, tips: Array, start: Sequence[float]) -> tuple[float, float, float]:
    """The point prediction's final pose (x, y, theta; table frame, theta unwrapped along the push)
    of the fingertip stream ``tips`` at its last sample, open loop from ``start`` (x, y, theta) at
    its first, under ``model`` (geometric contact test): :func:`spread_of`'s ``point``."""
    first = [float(tips[0, 0]), *start]
    push = RecordedPush("point", tips, np.array([first, [float(tips[-1, 0]), *start]]))
    out = Batch([push]).predict(model.shape, [base_parameters(model, radius)], model.f_max(kinetic=True))[:, 0, 0]
    return float(out[-1, 0]), float(out[-1, 1]), float(np.unwrap(out[:, 2])[-1])


@dataclass(frozen=True)
class StraightFinal:
    """``model --travel`` / ``--spread``: where a straight push of the finger leaves the object
    (docs/summaries.md#model): its fingertip travel (m), duration (s) and sample rate (Hz), the
    point prediction's final pose (x, y, theta; table frame) and, with ``--spread``, the drawn
    final poses (no recorded pose: ``recorded`` and ``covered`` are None)."""

    travel: float
    duration: float
    rate: float
    point: tuple[float, float, float]
    spread: FinalSpread | None

    def to_json(self) -> dict[str, Any]:
        """``{travel_m, duration_s, tip_rate_hz, point: {x, y, theta}}``."""
        point = dict(zip(COORDS, self.point, strict=True))
        return {"travel_m": self.travel, "duration_s": self.duration, "tip_rate_hz": self.rate, "point": point}


def belief_file(obj: ObjectSpec, path: Path) -> BeliefSpec:
    """The belief an estimates file at ``path`` gives about ``obj`` (``model --belief``), as a
    trial's ``belief:`` naming it would.

    Raises
    ------
    ConfigError
        For a file that is not a valid estimates file.
    InputError
        For estimates about another object.
    """
    estimates = load_estimates(path)
    if estimates.object != obj.name:
        raise InputError(f"--belief {path}: the estimates are for '{estimates.object}', but the object is '{obj.name}'")
    return BeliefSpec(kind="file", path=path, estimates=estimates)


def straight_final(
    obj: ObjectSpec,
    belief: BeliefSpec,
    answer: PushAnswer,
    travel: float | None,
    draws: int | None,
    rng: np.random.Generator,
) -> StraightFinal:
    """The final pose of the straight push ``answer`` asks about (its contact, finger velocity and
    pose), over ``travel`` m of fingertip travel (None: the belief's variation's, the fitted pushes'
    mean), under ``belief``'s model of ``obj``: the point prediction, and ``draws`` poses drawn from
    the belief's variation (:func:`straight_push`, :func:`spread_of`). The finger's radius is the
    belief's fitted one, else the MIT probe's (the fit's default).

    Raises
    ------
    InputError
        For a finger that does not move into the face, fewer than 1 draw, a belief without a
        variation, no travel to push over, or a travel that is not > 0 m.
    """
    if answer.state == ContactState.SEPARATE:
        raise InputError("--push: the finger does not move into the face at the contact, so nothing is pushed")
    variation = None
    if draws is not None:
        variation = variation_of(belief, draws, "give --belief a file that pushcli fit -o wrote from at least 2 pushes")
    if travel is None:
        if variation is None or not variation.travel > 0:
            raise InputError("--travel: the belief's variation holds no travel to push over; give --travel D (m)")
        travel = variation.travel
    model = belief.model(obj)
    radius = belief.finger_radius(PROBE_RADIUS)
    tips = straight_push(answer.pose, answer.contact, answer.normal, answer.v_finger, travel, radius)
    point = point_final(model, radius, tips, answer.pose)
    spread = None
    if variation is not None and draws is not None:
        end = float(tips[-1, 0])
        spread = spread_of(model, radius, variation, tips, (0.0, *answer.pose), end, draws, rng)
    return StraightFinal(travel, float(tips[-1, 0]), TIP_RATE, point, spread)
