"""``pushcli replay``: run a predictor again on a log's recorded sensor streams, into a new log.

The recording is played back (:mod:`pushcli.runner.playback`) to the predictor as the run fed it,
on the one task runner, so replaying a log with the predictor and the beliefs it was recorded with
reproduces its prediction exactly.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pushcli.analysis.metrics import run_metrics
from pushcli.config import make_override
from pushcli.errors import InputError
from pushcli.log.reader import read_log
from pushcli.paths import portable
from pushcli.robot.tasks.predict import Predicting
from pushcli.runner.offline import has_streams, trial_of
from pushcli.runner.playback import Playback, arrivals, thin
from pushcli.runner.predict import predictor_for
from pushcli.runner.task import Task, run_task
from pushcli.runner.trial import RunStats


def replay(
    log: Path,
    out: Path,
    predictor: str | None = None,
    belief: Path | None = None,
    camera_rate: float | None = None,
    open_loop: bool = False,
    contact: str | None = None,
) -> dict[str, Any]:
    """Rerun a predictor on ``log``'s sensor streams; write ``out``; return the summary (DESIGN §6).

    With ``open_loop`` only the first camera pose is given: the whole motion is predicted from the
    fingertip stream. ``contact`` (force | geometry) replaces the predictor's contact test.

    Raises
    ------
    InputError
        For a log without the streams a predictor needs, a config it cannot rebuild, or a bad rate.
    """
    data = read_log(log)
    has_streams(log, data, "replay")
    overrides = []
    if predictor is not None:
        overrides.append(make_override("predictor.type", predictor, f"--predictor {predictor}", Path.cwd()))
    if contact is not None:
        overrides.append(make_override("predictor.contact", contact, f"--contact {contact}", Path.cwd()))
    if belief is not None:
        overrides.append(make_override("belief", str(belief.resolve()), f"--belief {belief}", Path.cwd()))
    trial = trial_of(log, data, nominal=False, overrides=overrides)
    tips, camera = data.messages.get("/sensors/fingertip", []), data.messages.get("/sensors/camera", [])
    if not tips or not camera:
        raise InputError(f"{log}: no fingertip or camera stream to predict from")
    if camera_rate is not None:
        if not camera_rate > 0:
            raise InputError(f"--camera-rate must be > 0 Hz, got {camera_rate:g}")
        camera = thin(camera, camera_rate)
    if open_loop:
        camera = camera[:1]
    events = arrivals(trial, {"tip": tips, "camera": camera, "truth": data.messages.get("/truth/object", [])})
    header = {
        "source": portable(log),
        "predictor": trial.predictor.type,
        "camera_rate_hz": camera_rate,
        "open_loop": open_loop,
        "contact": trial.predictor.contact,
    }

    def result(stats: RunStats) -> dict[str, Any]:
        metrics = run_metrics("replay", stats.recorded())
        return {"success": None, "metrics": metrics, "camera_poses": len(camera)}

    task = Task("replay", Predicting(None, predictor_for(trial)), None, result, header)
    seed = int(data.metadata.get("seed", 0))
    return run_task(trial, out, seed, task, world=lambda robot, writer: Playback(robot, events, writer))
