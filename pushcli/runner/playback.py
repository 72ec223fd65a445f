"""A recorded run as the world of a task: its messages handed to a robot stack as the run handed them.

A camera pose reaches the robot at the first simulator step at or after its capture time plus the
camera's latency, after that step's joint state and fingertip sample. The robot stacks are
deterministic, so a stack fed a run's own messages takes the run's decisions again: ``replay``
reproduces a prediction exactly, ``analyze`` an exploration's estimates.
"""

from __future__ import annotations

import time
from typing import Any

from pushcli.config.types import TrialSpec
from pushcli.log import scene
from pushcli.log.writer import LogWriter
from pushcli.robot.base import RobotStack
from pushcli.runner.trial import RunStats
from pushcli.streams import NS, Clock, Fingertip, JointState, Pose2D

#: Within one simulator step, the order in which the run handed its messages to the robot.
ORDER = ("joints", "tip", "camera", "truth")

Arrival = tuple[int, str, dict[str, Any]]


def thin(poses: list[dict[str, Any]], rate: float) -> list[dict[str, Any]]:
    """Keep camera poses no closer than ``1 / rate`` apart in capture time (the slowed camera)."""
    period = round(NS / rate)
    kept: list[dict[str, Any]] = []
    for pose in poses:
        if not kept or pose["t"] - kept[-1]["t"] >= period - period // 100:
            kept.append(pose)
    return kept


def arrivals(trial: TrialSpec, streams: dict[str, list[dict[str, Any]]]) -> list[Arrival]:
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


class Playback:
    """Recorded messages (from :func:`arrivals`) fed to a robot stack, in place of the simulator.

    The stack's command is asked for after each fingertip sample and goes nowhere: the recording
    holds what the finger did. With a ``log``, the messages fed and what the stack publishes are
    recorded (as :class:`~pushcli.runner.trial.TrialLoop` records them); the stack's events are kept
    in the stats only, the recorded run's ``/events`` being that run's.

    Parameters
    ----------
    robot : RobotStack
        The robot side; it sees the recorded sensor messages only.
    events : list
        The recording, as :func:`arrivals` orders it.
    log : LogWriter or None
        Where the run is recorded, if anywhere.
    """

    def __init__(self, robot: RobotStack, events: list[Arrival], log: LogWriter | None = None) -> None:
        self.robot, self.events, self.log = robot, events, log
        self.stats = RunStats()

    def event(self, t: int, message: str) -> None:
        """Keep a message about the run."""
        self.stats.events.append(message)

    def run(self) -> RunStats:
        """Feed every recorded message; return the stats (which end at the last message's time)."""
        robot, log, stats = self.robot, self.log, self.stats
        started = time.perf_counter()
        try:
            for t, kind, m in self.events:
                stats.end = t
                if kind == "tip":
                    if log is not None:
                        log.write_fingertip(t, m["x"], m["y"], m["fx"], m["fy"])
                    stats.force.append((t / NS, m["fx"], m["fy"]))
                    robot.on_fingertip(Fingertip(t, m["x"], m["y"], m["fx"], m["fy"]))
                    robot.command(t)
                    for output in robot.pop_outputs():
                        if log is not None:
                            log.write_output(output)
                        stats.keep(output)
                    for _, text in robot.pop_events():
                        self.event(t, text)
                elif kind == "joints":
                    if log is not None:
                        log.write_joints(t, m["q"], m["qd"])
                    robot.on_joints(JointState(t, tuple(m["q"]), tuple(m["qd"])))
                elif kind == "camera":
                    if log is not None:
                        log.write_pose("/sensors/camera", m["t"], m["x"], m["y"], m["theta"])
                    stats.camera.append((m["t"] / NS, m["x"], m["y"], m["theta"]))
                    robot.on_camera(Pose2D(m["t"], m["x"], m["y"], m["theta"]))
                else:
                    if log is not None:
                        log.write_pose("/truth/object", t, m["x"], m["y"], m["theta"])
                    stats.truth.append((t / NS, m["x"], m["y"], m["theta"]))
        finally:
            stats.wall_time = time.perf_counter() - started
        stats.stop_reason = "the recording ends"
        return stats

    def run_recorded(self, summary: dict[str, Any]) -> RunStats:
        """:meth:`run`, and if it ends early in any way (an error, Ctrl-C, SIGTERM), record why on
        ``/events`` and a ``/summary`` (``summary`` with the time so far and the ``error``) first."""
        try:
            return self.run()
        except BaseException as exc:
            if self.log is not None:
                t = self.stats.end
                self.log.write("/events", t, scene.event(t, f"run stopped: {exc or type(exc).__name__}", scene.ERROR))
                summary.update(sim_time_s=t / NS, wall_time_s=self.stats.wall_time, success=None, error=str(exc))
                self.log.write("/summary", t, summary)
            raise
