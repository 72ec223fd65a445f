"""``pushcli fit``: the model's parameters from recorded pushes, written as a belief YAML.

Pushes come from pushcli logs (a simulated or imported run: its fingertip stream and its object
poses, the truth where the log has it, else the camera) or straight from files of the MIT push
dataset (read as ``pushcli import mcube`` reads them). The fit itself is
:func:`pushcli.robot.fit.fit`; this module reads, reports and writes.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pushcli import topics
from pushcli.analysis.spread import VariationSummary
from pushcli.config import load_object
from pushcli.config.estimates import estimates_text
from pushcli.config.types import ObjectSpec
from pushcli.data import PROBE_RADIUS, OutlineFit, outline_fit
from pushcli.errors import InputError, LogWriteError
from pushcli.log.reader import read_log
from pushcli.model.params import Estimate
from pushcli.model.se2 import wrap_angle
from pushcli.model.shapes import Shape
from pushcli.robot.fit import Batch, Fit, Parameters, RecordedPush, fit, require_scipy
from pushcli.robot.predict.paper import Contact
from pushcli.robot.spread import estimate_variation
from pushcli.runner.offline import trial_of
from pushcli.streams import NS
from pushcli.summaries import ErrorQuantiles, FinalErrors, FitSummary, Head

LOG_SUFFIXES = (".mcap", ".mcap.part")


def _is_log(path: Path) -> bool:
    return path.name.endswith(LOG_SUFFIXES)


def push_from_log(path: Path) -> RecordedPush:
    """A recorded push from a pushcli log: its fingertip stream and its object poses (the truth
    where the log has it, else the camera's)."""
    data = read_log(path)
    tips = data.messages.get(topics.FINGERTIP, [])
    poses = data.messages.get(topics.TRUTH_OBJECT) or data.messages.get(topics.CAMERA, [])
    if len(tips) < 2 or len(poses) < 2:
        raise InputError(f"{path}: a push to fit needs a fingertip stream and object poses; this log has neither")
    tip = np.array([[m["t"] / NS, m["x"], m["y"], m["fx"], m["fy"]] for m in tips])
    pose = np.array([[m["t"] / NS, m["x"], m["y"], m["theta"]] for m in poses])
    # The recorded finger's radius, from the run's config (its world, not its beliefs).
    trial = trial_of(path, data)
    return RecordedPush(str(path), tip, pose, trial.robot.finger.radius)


def push_from_dataset(source: Any, obj: ObjectSpec | None = None, object_file: Path | None = None) -> RecordedPush:
    """A recorded push from a file of the MIT push dataset, laid out as ``import mcube`` writes it:
    fingertip samples at the force samples (the probe's position interpolated there), times from
    the earliest sample of the three streams, samples that cannot be physical dropped
    (docs/import-checks.md). With ``obj``, a file whose name names another shape is refused
    (:func:`pushcli.data.check_shape`) and the poses the probe is deep inside are dropped
    (:func:`pushcli.data.drop_inside`)."""
    from pushcli.data.mcube import check_shape, drop_inside, fingertip_samples, read_push

    if obj is not None:
        check_shape(source, obj.name, object_file or obj.name)
    push = read_push(source)  # with the glitch checks, as import mcube reads it
    if obj is not None:
        push = drop_inside(push, obj.shape, PROBE_RADIUS)
    tips = fingertip_samples(push)
    tips[:, 0] -= push.start
    poses = push.obj.copy()
    poses[:, 0] -= push.start
    return RecordedPush(str(push.source), tips, poses)


def read_pushes(
    paths: Sequence[Path], obj: ObjectSpec | None = None, object_file: Path | None = None
) -> list[RecordedPush]:
    """Every push under ``paths``: pushcli logs (files, or folders holding them) and MIT push
    dataset files, folders or archives (with ``obj``, each of its shape: :func:`push_from_dataset`).

    Raises
    ------
    InputError
        For a path that holds no push, a file that is not one, or a dataset file of another shape.
    """
    pushes: list[RecordedPush] = []
    for path in paths:
        if not path.exists():
            raise InputError(f"{path}: no such file or folder")
        logs = sorted(p for p in path.rglob("*") if _is_log(p)) if path.is_dir() else []
        if _is_log(path):
            pushes.append(push_from_log(path))
        elif logs:
            pushes += [push_from_log(p) for p in logs]
        else:
            from pushcli.data.mcube import find_pushes

            pushes += [push_from_dataset(source, obj, object_file) for source in find_pushes([path])]
    if not pushes:
        raise InputError(f"no pushes found in {', '.join(map(str, paths))}")
    return pushes


def check_outlines(pushes: Sequence[RecordedPush], shape: Shape, probe_radius: float | None) -> list[OutlineFit]:
    """Each push must fit ``shape`` as ``import mcube`` checks (:func:`pushcli.data.outline_fit`),
    with ``probe_radius``, else the radius its recording says (a log's finger), else the dataset's
    probe (``pushcli.data.PROBE_RADIUS``).

    Raises
    ------
    InputError
        Naming the push whose outline does not fit, and by how much.
    """
    return [outline_fit(p.name, 0.0, p.tips, p.poses, shape, probe_radius or p.radius or PROBE_RADIUS) for p in pushes]


def measure_radius(fits: Sequence[OutlineFit]) -> tuple[float, float, int]:
    """The probe's radius from the data: the mean over pushes of the median distance of its centre
    from the outline while the object moves; its standard error (one push: the spread of its own
    distances, which are not independent samples), and how many pushes gave one."""
    found = [f for f in fits if math.isfinite(f.median_distance)]
    if not found:
        raise InputError("no push moved the object: cannot measure the probe radius (give --probe-radius)")
    medians = np.array([f.median_distance for f in found])
    several = len(medians) > 1
    std = float(medians.std(ddof=1) / math.sqrt(len(medians))) if several else found[0].distance_std
    return float(medians.mean()), std, len(medians)


def final_errors(
    pushes: Sequence[RecordedPush], obj: ObjectSpec, parameters: Parameters, contact: Contact = "geometry"
) -> np.ndarray:
    """Open-loop final errors (k, 2) of ``pushes`` under ``parameters``: position (m), angle (rad)."""
    batch = Batch(pushes)
    out = batch.predict(obj.shape, [parameters], obj.nominal_model().f_max(kinetic=True), contact)[:, 0]
    errors = []
    for j, p in enumerate(pushes):
        t = p.poses[-1, 0]
        q = [float(np.interp(t, batch.time[:, j], out[:, j, c])) for c in range(3)]
        errors.append(
            (math.hypot(q[0] - p.poses[-1, 1], q[1] - p.poses[-1, 2]), abs(wrap_angle(q[2] - p.poses[-1, 3])))
        )
    return np.array(errors)


def run_fit(
    paths: Sequence[Path],
    object_file: Path,
    names: Sequence[str] = ("m_max_scale", "finger_mu"),
    probe_radius: float | None = None,
    contact: Contact = "geometry",
    progress: Callable[[int, float], None] | None = None,
) -> tuple[FitSummary, Fit, ObjectSpec, list[RecordedPush]]:
    """Fit ``names`` to the pushes under ``paths``; return the summary, the fit, the object and the
    pushes. ``probe_radius`` None: measured from the data."""
    require_scipy()
    if probe_radius is not None and not (probe_radius > 0 and math.isfinite(probe_radius)):
        raise InputError(f"--probe-radius must be > 0 m, got {probe_radius:g}")
    obj = load_object(object_file)
    pushes = read_pushes(paths, obj, object_file)
    fits = check_outlines(pushes, obj.shape, probe_radius)
    started = time.perf_counter()
    radius_std, radius_n = None, 0
    if probe_radius is None:
        radius, radius_std, radius_n = measure_radius(fits)
    else:
        radius = probe_radius
    nominal = Parameters(1.0, obj.finger.static, 0.0, 0.0, radius)
    f_k = obj.nominal_model().f_max(kinetic=True)
    result = fit(pushes, obj.shape, f_k, nominal, names, contact, progress)
    before = final_errors(pushes, obj, nominal, contact)
    after = final_errors(pushes, obj, result.parameters, contact)
    variation = None
    if len(pushes) >= 2 and "finger_mu" in result.fitted:
        found = estimate_variation(pushes, obj.shape, f_k, result.parameters, contact)
        variation = VariationSummary(found.variation, "profile", found.per_push_mu)
    estimates = _estimates(result, len(pushes), radius_std, radius_n)
    recorded = float(sum(p.poses[-1, 0] - p.poses[0, 0] for p in pushes))
    summary = FitSummary(
        head=Head("fit", obj.name, 0, None, recorded, time.perf_counter() - started),
        success=None,
        pushes=len(pushes),
        fitted=tuple(result.fitted),
        contact=contact,
        estimates=estimates,
        rms_position_m=result.rms_position,
        rms_angle_rad=result.rms_angle,
        evaluations=result.iterations,
        final_error=FinalErrors(_quantiles(before), _quantiles(after)),
        variation=variation,
    )
    return summary, result, obj, pushes


def _estimates(result: Fit, pushes: int, radius_std: float | None, radius_n: int) -> dict[str, Estimate]:
    p, std = result.parameters, result.std
    out: dict[str, Estimate] = {}
    if "finger_mu" in result.fitted:
        out["finger_static"] = Estimate(p.finger_mu, std["finger_mu"], pushes)
        out["finger_kinetic"] = Estimate(p.finger_mu, std["finger_mu"], pushes)
    if "m_max_scale" in result.fitted:
        out["m_max_scale"] = Estimate(p.m_max_scale, std["m_max_scale"], pushes)
    if "cof_x" in result.fitted or "cof_y" in result.fitted:
        out["cof_x"] = Estimate(p.cof_x, std.get("cof_x", 0.0), pushes)
        out["cof_y"] = Estimate(p.cof_y, std.get("cof_y", 0.0), pushes)
    if radius_std is not None:
        out["finger_radius"] = Estimate(p.radius, radius_std if math.isfinite(radius_std) else 0.0, radius_n)
    return out


def _quantiles(errors: np.ndarray) -> ErrorQuantiles:
    return ErrorQuantiles(
        float(np.median(errors[:, 0])),
        float(np.median(errors[:, 1])),
        float(np.percentile(errors[:, 0], 90)),
        float(np.percentile(errors[:, 1], 90)),
    )


def belief_text(summary: FitSummary, obj: ObjectSpec, paths: Sequence[Path]) -> str:
    """The belief YAML of a fit's summary."""
    values = {k: Estimate(e.value, e.std, e.n) for k, e in summary.estimates.items()}
    source: dict[str, str | int | float] = {
        "command": "fit",
        "pushes": summary.pushes,
        "from": ", ".join(str(p) for p in paths),
        "fitted": ", ".join(summary.fitted),
        "contact": summary.contact,
    }
    variation = None if summary.variation is None else summary.variation.variation
    return estimates_text(obj, values, source, by="fit", variation=variation)


#: ``--fit``'s words and the parameters each stands for.
FIT_NAMES = {"scale": ("m_max_scale",), "mu": ("finger_mu",), "cof": ("cof_x", "cof_y")}


def fit_names(words: Sequence[str], given: str) -> tuple[str, ...]:
    """The parameters that ``words`` (of :data:`FIT_NAMES`, as ``--fit`` gives them: ``given``) stand for.

    Raises
    ------
    InputError
        For an unknown word, or none.
    """
    unknown = [w for w in words if w not in FIT_NAMES]
    if unknown or not words:
        raise InputError(f"--fit {given}: choose from {', '.join(FIT_NAMES)}")
    return tuple(n for w in words for n in FIT_NAMES[w])


def contact_of(contact: str) -> Contact:
    """``--contact``: geometry or force.

    Raises
    ------
    InputError
        For anything else.
    """
    if contact not in ("geometry", "force"):
        raise InputError(f"--contact {contact}: choose geometry or force")
    return "force" if contact == "force" else "geometry"


def write_belief(summary: FitSummary, obj: ObjectSpec, paths: Sequence[Path], out: Path) -> FitSummary:
    """Write the fit's belief YAML to ``out``; return the summary naming it (``belief``)."""
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(belief_text(summary, obj, paths))
    except OSError as exc:
        raise LogWriteError(f"cannot write the belief file {out}: {exc.strerror or exc}") from None
    return dataclasses.replace(summary, belief=str(out))
