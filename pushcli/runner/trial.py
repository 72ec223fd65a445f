"""Run a trial: step the simulator, feed a robot stack its sensor streams, apply its commands, record.

One loop serves every task: the robot stack (a scripted path for ``simulate``; explorer,
predictor, controller for the other tasks) sees only the sensor messages, at their rates, and
answers with fingertip velocities. The loop hands truth, sensors, joints, what the robot publishes
and events to a :class:`~pushcli.runner.record.Recorder` (the log, if the run has one, and the
record in memory), draws the Foxglove scene where the log keeps it, and stops the run with
:class:`~pushcli.errors.SimulationError` when the simulation diverges (the log is still finished).
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from pushcli import topics
from pushcli.analysis.recorded import Recorded
from pushcli.config.types import FrictionChangeSpec, TrialSpec
from pushcli.errors import SimulationError
from pushcli.log import scene
from pushcli.model.arm import link_angles, link_points
from pushcli.model.params import FrictionPair
from pushcli.model.se2 import to_frame
from pushcli.model.shapes import Rectangle
from pushcli.robot.base import RobotStack
from pushcli.runner.record import Recorder
from pushcli.sim.sensors import Camera, FingertipSensor
from pushcli.sim.world import World
from pushcli.streams import NS, Clock, JointState, Schedule

TRUTH_RATE = 120.0  # Hz, /truth/* (docs/log.md#topics)
SCENE_RATE = 30.0  # Hz, /tf and /scene
PENETRATION_EVERY = 12  # truth samples between checks of the finger's depth in the object (10 Hz)


@dataclass
class RunStats:
    """How a run went, and its record (the streams the metrics read)."""

    record: Recorder
    steps: int = 0
    end: int = 0  # ns: the run's last time
    stop_reason: str = ""
    wall_time: float = 0.0
    camera_captured: int = 0
    camera_dropped: int = 0

    def recorded(self) -> Recorded:
        """The streams as the metrics read them (:meth:`Recorder.recorded`)."""
        return self.record.recorded()


def sensor_generators(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """Independent generators for the fingertip sensor and the camera, from one seed."""
    fingertip, camera = np.random.SeedSequence(seed).spawn(2)
    return np.random.default_rng(fingertip), np.random.default_rng(camera)


class TrialLoop:
    """The simulated world of a trial, its sensors, a robot stack and its record, stepped together.

    Parameters
    ----------
    trial : TrialSpec
        The trial (truth for the world, settings for sensors and the run).
    robot : RobotStack
        The robot side; it sees sensor messages only.
    record : Recorder
        Where everything is recorded (the log, if any, and the record in memory).
    seed : int
        Seed of the sensor noise.
    """

    def __init__(self, trial: TrialSpec, robot: RobotStack, record: Recorder, seed: int) -> None:
        self.trial, self.robot, self.record = trial, robot, record
        self.world = World(trial)
        sim_rate = trial.sim.rate
        self.clock = Clock(sim_rate)
        tip_rng, camera_rng = sensor_generators(seed)
        sensors = trial.robot.sensors
        self.fingertip = FingertipSensor(sensors.fingertip, tip_rng)
        self.camera = Camera(sensors.camera, camera_rng)
        self._tip_due = Schedule(sensors.fingertip.rate, sim_rate)
        self._camera_due = Schedule(sensors.camera.rate, sim_rate)
        self._truth_due = Schedule(TRUTH_RATE, sim_rate)
        self._scene_due = Schedule(SCENE_RATE, sim_rate)
        self._period = 1.0 / sensors.fingertip.rate
        self._table = (trial.table.min, trial.table.max)
        self._schedules = (self._truth_due, self._tip_due, self._camera_due, self._scene_due)
        self._pokes = sorted((self.clock.steps(p.time), p) for p in trial.perturbations)
        self._changes = sorted(((self.clock.steps(c.time), c) for c in trial.friction_changes), key=lambda sc: sc[0])
        self._touching = False
        self._slipping = False
        self._saturated = False
        self._penetration_check = 0
        self._next_sense = 0
        self.now = 0  # ns: the time of the step being handled
        self.step = 0  # the step being handled (the last, once the run ends)
        shape = trial.object.shape
        corners = [(float(x), float(y)) for x, y in shape.vertices]
        box = shape.size if isinstance(shape, Rectangle) else None
        if record.log is not None:
            renderer = scene.SceneRenderer(corners, trial.object.height, box, trial.robot.finger.radius, trial.goal)
            record.log.set_scene(renderer)
        self.stats = RunStats(record)

    def event(self, t: int, message: str, level: int = scene.INFO) -> None:
        """Record an event on ``/events``."""
        self.record.event(t, message, level)

    def run(self) -> RunStats:
        """Step until the robot is done and the object rests, or the time limit; return the stats."""
        started = time.perf_counter()
        self.event(0, f"start: {self.trial.task} trial {self.trial.name}")
        try:
            for _ in self.samples():
                pass
        finally:
            self.stats.steps, self.stats.end = self.step, self.clock.ns(self.step)
            self.stats.wall_time = time.perf_counter() - started
            self.stats.camera_captured, self.stats.camera_dropped = self.camera.captured, self.camera.dropped
        self.event(self.stats.end, f"stop: {self.stats.stop_reason}")
        return self.stats

    def samples(self) -> Iterator[int]:
        """The run as :meth:`run` steps it, paused at every fingertip sample: after the robot stack has
        been handed the sample (and the joints), before it is asked for its command. Yields the
        sample's time (ns); ends as :meth:`run` does (``stats.stop_reason`` says why), with
        :attr:`step` the last step. What drives it between two samples (a Gymnasium environment
        setting its stack's velocity) changes nothing of the loop: a run is the same to the last bit."""
        limit = self.clock.steps(self.trial.time_limit)
        step = self.step
        advance = self.world.advance
        try:
            while True:
                t = self.now = self.clock.ns(step)
                if step >= self._next_sense:
                    if self._measure(step, t):
                        self.step = step
                        yield t
                        self._act(t)
                    self._observe(step, t)
                    at_rest = self.world.object_at_rest and not self.world.arm.moving
                    if self.robot.done and at_rest and not self._pokes:
                        self.stats.stop_reason = "finished: the robot is done and the object rests"
                        break
                if step >= limit:
                    self.stats.stop_reason = f"time limit {self.trial.time_limit:g} s"
                    break
                while self._pokes and self._pokes[0][0] == step:
                    _, poke = self._pokes.pop(0)
                    self.world.apply_impulse(poke.impulse, poke.point)
                    self.event(
                        t, f"perturbation: impulse {list(poke.impulse)} N s at {list(poke.point)} m (object frame)"
                    )
                while self._changes and self._changes[0][0] == step:
                    self._change_friction(t, self._changes.pop(0)[1])
                # Nothing but physics happens until the next sample, poke, friction change or the time limit.
                until = min(self._next_sense, limit, self._pokes[0][0] if self._pokes else limit)
                if self._changes:
                    until = min(until, self._changes[0][0])
                steps = max(until - step, 1)
                advance(steps)
                step += steps
        finally:
            self.step = step

    def _change_friction(self, t: int, change: FrictionChangeSpec) -> None:
        """A trial's friction change: the world's coefficients from now on, and an event."""
        finger = None if change.finger is None else FrictionPair(change.finger.static, change.finger.kinetic)
        table = None if change.table is None else FrictionPair(change.table.static, change.table.kinetic)
        self.world.change_friction(finger, table)
        said = [
            f"{name} static {p.static:g}, kinetic {p.kinetic:g}"
            for name, p in (("finger", finger), ("table", table))
            if p
        ]
        self.event(t, f"friction change: {'; '.join(said)}")

    def run_recorded(self, summary: dict[str, Any]) -> RunStats:
        """:meth:`run`, and if the run ends early in any way (an error, Ctrl-C, SIGTERM), record why
        on ``/events`` and a ``/summary`` (``summary`` with the time so far and the ``error``) first."""
        try:
            return self.run()
        except BaseException as exc:
            self.record.stopped(self.stats.end, self.stats.wall_time, exc, summary)
            raise

    def _measure(self, step: int, t: int) -> bool:
        """The truth, and a fingertip sample with the joints handed to the robot, where they are due;
        whether a sample was (the robot is then asked for its command: :meth:`_act`)."""
        world, record = self.world, self.record
        if self._truth_due.due(step):
            self._record_truth(t)
        if not self._tip_due.due(step):
            return False
        tip = self.fingertip.measure(t, world.finger_position, world.sensed_force())
        joints = JointState(t, *world.arm.joints())
        record.fingertip(tip)
        record.joints(joints)
        self.robot.on_joints(joints)
        self.robot.on_fingertip(tip)
        return True

    def _act(self, t: int) -> None:
        """The robot's command after a fingertip sample, its outputs and events; the arm follows."""
        world, record = self.world, self.record
        command = self.robot.command(t)
        for output in self.robot.pop_outputs():
            record.output(output)
        for when, text in self.robot.pop_events():
            self.event(when, text)
        world.arm.command((command.vx, command.vy), self._period)
        if world.arm.saturated != self._saturated:
            self._saturated = world.arm.saturated
            following = "follows again"
            state = "cannot follow the commanded fingertip velocity (limits or reach)" if self._saturated else following
            self.event(t, f"arm {state}", scene.WARNING if self._saturated else scene.INFO)

    def _observe(self, step: int, t: int) -> None:
        """The camera's capture and deliveries, the scene, where they are due; when the next is."""
        world, record = self.world, self.record
        if self._camera_due.due(step):
            self.camera.capture(t, world.object_pose)
        arrival = self.camera.next_delivery
        if arrival is not None and arrival <= t:
            for seen in self.camera.deliveries(t):
                record.camera(seen)
                self.robot.on_camera(seen)
        if self._scene_due.due(step):
            if record.keeps(topics.SCENE):
                self._record_scene(t)
            else:
                # The scene brings the arm's joint angles up to date; a run whose log keeps no
                # scene (or that has no log) does the same, so that it is the full log's run to
                # the last bit.
                self.world.arm.sync()
        truth_due, tip_due, camera_due, scene_due = self._schedules
        self._next_sense = min(truth_due.next, tip_due.next, camera_due.next, scene_due.next)
        arrival = self.camera.next_delivery
        if arrival is not None:
            self._next_sense = min(self._next_sense, self.clock.step_at(arrival))

    def _record_truth(self, t: int) -> None:
        world = self.world
        x, y, theta = pose = world.object_pose
        fx, fy = finger = world.finger_position
        self._check(t, pose, finger)
        self.record.truth_object(t, x, y, theta)
        self.record.truth_finger(t, fx, fy)
        contact = world.contact
        if contact.touching != self._touching:
            self._touching = contact.touching
            self.event(t, "contact" if contact.touching else "contact lost")
        slipping = contact.touching and contact.slipping
        if slipping != self._slipping:
            self._slipping = slipping
            self.event(t, "finger slips" if slipping else "finger sticks")

    def _check(self, t: int, pose: tuple[float, float, float], finger: tuple[float, float]) -> None:
        """Stop a diverging run: non-finite state, object off the table, finger sunk into the object."""
        x, y, theta = pose
        if not (
            math.isfinite(x)
            and math.isfinite(y)
            and math.isfinite(theta)
            and math.isfinite(finger[0])
            and math.isfinite(finger[1])
        ):
            raise SimulationError(f"the simulation diverged at t = {t / NS:.3f} s: non-finite state")
        lo, hi = self._table
        if not (lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]):
            raise SimulationError(
                f"the object left the table at t = {t / NS:.3f} s: its centre is at ({x:.3f}, {y:.3f}) m"
            )
        if not self.world.contact.touching:
            return  # the finger can only sink into the object through a contact
        self._penetration_check += 1
        if self._penetration_check % PENETRATION_EVERY:
            return
        finger_O = to_frame(np.asarray(pose), np.asarray(finger))
        gap = float(self.trial.object.shape.closest_boundary_point(finger_O).distance)
        radius = self.trial.robot.finger.radius
        if gap < 0.5 * radius:
            raise SimulationError(
                f"the finger sank {1000 * (radius - gap):.1f} mm into the object at t = {t / NS:.3f} s"
            )

    def _record_scene(self, t: int) -> None:
        world = self.world
        pose = world.object_pose
        finger = world.finger_position
        world.arm.sync()
        arm = [(float(px), float(py)) for px, py in link_points(world.arm.geometry, world.arm.q)]
        frames: dict[str, tuple[float, float, float]] = {"object": pose, "finger": (*finger, 0.0)}
        if self.trial.goal is not None:
            frames["goal"] = self.trial.goal
        angles = link_angles(world.arm.geometry, world.arm.q).tolist()
        for i, (px, py) in enumerate(arm[:-1]):
            frames[f"arm_link_{i}"] = (px, py, angles[i])  # link i starts at joint i
        log = self.record.log
        assert log is not None  # a scene is drawn only for a log that keeps it
        log.write_transforms(t, frames)
        log.write_scene(t, pose, finger, world.contact.force, arm)
