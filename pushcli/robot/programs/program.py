"""A robot program: a :class:`~pushcli.robot.base.RobotStack` written as a script of actions.

The program is a generator that yields one fingertip velocity per fingertip sample; each action
(move, go around the object, touch a face, ...) is a generator of its own, so a task reads as the
robot's script. An action that cannot do its job raises :class:`ActionError`; the program ends
there and says which action failed and why.

The program sees what the robot sees: the fingertip sensor, the arm's joints and camera poses of the
object; it knows the object's footprint (from vision, as the paper assumes) and its own arm and
finger. The exploration program and the pushing program build on the actions here.
"""

from __future__ import annotations

import math
from collections.abc import Generator

import numpy as np
from numpy.typing import NDArray

from pushcli.model._linalg import dot
from pushcli.model.arm import ArmGeometry, fingertip, reachable
from pushcli.model.se2 import to_frame, wrap_angle
from pushcli.model.shapes import Shape
from pushcli.streams import NS, FingerCommand, Fingertip, JointState, Output, Pose2D

Array = NDArray[np.float64]
Velocity = tuple[float, float]
Action = Generator[Velocity, None, None]

NOISE_TIME = 0.5  # s at rest at the start: the force sensor's noise level is measured
LOOK_FRAMES = 8  # camera poses averaged to locate the resting object
CLEARANCE = 0.02  # m between the finger and the object when moving around it
TRAVEL_SPEED = 0.7  # m/s, going around the object
APPROACH_SPEED = 0.12  # m/s towards a face, until it is near
TOUCH_SPEED = 0.01  # m/s for the last millimetres, until the force rises
TOUCH_GAP = 0.002  # m: where the slow touch starts, by the camera
TOUCH_OVERSHOOT = 0.001  # m the approach may carry the finger past TOUCH_GAP in one command
CONTACT_SIGMAS = 5.0  # contact: a force above this many noise deviations


class ActionError(Exception):
    """An action could not do its job: ``action`` names it, the message says why. ``retry``: the
    measurement failed, not the physics (the force stayed in the noise, a slide was too brief), so
    the task may try the action again."""

    def __init__(self, action: str, reason: str, retry: bool = False) -> None:
        super().__init__(reason)
        self.action, self.retry = action, retry


