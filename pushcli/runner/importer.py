"""``pushcli import mcube``: one push of the MIT push dataset (NOTES §5) as a pushcli log.

The file holds ``tip_pose``, ``ft_wrench`` and ``object_pose``, each rows of ``[t, a, b, c]`` (Unix
time s; m, m, rad or N, N, N m), about 250 Hz, all in one frame. The log gets, with times shifted
to start at 0: ``/sensors/fingertip`` at the force samples (the tip's position interpolated there,
the force as recorded: taken as the force the probe applies to the object), ``/truth/object``
(every object pose) and ``/sensors/camera`` (the object poses thinned to the camera rate). Its
config (for ``replay``) is a predict trial of the given object with the probe's radius, a perfect
camera at that rate and no latency, and the shipped arm placed so that the object is in reach.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from pushcli.config import load_trial, make_override
from pushcli.errors import InputError
from pushcli.log.writer import LogWriter
from pushcli.runner.replay import thin
from pushcli.streams import NS

STREAMS = ("tip_pose", "ft_wrench", "object_pose")
TEMPLATE = Path(__file__).resolve().parents[2] / "configs" / "trials" / "predict-icetea.yaml"


def _rows(data: dict[str, Any], key: str, source: Path) -> np.ndarray:
    rows = data[key]
    if not isinstance(rows, list) or len(rows) < 2:
        raise InputError(f"{source}: {key} must be a list of at least two [t, a, b, c] rows")
    for i, row in enumerate(rows):
        if not (isinstance(row, list) and len(row) == 4 and all(isinstance(v, int | float) for v in row)):
            raise InputError(f"{source}: {key}[{i}] must be four numbers [t, a, b, c], got {json.dumps(row)[:60]}")
    values = np.asarray(rows, dtype=float)
    if not np.isfinite(values).all():
        bad = int(np.flatnonzero(~np.isfinite(values).all(axis=1))[0])
        raise InputError(f"{source}: {key}[{bad}] is not a finite number")
    if np.any(np.diff(values[:, 0]) < 0):
        bad = int(np.flatnonzero(np.diff(values[:, 0]) < 0)[0]) + 1
        raise InputError(f"{source}: {key}[{bad}] goes back in time")
    return values


def read_mcube(path: Path) -> dict[str, np.ndarray]:
    """The three streams of one MCube push file, checked.

    Raises
    ------
    InputError
        For a file that is not JSON, not in this format (another dataset's), or malformed.
    """
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"{path}: not a JSON file ({exc})") from None
    if not isinstance(data, dict) or any(key not in data for key in STREAMS):
        found = ", ".join(sorted(data)) if isinstance(data, dict) else type(data).__name__
        raise InputError(f"{path}: not an MIT push dataset file: needs {', '.join(STREAMS)} (found {found})")
    return {key: _rows(data, key, path) for key in STREAMS}


def import_mcube(
    path: Path, object_file: Path, out: Path, probe_radius: float = 0.00475, camera_rate: float = 15.0
) -> dict[str, Any]:
    """Convert one MCube push to a pushcli log; return its summary.

    Raises
    ------
    InputError
        For a malformed or foreign file, a bad object config, or bad settings.
    """
    if not (probe_radius > 0 and math.isfinite(probe_radius)):
        raise InputError(f"--probe-radius must be > 0 m, got {probe_radius:g}")
    if not (camera_rate > 0 and math.isfinite(camera_rate)):
        raise InputError(f"--camera-rate must be > 0 Hz, got {camera_rate:g}")
    streams = read_mcube(path)
    tip, wrench, obj = streams["tip_pose"], streams["ft_wrench"], streams["object_pose"]
    t0 = min(float(s[0, 0]) for s in streams.values())
    x0, y0, th0 = (float(v) for v in obj[0, 1:])
    duration = max(float(s[-1, 0]) for s in streams.values()) - t0
    here = f"import of {path.name}"
    sets = {
        "name": path.stem,
        "object": str(object_file.resolve()),
        "start": [x0, y0, th0],
        "robot.arm.base": [x0 - 0.6, y0, 0.0],  # the shipped arm reaches 0.4-0.8 m ahead of its base
        "robot.finger.radius": probe_radius,
        "robot.sensors.camera.rate": camera_rate,
        "robot.sensors.camera.latency": 0.0,
        "robot.sensors.camera.position_noise": 0.0,
        "robot.sensors.camera.angle_noise": 0.0,
        "table": {"min": [x0 - 1.0, y0 - 1.0], "max": [x0 + 1.0, y0 + 1.0]},
        "finger_path": [{"to": [float(tip[-1, 1]), float(tip[-1, 2])], "speed": 0.02}],
        "time_limit": max(duration, 0.1),
    }
    trial = load_trial(TEMPLATE, [make_override(key, value, here, Path.cwd()) for key, value in sets.items()])

    def ns(t: np.ndarray) -> np.ndarray:
        return np.round((t - t0) * NS).astype(np.int64)

    # Fingertip samples at the force samples inside the tip's time span.
    inside = (wrench[:, 0] >= tip[0, 0]) & (wrench[:, 0] <= tip[-1, 0])
    w = wrench[inside]
    tx, ty = np.interp(w[:, 0], tip[:, 0], tip[:, 1]), np.interp(w[:, 0], tip[:, 0], tip[:, 2])
    tip_t, obj_t = ns(w[:, 0]), ns(obj[:, 0])
    camera = thin([{"t": int(t), "i": i} for i, t in enumerate(obj_t)], camera_rate)
    summary: dict[str, Any] = {
        "command": "import",
        "trial": trial.name,
        "seed": 0,
        "log": str(out),
        "source": str(path),
    }
    events = [(int(t), 0, "tip", i) for i, t in enumerate(tip_t)]
    events += [(int(t), 1, "truth", i) for i, t in enumerate(obj_t)]
    events += [(c["t"], 2, "camera", c["i"]) for c in camera]
    events.sort()
    started = time.perf_counter()
    with LogWriter(out, "import", 0, trial.resolved_yaml) as log:
        for t, _, kind, i in events:
            if kind == "tip":
                log.write_fingertip(t, float(tx[i]), float(ty[i]), float(w[i, 1]), float(w[i, 2]))
            else:
                pose = (float(obj[i, 1]), float(obj[i, 2]), float(obj[i, 3]))
                log.write_pose("/truth/object" if kind == "truth" else "/sensors/camera", t, *pose)
        end = events[-1][0]
        summary.update(
            sim_time_s=end / NS,
            wall_time_s=time.perf_counter() - started,
            success=None,
            fingertip_samples=len(tip_t),
            object_poses=len(obj_t),
            camera_poses=len(camera),
        )
        log.write("/summary", end, summary)
    return summary
