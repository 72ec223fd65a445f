"""``pushcli import mcube``: pushes of the MIT push dataset (docs/model.md#the-mit-push-dataset) as pushcli logs.

Each push is matched to the object config by its file name's shape (:func:`pushcli.data.check_shape`),
read and checked by :func:`pushcli.data.read_push` (repairs, samples that cannot be physical:
docs/import-checks.md, force convention), :func:`pushcli.data.drop_inside` and
:func:`pushcli.data.check_outline` (the object config's outline against the probe), then written
with times shifted to start at 0: ``/sensors/fingertip`` at the force samples (the probe centre
interpolated there; the force the probe applies to the object, or for a file whose force
``contradicts`` the push, as recorded), ``/truth/object`` (every object pose), ``/sensors/camera``
(the object poses thinned to the camera rate) and ``/summary``. Its config (for ``replay``) is
built here, from no file but the object config: a predict trial with the geometric contact rule
(the real force is not trusted), the probe's radius, a perfect camera at that rate with no
latency, and :data:`ARM` placed so that the object is in reach. The file name's conditions go
into the summary and, as comments, into the config text the log carries.
"""

from __future__ import annotations

import datetime
import math
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from pushcli import topics
from pushcli.config import load_object, load_trial_text, make_override
from pushcli.config.types import TrialSpec
from pushcli.data import (
    PROBE_RADIUS,
    OutlineFit,
    Push,
    Source,
    check_outline,
    check_shape,
    drop_inside,
    find_pushes,
    fingertip_samples,
    read_push,
)
from pushcli.data.files import label, stem
from pushcli.errors import InputError
from pushcli.log.writer import LogWriter
from pushcli.paths import portable
from pushcli.runner.playback import thin
from pushcli.streams import NS
from pushcli.summaries import Head, ImportSummary, OutlineCheck, Refused

#: The shipped arm (configs/robots/rosie.yaml), as data: no file of the source tree is read.
ARM: dict[str, Any] = {
    "links": [0.45, 0.40, 0.15],
    "joint_limits": [[-2.9, 2.9], [-2.6, 2.6], [-2.6, 2.6]],
    "joint_speed_limits": [1.5, 1.5, 2.0],
    "home": [-1.64, 1.70, 0.94],
}
REACH = 0.6  # m: the arm's base this far behind the object (it reaches 0.4-0.8 m ahead of it)
FINGER = {"stiffness": 400.0, "damping": 15.0}  # N/m, N s/m: unused offline, required by the schema
TOLERANCE = 0.003  # m: how far the probe centre may come inside the outline (check_outline)


def _trial(push: Push, name: str, object_file: Path, probe_radius: float, camera_rate: float) -> TrialSpec:
    """The imported push's trial config, validated by the config loader."""
    x0, y0, th0 = (float(v) for v in push.obj[0, 1:])
    duration = float(max(push.tip[-1, 0], push.wrench[-1, 0], push.obj[-1, 0])) - push.start
    speed = float(push.meta["v"]) / 1000.0 if isinstance(push.meta.get("v"), float) else 0.0
    if not speed > 0.0:  # the name does not say: the probe's mean speed
        speed = max(float(np.sum(np.hypot(*np.diff(push.tip[:, 1:3], axis=0).T))) / max(duration, 1e-9), 1e-3)
    camera = {"rate": camera_rate, "position_noise": 0.0, "angle_noise": 0.0, "latency": 0.0, "dropout": 0.0}
    robot = {
        "name": "mcube-probe",
        "arm": {**ARM, "base": [x0 - REACH, y0, 0.0]},
        "finger": {"radius": probe_radius, **FINGER},
        "sensors": {"fingertip": {"force_noise": 0.0, "position_noise": 0.0}, "camera": camera},
    }
    values: dict[str, Any] = {
        "name": name,
        "object": str(object_file.resolve()),
        "robot": robot,
        "belief": "nominal",
        "start": [x0, y0, th0],
        "table": {"min": [x0 - 1.0, y0 - 1.0], "max": [x0 + 1.0, y0 + 1.0]},
        "time_limit": max(duration, 0.1),
        "finger_path": [{"to": [float(push.tip[-1, 1]), float(push.tip[-1, 2])], "speed": speed}],
        "predictor": {"type": "paper", "contact": "geometry"},
    }
    here = f"import of {push.source}"
    overrides = [make_override(key, value, here, Path.cwd()) for key, value in values.items()]
    trial: TrialSpec = load_trial_text("task: predict\n", here, overrides)
    return trial


