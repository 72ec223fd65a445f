"""``pushcli replay``: run a predictor again on a log's recorded sensor streams, into a new log.

The recorded fingertip samples and camera poses are fed in the order the run fed them: a camera
pose reaches the robot at the first simulator step at or after its capture time plus the camera's
latency, after that step's fingertip sample. The predictors are deterministic, so replaying a log
with the predictor and the beliefs it was recorded with reproduces its prediction exactly.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from pushcli.analysis.metrics import Recorded, run_metrics
from pushcli.config import load_trial_text, make_override
from pushcli.config.types import TrialSpec
from pushcli.errors import InputError
from pushcli.log.reader import read_log
from pushcli.log.writer import LogWriter
from pushcli.robot.base import RobotStack
from pushcli.runner.predict import predictor_for
from pushcli.streams import NS, Clock, Fingertip, JointState, Pose2D


def thin(poses: list[dict[str, Any]], rate: float) -> list[dict[str, Any]]:
    """Keep camera poses no closer than ``1 / rate`` apart in capture time (the slowed camera)."""
    period = round(NS / rate)
    kept: list[dict[str, Any]] = []
    for pose in poses:
        if not kept or pose["t"] - kept[-1]["t"] >= period - period // 100:
            kept.append(pose)
    return kept


#: Within one simulator step, the order in which the run handed its messages to the robot.
ORDER = ("joints", "tip", "camera", "truth")


def arrivals(trial: TrialSpec, streams: dict[str, list[dict[str, Any]]]) -> list[tuple[int, str, dict[str, Any]]]:
    """A log's messages as the run fed them to its robot: (time ns, kind, message) in time order.

    ``streams`` maps a kind of :data:`ORDER` to its recorded messages. A camera pose arrives at the
    first simulator step at or after its capture time plus the camera's latency; within a step the
    joint state comes first, then the fingertip sample, then the poses arriving.
    """
    clock = Clock(trial.sim.rate)
    latency = round(trial.robot.sensors.camera.latency * NS)
    events = []
    for kind, messages in streams.items():
        rank = ORDER.index(kind)
        for m in messages:
            t = clock.ns(clock.step_at(m["t"] + latency)) if kind == "camera" else m["t"]
            events.append((t, rank, kind, m))
    events.sort(key=lambda e: (e[0], e[1]))
    return [(t, kind, m) for t, _, kind, m in events]


def feed(robot: RobotStack, events: list[tuple[int, str, dict[str, Any]]]) -> None:
    """Hand a robot-side stack recorded messages (from :func:`arrivals`) as the run did, asking for
    its command after each fingertip sample; the commands go nowhere (the log holds what they did)."""
    for _, kind, m in events:
        if kind == "joints":
            robot.on_joints(JointState(m["t"], tuple(m["q"]), tuple(m["qd"])))
        elif kind == "tip":
            robot.on_fingertip(Fingertip(m["t"], m["x"], m["y"], m["fx"], m["fy"]))
            robot.command(m["t"])
            robot.pop_events()
        elif kind == "camera":
            robot.on_camera(Pose2D(m["t"], m["x"], m["y"], m["theta"]))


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
    source = f"{log} (its config)"
    overrides = []
    if predictor is not None:
        overrides.append(make_override("predictor.type", predictor, f"--predictor {predictor}", Path.cwd()))
    if contact is not None:
        overrides.append(make_override("predictor.contact", contact, f"--contact {contact}", Path.cwd()))
    if belief is not None:
        overrides.append(make_override("belief", str(belief.resolve()), f"--belief {belief}", Path.cwd()))
    trial = load_trial_text(data.metadata.get("config", ""), source, overrides)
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
    model = predictor_for(trial)
    predictions: list[tuple[float, float, float, float]] = []
    summary: dict[str, Any] = {
        "command": "replay",
        "trial": trial.name,
        "seed": int(data.metadata.get("seed", 0)),
        "log": str(out),
        "source": str(log),
        "predictor": trial.predictor.type,
        "camera_rate_hz": camera_rate,
        "open_loop": open_loop,
        "contact": trial.predictor.contact,
    }
    started = time.perf_counter()
    with LogWriter(out, "replay", summary["seed"], trial.resolved_yaml) as writer:
        for _, kind, m in events:
            if kind == "truth":
                writer.write_pose("/truth/object", m["t"], m["x"], m["y"], m["theta"])
            elif kind == "camera":
                writer.write_pose("/sensors/camera", m["t"], m["x"], m["y"], m["theta"])
                model.on_camera(Pose2D(m["t"], m["x"], m["y"], m["theta"]))
            else:
                t = m["t"]
                writer.write_fingertip(t, m["x"], m["y"], m["fx"], m["fy"])
                model.on_fingertip(Fingertip(t, m["x"], m["y"], m["fx"], m["fy"]))
                for output in model.outputs(t):
                    writer.write_output(output)
                    if output.topic == "/predict/object":
                        predictions.append((t / NS, *output.fields))
        truth = [(m["t"] / NS, m["x"], m["y"], m["theta"]) for m in data.messages.get("/truth/object", [])]
        seen = [(m["t"] / NS, m["x"], m["y"], m["theta"]) for m in camera]
        end = events[-1][0]
        summary.update(
            sim_time_s=end / NS,
            wall_time_s=time.perf_counter() - started,
            success=None,
            metrics=run_metrics("replay", Recorded.of(truth, [], [], seen, predictions, [])),
            camera_poses=len(camera),
        )
        writer.write("/summary", end, summary)
    return summary
