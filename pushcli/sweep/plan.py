"""Plan a sweep: expand its ``vary`` keys into the list of trials it runs (docs/config.md#sweeps).

The plan depends on the sweep config and its seed only, never on how or where the trials run:

- grid keys combine as a product (the first key slowest); ``trials`` samples run at every grid
  point, the same samples at each (a paired comparison of the grid values). Trial ``id`` is
  ``point * trials + sample``.
- each sample draws its ``choice``, ``uniform`` and ``relative`` values, key after key in the
  file's order, from one ``numpy.random.Generator`` seeded by the sweep seed; ``cycle`` gives
  sample i the value i mod n without a draw. Drawn numbers are kept to 9 significant digits, so
  the results table's text is the trial's value exactly.
- with ``resample``, a sample is drawn again until the trial it makes at every grid point passes
  the config checks (among them: the arm can push the object to a goal from any side) and the
  ``reachable`` poses; after ``attempts`` draws the sweep is refused (exit 2).
- a trial's seed is its ``seed`` value when the sweep varies ``seed``, otherwise drawn from a
  ``numpy.random.SeedSequence`` of the sweep seed and the sample's index, so that every grid
  point of a sample meets the same sensor noise; its name is the base trial's with the id appended.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pushcli.config import load_trial, make_override
from pushcli.config.overrides import Override
from pushcli.config.types import RelativeSpec, SweepSpec, TrialSpec, VarySpec
from pushcli.errors import ConfigError, ConfigIssue
from pushcli.model.arm import faces_reachable

#: Significant digits drawn numbers are kept to.
DIGITS = 9


@dataclass(frozen=True)
class PlannedTrial:
    """One trial of a sweep, as planned."""

    id: int
    values: dict[str, Any]  # varied key -> the value it has in this trial, in the sweep file's order
    derived: dict[str, float]  # a relative pose's drawn parts: "goal.distance" (m), "goal.heading", "goal.turn"
    seed: int
    trial: TrialSpec | None  # None when the config checks refuse the trial (``error`` says why)
    error: str | None = None


@dataclass(frozen=True)
class Plan:
    """The trials of a sweep, in id order."""

    spec: SweepSpec
    base: TrialSpec
    points: tuple[dict[str, Any], ...]  # grid points
    trials: tuple[PlannedTrial, ...]

    def fingerprint(self) -> str:
        """A hash of everything that decides what the trials run (configs, seeds, names)."""
        digest = hashlib.sha256()
        for p in self.trials:
            content = p.trial.resolved_yaml if p.trial is not None else p.error
            digest.update(json.dumps([p.id, p.seed, content]).encode())
        return digest.hexdigest()


def trial_seed(sweep_seed: int, sample: int) -> int:
    """The seed of a sweep's trials of one sample: from a ``SeedSequence`` of the sweep seed and the
    sample's index (the same at every grid point: the grid values meet the same sensor noise)."""
    return int(np.random.SeedSequence(sweep_seed, spawn_key=(sample,)).generate_state(1)[0])


def grid_points(spec: SweepSpec) -> list[dict[str, Any]]:
    """The product of the grid keys' values (the first key slowest); one empty point without grids."""
    grids = [v for v in spec.vary if v.kind == "grid"]
    keys = [v.key for v in grids]
    return [dict(zip(keys, point, strict=True)) for point in itertools.product(*(v.values for v in grids))]


def _kept(value: float) -> float:
    return float(f"{value:.{DIGITS}g}")


def _uniform(v: VarySpec, rng: np.random.Generator) -> Any:
    if isinstance(v.low, list):
        return [_kept(x) for x in rng.uniform(np.asarray(v.low, dtype=float), np.asarray(v.high, dtype=float))]
    return _kept(float(rng.uniform(v.low, v.high)))


def _offsets(r: RelativeSpec, rng: np.random.Generator) -> tuple[float, float, float]:
    """Distance, heading and turn of a relative pose, drawn in that order where given as spans."""
    parts = []
    for (lo, hi), drawn in zip((r.distance, r.heading, r.turn), r.drawn, strict=True):
        parts.append(_kept(float(rng.uniform(lo, hi))) if drawn else lo)
    return parts[0], parts[1], parts[2]


def draw_sample(vary: tuple[VarySpec, ...], index: int, rng: np.random.Generator) -> dict[str, Any]:
    """One sample's values for the keys that are not grids (relative poses as their offsets)."""
    sample: dict[str, Any] = {}
    for v in vary:
        if v.kind == "cycle":
            sample[v.key] = v.values[index % len(v.values)]
        elif v.kind == "choice":
            sample[v.key] = v.values[int(rng.integers(len(v.values)))]
        elif v.kind == "uniform":
            sample[v.key] = _uniform(v, rng)
        elif v.kind == "relative":
            assert v.relative is not None
            sample[v.key] = _offsets(v.relative, rng)
    return sample


def trial_values(
    vary: tuple[VarySpec, ...], point: dict[str, Any], sample: dict[str, Any]
) -> tuple[dict[str, Any], dict[str, float]]:
    """A trial's varied values (grid point and sample, relative poses placed) and the drawn parts."""
    values: dict[str, Any] = {}
    derived: dict[str, float] = {}
    for v in vary:
        if v.kind == "grid":
            values[v.key] = point[v.key]
        elif v.kind != "relative":
            values[v.key] = sample[v.key]
        else:
            r = v.relative
            assert r is not None
            anchor = values.get(r.to, r.origin)
            assert anchor is not None  # the loader checked that there is a pose to be relative to
            distance, heading, turn = sample[v.key]
            values[v.key] = [_kept(x) for x in RelativeSpec.pose(tuple(anchor), distance, heading, turn)]
            for name, value, drawn in zip(("distance", "heading", "turn"), sample[v.key], r.drawn, strict=True):
                if drawn:
                    derived[f"{v.key}.{name}"] = value
    return values, derived