class ArmProgram:
    """The common part of robot programs: the stream plumbing and the motions every task needs.

    Parameters
    ----------
    shape : Shape
        The object's footprint (frame O: origin at its centre).
    arm : ArmGeometry
        The robot's own kinematics.
    radius : float
        The fingertip's radius (m).
    period : float
        Time between fingertip samples, and so between commands (s).
    """

    def __init__(self, shape: Shape, arm: ArmGeometry, radius: float, period: float) -> None:
        self._shape, self._arm, self._radius, self._period = shape, arm, radius, period
        self.events: list[tuple[int, str]] = []
        self.outputs: list[Output] = []  # published since the last pop_outputs
        self.noise = math.nan  # N, the force sensor's noise as measured at rest
        self.now = 0.0  # s, time of the latest fingertip sample
        self._t = 0  # ns
        self._tip: Array | None = None  # the arm's tip (the finger's commanded point)
        self._finger = np.zeros(2)  # measured fingertip centre
        self._force = np.zeros(2)  # measured force on what the finger touches: the mean since the last command
        self._force_sum = [0.0, 0.0, 0]  # fx, fy summed over the samples since the last command, and their count
        self._poses: list[tuple[float, float, float, float]] = []  # capture time s, x, y, theta
        self._program = self._run()
        self._done = False

    # What a task defines ------------------------------------------------------------------------

    def _run(self) -> Action:
        """The task's script."""
        raise NotImplementedError

    def _failed(self, error: ActionError) -> None:
        """Record that an action failed (the program has ended)."""
        self._say(f"{error.action}: {error}")

    def _finished(self) -> None:
        """The script has run to its end."""

    # RobotStack -------------------------------------------------------------------------------

    @property
    def done(self) -> bool:
        """The program has finished, or stopped at a failed action."""
        return self._done

    def on_fingertip(self, msg: Fingertip) -> None:
        """The fingertip's measured position and force."""
        self.now = msg.t / NS
        self._finger = np.array([msg.x, msg.y])
        # The force acted on is the mean over the samples since the last command: one sample when
        # the program commands at the sensor's rate; a slower program (a 10 Hz controller) reads
        # its whole period, not one sample's noise.
        total = self._force_sum
        total[0], total[1], total[2] = total[0] + msg.fx, total[1] + msg.fy, total[2] + 1
        self._force = np.array([total[0] / total[2], total[1] / total[2]])

    def on_camera(self, msg: Pose2D) -> None:
        """A camera pose of the object."""
        self._poses.append((msg.t / NS, msg.x, msg.y, msg.theta))

    def on_joints(self, msg: JointState) -> None:
        """Where the arm's tip is."""
        self._tip = fingertip(self._arm, msg.q)

    def command(self, t: int) -> FingerCommand:
        """The next fingertip velocity of the program."""
        self._t = t
        self._force_sum = [0.0, 0.0, 0]
        if self._done or self._tip is None:
            return FingerCommand(t, 0.0, 0.0)
        try:
            vx, vy = next(self._program)
        except StopIteration:
            self._done = True
            self._finished()
            return FingerCommand(t, 0.0, 0.0)
        except ActionError as failed:
            self._done = True
            self._failed(failed)
            return FingerCommand(t, 0.0, 0.0)
        return FingerCommand(t, float(vx), float(vy))

    def pop_events(self) -> list[tuple[int, str]]:
        """Events since the last call: (time ns, text)."""
        events, self.events = self.events, []
        return events

    def pop_outputs(self) -> list[Output]:
        """Messages published since the last call."""
        outputs, self.outputs = self.outputs, []
        return outputs

    def _say(self, text: str) -> None:
        self.events.append((self._t, text))

    # Actions ----------------------------------------------------------------------------------

    def _hold(self, seconds: float) -> Action:
        for _ in range(max(1, round(seconds / self._period))):
            yield (0.0, 0.0)

    def _measure_noise(self) -> Action:
        """Stay still, not touching anything: the spread of the measured force is its noise."""
        samples = []
        for _ in range(max(10, round(NOISE_TIME / self._period))):
            samples.append(self._force.copy())
            yield (0.0, 0.0)
        forces = np.asarray(samples)
        self.noise = max(float(forces.std(axis=0, ddof=1).mean()), 1e-4)
        resting = float(np.hypot(*forces.mean(axis=0)))
        if resting > max(0.05, 3.0 * self.noise):  # a free finger reads zero on average
            raise ActionError(
                "start",
                f"the finger already feels {resting:.2f} N before moving: it touches something (the object?)",
            )
        self._say(f"force noise {self.noise:.3g} N (std, at rest)")

    def _look(self, since: float) -> Generator[Velocity, None, Array]:
        """Wait for camera poses of the resting object (captured since ``since``) and average them."""
        waited = 0.0
        while sum(p[0] >= since for p in self._poses) < LOOK_FRAMES:
            if waited > 5.0:
                raise ActionError("look", f"fewer than {LOOK_FRAMES} camera poses of the object arrive in 5 s")
            waited += self._period
            yield (0.0, 0.0)
        return self._mean_pose(since, math.inf)

    def _mean_pose(self, start: float, end: float) -> Array:
        rows = np.array([p[1:] for p in self._poses if start <= p[0] <= end]).reshape(-1, 3)
        if len(rows) == 0:
            raise ActionError("look", f"no camera pose of the object captured after t = {start:.2f} s")
        theta = float(np.angle(np.exp(1j * rows[:, 2]).mean()))
        return np.array([rows[:, 0].mean(), rows[:, 1].mean(), theta])

    def _deadline(self, action: str, seconds: float) -> float:
        """When ``action``, which should take at most ``seconds``, has failed (see :meth:`_late`)."""
        return self.now + seconds

    def _late(self, deadline: float, action: str, what: str) -> None:
        if self.now > deadline:
            raise ActionError(action, f"{what} did not happen in time (the arm may be stuck at its limits)")

    def _move(self, target: Array, speed: float) -> Action:
        """Move the arm's tip straight to a point (the finger follows on its spring)."""
        assert self._tip is not None
        deadline = self._deadline("move", 2.0 + 3.0 * float(np.hypot(*(target - self._tip))) / speed)
        while True:
            assert self._tip is not None
            d = target - self._tip
            distance = float(np.hypot(*d))
            if distance < 5e-4:
                return
            self._late(deadline, "move", f"reaching ({target[0]:.3f}, {target[1]:.3f}) m")
            v = d / distance * min(speed, distance / (2.0 * self._period))
            yield (float(v[0]), float(v[1]))

    def _go_around(self, pose: Array, goal: Array) -> Action:
        """Go to ``goal`` (a point near the object), around the object at ``pose`` if it is in the
        way, staying in reach."""
        route = self._route(pose, goal)
        if route is None:
            raise ActionError("reach", "the arm cannot go around the object to the face it must push")
        for point in route:
            yield from self._move(point, TRAVEL_SPEED)

    def _route(self, pose: Array, goal: Array) -> Array | None:
        """Waypoints from the finger to ``goal`` that keep clear of the object at ``pose`` and in the
        arm's reach: straight if the way is clear, else along a circle round the object, either way
        round; None if there is no such route."""
        centre = pose[:2]
        safe = self._shape.radius + self._radius + CLEARANCE
        start = self._finger.copy()
        # Straight there if the way keeps clear of the object (the finger's radius and half the
        # clearance from every face, checked every 2 mm).
        steps = max(2, math.ceil(float(np.hypot(*(goal - start))) / 0.002))
        way = start + (goal - start) * np.linspace(0.0, 1.0, steps)[:, None]
        clear = self._shape.closest_boundary_point(to_frame(pose, way)).distance
        if bool(np.all(clear > self._radius + 0.5 * CLEARANCE)):
            return np.asarray([goal])
        a0 = math.atan2(*(start - centre)[::-1])
        a1 = math.atan2(*(goal - centre)[::-1])
        turn = float(wrap_angle(a1 - a0))
        routes = []
        for sweep in (turn, turn - math.copysign(2.0 * math.pi, turn)):
            steps = max(1, math.ceil(abs(sweep) / math.radians(30.0)))
            outer = safe / math.cos(0.5 * abs(sweep) / steps)  # chords stay outside the safe circle
            angles = a0 + sweep * np.arange(steps + 1) / steps
            points = centre + outer * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
            routes.append(np.vstack([points, goal]))
        for route in routes:
            if reachable(self._arm, route).all():
                return route
        return None

    def _touch(self, point: Array, inward: Array, beyond: float = 0.02) -> Action:
        """Approach a face (``point`` on it, ``inward`` its normal into the object, table frame, by
        the camera) along the normal until the force rises above the noise, at most ``beyond`` (m)
        past where the camera sees the face."""
        threshold = CONTACT_SIGMAS * self.noise
        surface = dot(point, inward)  # the face, by the camera, along the push
        start = dot(self._finger, inward)
        deadline = self._deadline("touch", 3.0 + (CLEARANCE + beyond) / TOUCH_SPEED)
        while float(np.hypot(*self._force)) <= threshold:
            self._late(deadline, "touch", "contact with the face")
            gap = surface - dot(self._finger, inward) - self._radius
            if dot(self._finger, inward) - start > CLEARANCE + beyond:
                raise ActionError(
                    "touch",
                    f"no contact: the force never rose above the noise ({threshold:.2g} N) within "
                    f"{1000 * beyond:.0f} mm past where the camera sees the face",
                    retry=True,
                )
            speed = APPROACH_SPEED if gap > TOUCH_GAP else TOUCH_SPEED
            if gap > TOUCH_GAP and (gap - TOUCH_GAP + TOUCH_OVERSHOOT) < APPROACH_SPEED * self._period:
                # A long command period (a 10 Hz controller) would carry the finger far past where
                # the slow touch starts, into a light object; at most TOUCH_OVERSHOOT past it (what
                # one 120 Hz sample at APPROACH_SPEED does).
                speed = (gap - TOUCH_GAP + TOUCH_OVERSHOOT) / self._period
            v = inward * speed
            yield (float(v[0]), float(v[1]))
        self._say(f"touch: contact, force {float(np.hypot(*self._force)):.3f} N")

    def _back_off(self, inward: Array, distance: float = CLEARANCE) -> Action:
        """Leave a face along its normal (``inward``, into the object)."""
        yield from self._move(self._tip - inward * distance if self._tip is not None else self._finger, 0.2)