def _plain(value: float) -> float | None:
    return None if math.isnan(value) else value


def _summary(
    head: Head, source: str, push: Push, fit: OutlineFit, probe_radius: float, tolerance: float
) -> ImportSummary:
    """The push's summary with its checks; its times and counts are :func:`_write`'s."""
    outline = OutlineCheck(
        fit.deepest_depth,
        fit.deepest_time,
        _plain(fit.median_distance),
        _plain(fit.closest_gap),
        fit.poses,
        fit.pushing_poses,
    )
    notes = []
    if not math.isnan(fit.median_distance) and abs(fit.median_distance - probe_radius) > tolerance:
        notes.append(
            f"the probe centre keeps a median {1000 * fit.median_distance:.1f} mm from the outline while pushing, "
            f"not about the probe radius {1000 * probe_radius:.2f} mm: is the outline too small or the radius wrong?"
        )
    if push.force == "contradicts":
        notes.append("the force does not follow the push (flat, or not along or against the motion): not to be trusted")
    return ImportSummary(
        head=head,
        success=None,
        source=source,
        meta=push.meta,
        repairs=push.repairs,
        force=push.force,
        force_check={key: _plain(value) for key, value in push.force_check.items()},
        outline=outline,
        notes=tuple(notes),
    )


def _recorded_source(source: Source) -> str:
    """The push's file as its log records it (:func:`pushcli.paths.portable`; ``archive:member``)."""
    if isinstance(source, tuple):
        return f"{portable(source[0])}:{source[1]}"
    return portable(source)


def _config_text(trial: TrialSpec, summary: ImportSummary) -> str:
    """The resolved config, headed by comments on where it came from (the log's metadata)."""
    meta = " ".join(f"{key}={value}" for key, value in summary.meta.items()) or "none in its name"
    lines = [
        f"# pushcli import mcube of {summary.source}",
        f"# conditions: {meta}",
        f"# force: {summary.force}; repairs: "
        + (", ".join(f"{key} {n}" for key, n in summary.repairs.items() if n) or "none"),
    ]
    return "\n".join(lines) + "\n" + trial.resolved_yaml


def _write(push: Push, out: Path, config_text: str, summary: ImportSummary, camera_rate: float) -> ImportSummary:
    """Write the log: the streams in time order (times from the push's first sample), then ``/summary``
    (``summary`` with the times and the counts); return that summary."""

    def ns(t: np.ndarray) -> np.ndarray:
        t_ns: np.ndarray = np.round((t - push.start) * NS).astype(np.int64)
        return t_ns

    tips, obj = fingertip_samples(push), push.obj
    tip_t, obj_t = ns(tips[:, 0]), ns(obj[:, 0])
    camera = thin([{"t": int(t), "i": i} for i, t in enumerate(obj_t)], camera_rate)
    events = [(int(t), 0, "tip", i) for i, t in enumerate(tip_t)]
    events += [(int(t), 1, "truth", i) for i, t in enumerate(obj_t)]
    events += [(c["t"], 2, "camera", c["i"]) for c in camera]
    events.sort()
    started = time.perf_counter()
    with LogWriter(out, "import", 0, config_text) as log:
        for t, _, kind, i in events:
            if kind == "tip":
                log.write_fingertip(t, *(float(v) for v in tips[i, 1:]))
            else:
                pose = (float(obj[i, 1]), float(obj[i, 2]), float(obj[i, 3]))
                log.write_pose(topics.TRUTH_OBJECT if kind == "truth" else topics.CAMERA, t, *pose)
        end = events[-1][0]
        summary = replace(
            summary,
            head=replace(summary.head, sim_time_s=end / NS, wall_time_s=time.perf_counter() - started),
            fingertip_samples=len(tip_t),
            object_poses=len(obj_t),
            camera_poses=len(camera),
        )
        log.write(topics.SUMMARY, end, summary.to_json())
    return summary


