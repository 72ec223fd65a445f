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
from pushcli.robot.base import RobotStack
from pushcli.runner.record import Recorder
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
    holds what the finger did. The messages fed and what the stack publishes go to ``record`` (as
    :class:`~pushcli.runner.trial.TrialLoop` hands them on); the stack's events are kept in memory
    only, the recorded run's ``/events`` being that run's.

    Parameters
    ----------
    robot : RobotStack
        The robot side; it sees the recorded sensor messages only.
    events : list
        The recording, as :func:`arrivals` orders it.
    record : Recorder, optional
        Where the run is recorded (by default in memory only, without a log).
    """

    def __init__(self, robot: RobotStack, events: list[Arrival], record: Recorder | None = None) -> None:
        self.robot, self.events = robot, events
        self.record = record if record is not None else Recorder()
        self.stats = RunStats(self.record)

    def event(self, t: int, message: str) -> None:
        """Keep a message about the run (in memory only)."""
        self.record.event(t, message, logged=False)

    def run(self) -> RunStats:
        """Feed every recorded message; return the stats (which end at the last message's time)."""
        robot, record, stats = self.robot, self.record, self.stats
        started = time.perf_counter()
        try:
            for t, kind, m in self.events:
                stats.end = t
                if kind == "tip":
                    tip = Fingertip(t, m["x"], m["y"], m["fx"], m["fy"])
                    record.fingertip(tip)
                    robot.on_fingertip(tip)
                    robot.command(t)
                    for output in robot.pop_outputs():
                        record.output(output)
                    for _, text in robot.pop_events():
                        self.event(t, text)
                elif kind == "joints":
                    joints = JointState(t, tuple(m["q"]), tuple(m["qd"]))
                    record.joints(joints)
                    robot.on_joints(joints)
                elif kind == "camera":
                    pose = Pose2D(m["t"], m["x"], m["y"], m["theta"])
                    record.camera(pose)
                    robot.on_camera(pose)
                else:
                    record.truth_object(t, m["x"], m["y"], m["theta"])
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
            self.record.stopped(self.stats.end, self.stats.wall_time, exc, summary)
            raise