def _refusal(spec: SweepSpec, trial: TrialSpec) -> str | None:
    """What the ``reachable`` poses say against a trial that loaded (the config checks passed)."""
    for key in spec.resample.reachable if spec.resample is not None else ():
        pose = trial.start if key == "start" else trial.goal
        if pose is None:
            return f"{key}: the trial has no {key} pose"
        arm, radius = trial.robot.arm.geometry, trial.robot.finger.radius
        if not faces_reachable(arm, trial.object.shape, np.asarray(pose), radius):
            return f"{key}: the arm cannot reach every face of the object at ({pose[0]:.3f}, {pose[1]:.3f}) m"
    return None


def make_trial(
    spec: SweepSpec,
    base: TrialSpec,
    ids: tuple[int, int, int],
    values: dict[str, Any],
    derived: dict[str, float],
    extra: Sequence[Override] = (),
) -> PlannedTrial:
    """Load one trial of the sweep (the base with its values, name and seed), or say why it is refused.

    ``ids``: the trial's id, its sample's index, and the digits of the id in the trial's name;
    ``extra``: overrides applied after the sweep's own (a Gymnasium environment's physics rate).
    """
    trial_id, sample, width = ids
    by_key = {v.key: v for v in spec.vary}
    overrides = [
        make_override(
            key, copy.deepcopy(value), f"{by_key[key].where} (vary {key} = {value!r})", by_key[key].base_dir or Path()
        )
        for key, value in values.items()
    ]
    prefix = values["name"] if isinstance(values.get("name"), str) else base.name
    where = str(spec.source) if spec.source is not None else "sweep"
    overrides.append(make_override("name", f"{prefix}-{trial_id:0{width}d}", f"{where} (trial name)", Path.cwd()))
    seed = values["seed"] if "seed" in values else trial_seed(spec.seed, sample)
    if "seed" not in values:
        overrides.append(make_override("seed", seed, f"{where} (trial seed)", Path.cwd()))
    overrides += extra
    try:
        trial = load_trial(spec.base, overrides)
    except ConfigError as exc:
        return PlannedTrial(trial_id, values, derived, seed, None, "; ".join(str(i) for i in exc.issues))
    refused = _refusal(spec, trial)
    if refused is not None:
        return PlannedTrial(trial_id, values, derived, seed, None, refused)
    return PlannedTrial(trial_id, values, derived, seed, trial)


def plan_sweep(spec: SweepSpec) -> Plan:
    """Expand a checked sweep into its trials (see the module's description).

    Raises
    ------
    ConfigError
        When ``resample`` finds no acceptable draw for a sample in its ``attempts``.
    """
    base = load_trial(spec.base)
    points = grid_points(spec)
    rng = np.random.default_rng(spec.seed)
    width = max(4, len(str(len(points) * spec.trials - 1)))
    attempts = spec.resample.attempts if spec.resample is not None else 1
    planned: list[PlannedTrial] = []
    for index in range(spec.trials):
        refused: str | None = None
        for _ in range(attempts):
            sample = draw_sample(spec.vary, index, rng)
            made = []
            for g, point in enumerate(points):
                values, derived = trial_values(spec.vary, point, sample)
                made.append(make_trial(spec, base, (g * spec.trials + index, index, width), values, derived))
                refused = made[-1].error
                if refused is not None and spec.resample is not None:
                    break
            if refused is None or spec.resample is None:
                break
        else:
            assert spec.resample is not None
            message = f"sample {index}: none of {attempts} draws made trials that pass the checks; the last: {refused}"
            raise ConfigError([ConfigIssue(spec.resample.where, "resample", message)])
        planned += made
    return Plan(spec, base, tuple(points), tuple(sorted(planned, key=lambda p: p.id)))


def draw_trial(spec: SweepSpec, index: int, rng: np.random.Generator, extra: Sequence[Override] = ()) -> TrialSpec:
    """One trial drawn from a sweep's ``vary`` (a grid's value drawn among its points too), redrawn as
    its ``resample`` says: a Gymnasium environment's domain randomisation (docs/gym.md). ``index`` is
    the draw's number (a ``cycle`` takes value ``index`` mod n); ``extra`` as for :func:`make_trial`.

    Raises
    ------
    ConfigError
        When no draw makes a trial that passes the checks in ``resample``'s attempts (one without it).
    """
    base = load_trial(spec.base)
    points = grid_points(spec)
    attempts = spec.resample.attempts if spec.resample is not None else 1
    refused = ""
    for _ in range(attempts):
        sample = draw_sample(spec.vary, index, rng)
        point = points[int(rng.integers(len(points)))]
        values, derived = trial_values(spec.vary, point, sample)
        planned = make_trial(spec, base, (index, index, 4), values, derived, extra)
        if planned.trial is not None:
            return planned.trial
        refused = planned.error or ""
    where = spec.resample.where if spec.resample is not None else str(spec.source or "sweep")
    message = f"none of {attempts} draws made a trial that passes the checks; the last: {refused}"
    raise ConfigError([ConfigIssue(where, "resample" if spec.resample is not None else "vary", message)])