def import_push(
    source: Source, object_file: Path, out: Path, probe_radius: float = PROBE_RADIUS, camera_rate: float = 15.0
) -> ImportSummary:
    """Convert one push to a pushcli log; return its summary with the checks' (docs/summaries.md#import-mcube-one-file).

    Raises
    ------
    InputError
        For a file whose name names another shape than the object config's, a malformed or foreign
        file, an outline the probe enters, or a bad object config.
    """
    spec = load_object(object_file)
    check_shape(source, spec.name, object_file)
    push = read_push(source)
    try:
        push = drop_inside(push, spec.shape, probe_radius, TOLERANCE)
        fit = check_outline(push, spec.shape, probe_radius, TOLERANCE)
    except InputError as exc:
        raise InputError(f"{exc} ({spec.name}, {object_file})") from None
    trial = _trial(push, stem(source), object_file, probe_radius, camera_rate)
    head = Head("import", trial.name, 0, portable(out))
    summary = _summary(head, _recorded_source(source), push, fit, probe_radius, TOLERANCE)
    return _write(push, out, _config_text(trial, summary), summary, camera_rate)


def default_folder() -> Path:
    """``logs/mcube-<timestamp>/``: where several pushes go without ``-o``."""
    return Path("logs") / f"mcube-{datetime.datetime.now().strftime('%Y%m%d-%H%M%S')}"


def _targets(sources: list[Source], folder: Path) -> list[Path]:
    """``FOLDER/<name>.mcap`` per push; a name met again gets ``-2``, ``-3``, ..."""
    seen: dict[str, int] = {}
    targets = []
    for source in sources:
        name = stem(source)
        seen[name] = seen.get(name, 0) + 1
        targets.append(folder / (f"{name}.mcap" if seen[name] == 1 else f"{name}-{seen[name]}.mcap"))
    return targets


def import_mcube(
    paths: Sequence[Path],
    object_file: Path,
    out: Path | None = None,
    probe_radius: float = PROBE_RADIUS,
    camera_rate: float = 15.0,
) -> list[ImportSummary | Refused]:
    """Convert the pushes in files, folders and zip archives to pushcli logs.

    Parameters
    ----------
    paths : sequence of Path
        Push files, folders of them (searched recursively) and zip archives of them.
    object_file : Path
        The pushed object's config (its outline in the dataset's object frame).
    out : Path, optional
        With a single file in ``paths``: the log (default ``FILE.mcap`` beside it). Otherwise a
        folder, one ``<name>.mcap`` per push (default ``logs/mcube-<timestamp>/``).
    probe_radius : float
        m.
    camera_rate : float
        Hz at which object poses are kept as camera poses.

    Returns
    -------
    list of ImportSummary or Refused
        Per push, in order: its summary, or :class:`~pushcli.summaries.Refused` for a push refused
        (a bad file, one of another shape, or an outline the probe enters); the others are
        converted all the same.

    Raises
    ------
    InputError
        For bad settings, a path that does not exist, a bad object config; with a single file,
        for that file's refusal.
    """
    if not (probe_radius > 0 and math.isfinite(probe_radius)):
        raise InputError(f"--probe-radius must be > 0 m, got {probe_radius:g}")
    if not (camera_rate > 0 and math.isfinite(camera_rate)):
        raise InputError(f"--camera-rate must be > 0 Hz, got {camera_rate:g}")
    load_object(object_file)  # a bad object config stops everything, before any push is read
    if single_file(paths):
        return [import_push(paths[0], object_file, out or paths[0].with_suffix(".mcap"), probe_radius, camera_rate)]
    sources = find_pushes(paths)
    folder = out or default_folder()
    if folder.suffix == ".mcap":
        raise InputError(f"-o {folder}: with several pushes -o is a folder, not a log file")
    results: list[ImportSummary | Refused] = []
    for source, target in zip(sources, _targets(sources, folder), strict=True):
        try:
            results.append(import_push(source, object_file, target, probe_radius, camera_rate))
        except InputError as exc:
            results.append(Refused("import", label(source), str(exc)))
    return results


def single_file(paths: Sequence[Path]) -> bool:
    """Whether ``paths`` name one push file (not a folder or a zip archive): then ``-o`` is its log."""
    return len(paths) == 1 and paths[0].is_file() and paths[0].suffix.lower() != ".zip"
