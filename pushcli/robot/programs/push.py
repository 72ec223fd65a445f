"""The pushing program: push an object to a goal pose with one fingertip (paper Sec. VII).

1. measure the force sensor's noise at rest and locate the object with the camera;
2. choose the pushing point (Fig. 7, :mod:`~pushcli.robot.control.pushing_point`), go around the
   object to a point in front of it without touching it, and touch the face slowly along its normal
   until the force rises above the noise;
3. **start** (the paper's eq. 8 check): push on along the pushing axis until the measured force
   brings eq. 8's ratio (static coefficients, the believed object) near 1, the object starts to
   slide; a force far beyond what the belief predicts, with nothing moving, means the finger is not
   on the object it believes;
4. **push**: the feedback law (eq. 23, :class:`~pushcli.robot.control.law.PaperLaw`, or a trial's
   ``controller.law``) at every fingertip sample, on the state of the predictor (the fused filter:
   the camera and the model between), until the goal is reached or falls behind the pushing face (Fig. 10a);
5. **recovery**: when the push ends off the goal, contact is lost (a poke, a slip), or the contact
   has slid to a corner, back off and approach again from a new pushing point, at most
   ``reapproaches`` times.

It is a :class:`~pushcli.robot.base.RobotStack`: it sees the sensor streams only, and believes the
object model it is given (nominal or explored), never the truth.
"""

from __future__ import annotations

import math
from collections.abc import Generator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from pushcli.errors import GeometryError
from pushcli.model._ops import ScalarOps
from pushcli.model.arm import ArmGeometry, faces_reachable, reachable
from pushcli.model.limit_surface import start_stop_ratio
from pushcli.model.params import ObjectModel
from pushcli.model.se2 import rotate, rotate_xy, transform_points, wrap_angle
from pushcli.model.shapes import Closest, closest_face
from pushcli.robot.base import Gains, Predictor
from pushcli.robot.control.law import CONE_SHARE, Command, PushLaw
from pushcli.robot.control.pushing_point import corner_limits, pushing_point
from pushcli.robot.programs.program import CLEARANCE, CONTACT_SIGMAS, Action, ActionError, ArmProgram, Velocity
from pushcli.streams import ControlCommand, FingerCommand, Fingertip, Pose2D

Array = NDArray[np.float64]

START_RATIO = 0.7  # eq. 8 ratio (static) at which the object is about to slide: control starts
START_SPEED = 0.5  # of v_ref, while loading the face before control starts
START_TIME = 4.0  # s the load may take, and longer while the force keeps rising (by 5 % of the break-away per s)
START_FORCE = 3.0  # the belief is wrong (or it is not the object) when the force passes this x the expected break-away
LOST_TIME = 0.15  # s of force below the contact threshold: contact is lost
CORNER_SLACK = 0.003  # m beyond the corner limit that the contact may slide before the push is redone
SETTLE_TIME = 0.3  # s after backing off before the object's pose is read again
LEAD = 0.5  # share of the turn still to make that the pushing line is turned by (see pushing_point)
SEARCH_SIGMAS = 3.0  # the touch searches, and contact is believed, this many position deviations farther
DETOUR_NEAR = 0.015  # m: closer than this to the goal but turned, the object is pushed past the goal first ...
DETOUR = 0.03  # m: ... by this much
ALTERNATIVES = (0.0, 0.4, -0.4, 0.8, -0.8, 1.2, -1.2)  # rad: further turns of the line, when out of reach


@dataclass(frozen=True)
class Tolerance:
    """When the robot believes it is at the goal: position (m) and angle (rad) by its estimate."""

    position: float
    angle: float


@dataclass
class PushRecord:
    """What the program did: its outcome and each push."""

    outcome: str = ""  # why it ended
    reached: bool = False  # it believes the object is at the goal
    reached_at: float | None = None  # s, when it believed so
    approaches: int = 0  # approaches to a pushing point (1 without recovery)
    contact_losses: int = 0
    pushes: list[str] = field(default_factory=list)  # how each push ended


class Pusher(ArmProgram):
    """Push an object to a goal pose (see the module docstring).

    Parameters
    ----------
    model : ObjectModel
        The believed object (its footprint as the camera sees it; mass and friction believed).
    predictor : Predictor
        The state estimator, fed by this program with every message.
    arm : ArmGeometry
        The robot's kinematics.
    radius, force_limit : float
        Fingertip radius (m) and the largest force it may apply (N).
    period : float
        Time between fingertip samples (s).
    goal : array_like, shape (3,)
        The goal pose, table frame.
    gains : Gains
        The controller's settings.
    reapproaches : int
        How many times the program may approach again after the first push.
    tolerance : Tolerance
        When the object is at the goal, by the estimate.
    law : PushLaw
        The pushing phase's feedback law (:class:`~pushcli.robot.control.law.PaperLaw`: eq. 23).
    """

    def __init__(
        self,
        model: ObjectModel,
        predictor: Predictor,
        arm: ArmGeometry,
        radius: float,
        force_limit: float,
        period: float,
        goal: tuple[float, float, float],
        gains: Gains,
        reapproaches: int,
        tolerance: Tolerance,
        law: PushLaw,
    ) -> None:
        super().__init__(model.shape, arm, radius, period)
        self.model, self.predictor = model, predictor
        self._force_limit = force_limit
        self.goal = np.asarray(goal, dtype=float)
        self.gains, self._reapproaches, self._tolerance = gains, reapproaches, tolerance
        self.law = law
        self._cone = CONE_SHARE * model.finger.static  # the contacts pushed through the centre keep inside
        self._corners: dict[int, tuple[float, float]] = {}
        self.record = PushRecord()
        self.phase = "start"
        self.last: Command | None = None  # the controller's latest output

    # Messages go to the predictor too ------------------------------------------------------------

    def on_fingertip(self, msg: Fingertip) -> None:
        """The fingertip's measured position and force, to the program and the predictor (which
        publishes its prediction)."""
        super().on_fingertip(msg)
        self.predictor.on_fingertip(msg)
        self.outputs.extend(self.predictor.outputs(msg.t))

    def command(self, t: int) -> FingerCommand:
        """The program's command, published with the controller's ``v_for`` and ``v_lat`` while it
        pushes (else 0) and the program's phase."""
        command = super().command(t)
        last = self.last if self.phase == "push" else None
        v_for, v_lat = (last.v_for, last.v_lat) if last is not None else (0.0, 0.0)
        self.outputs.append(ControlCommand(t, command.vx, command.vy, v_for, v_lat, self.phase))
        return command

    def on_camera(self, msg: Pose2D) -> None:
        """A camera pose, to the program and the predictor."""
        super().on_camera(msg)
        self.predictor.on_camera(msg)

    def _failed(self, error: ActionError) -> None:
        self.record.outcome = f"{error.action}: {error}"
        self.phase = "failed"
        self._say(f"push failed: {self.record.outcome}")

    def _finished(self) -> None:
        self.phase = "done"

    # The program ------------------------------------------------------------------------------

    def _estimate(self) -> Array:
        estimate = self.predictor.estimate
        if estimate is None:
            raise ActionError("look", "the predictor has no pose of the object (no camera pose arrived)")
        return np.asarray(estimate, dtype=float)

    def _errors(self, pose: Array) -> tuple[float, float]:
        return float(np.hypot(*(pose[:2] - self.goal[:2]))), abs(float(wrap_angle(pose[2] - self.goal[2])))

    def _run(self) -> Action:
        start = self.now
        self.phase = "look"
        yield from self._measure_noise()
        yield from self._look(start)
        while True:
            pose = self._estimate()
            distance, angle = self._errors(pose)
            if distance <= self._tolerance.position and angle <= self._tolerance.angle:
                self.record.reached, self.record.reached_at = True, self.now
                self.record.outcome = f"at the goal: {1000 * distance:.1f} mm, {math.degrees(angle):.1f} deg (estimate)"
                self._say(self.record.outcome)
                return
            if self.record.approaches > self._reapproaches:
                raise ActionError(
                    "push",
                    f"still {1000 * distance:.1f} mm, {math.degrees(angle):.1f} deg from the goal after "
                    f"{self.record.approaches} approaches",
                )
            self.record.approaches += 1
            target = self.goal
            if distance < DETOUR_NEAR and angle > self._tolerance.angle:
                # At the goal but turned: a push cannot turn the object without moving it, so push
                # it past the goal while turning it, then back.
                target = self._detour()
                self._say(
                    f"at the goal's position but {math.degrees(angle):.1f} deg off: first to "
                    f"({target[0]:.3f}, {target[1]:.3f}) m, {1000 * DETOUR:.0f} mm past it, turning"
                )
            try:
                ended = yield from self._attempt(pose, target)
            except ActionError as failed:
                if failed.action not in ("touch", "start"):
                    raise
                # The object is not where the estimate put it (a noisy camera, a poke): look again.
                ended = f"{failed.action} failed: {failed}"
                self._say(f"approach {self.record.approaches}: {ended}")
            self.record.pushes.append(ended)
            self.phase = "back off"
            yield from self._back_off_from_object()
            yield from self._hold(SETTLE_TIME)

    def _detour(self) -> Array:
        """A pose ``DETOUR`` from the goal, at the goal's orientation, where the arm reaches every face."""
        for k in range(12):
            heading = float(self.goal[2]) + k * math.pi / 6.0
            target: Array = self.goal + np.array([DETOUR * math.cos(heading), DETOUR * math.sin(heading), 0.0])
            if faces_reachable(self._arm, self._shape, target, self._radius):
                return target
        return self.goal

    def _attempt(self, pose: Array, goal: Array) -> Generator[Velocity, None, str]:
        """One approach and push towards ``goal``; returns how the push ended."""
        # The pushing point of Fig. 7 or, when the arm cannot get there, the nearest alternative.
        for offset in ALTERNATIVES:
            try:
                point = pushing_point(self._shape, pose, goal, LEAD, self._cone, offset)
            except GeometryError as exc:
                raise ActionError("pushing point", str(exc)) from None
            point_T = transform_points(pose, point.point)
            inward_T = rotate(float(pose[2]), point.inward)
            front = point_T - inward_T * (self._radius + CLEARANCE)
            if bool(reachable(self._arm, np.array([front, point_T])).all()) and self._route(pose, front) is not None:
                break
        else:
            x, y = pose[:2]
            raise ActionError("reach", f"the arm cannot reach a face to push of the object at ({x:.3f}, {y:.3f}) m")
        if offset:
            self._say(f"the arm cannot reach the pushing point: the line turned by {math.degrees(offset):+.0f} deg")
        n = self.record.approaches
        self._say(
            f"approach {n}: face {point.face}, contact at "
            f"({point.point[0]:+.3f}, {point.point[1]:+.3f}) m (object frame)"
        )
        self.phase = "approach"
        yield from self._go_around(pose, front)
        self.phase = "touch"
        yield from self._touch(point_T, inward_T, 0.02 + SEARCH_SIGMAS * self._uncertainty())
        self.phase = "start"
        yield from self._start()
        self.phase = "push"
        ended = yield from self._push(goal)
        self._say(f"push {n} ended: {ended}")
        return ended

    def _start(self) -> Action:
        """Load the face along the pushing axis until eq. 8 says the object slides (the paper's check
        that the finger is on the object it believes)."""
        expected = self.model.f_max()  # N, a centre push's break-away force, for the messages
        # The finger's spring loads the face as fast as it can: the load may take as long as it keeps
        # rising (a heavy object); it has failed when it stops rising with nothing moving.
        deadline, last = self._deadline("start", START_TIME), 0.0
        while True:
            pose = self._estimate()
            where = self._contact(pose)
            if where is None:
                raise ActionError("start", "the finger lost the face before the object started to slide")
            c = np.array([where.x, where.y])
            force_O = rotate(-float(pose[2]), self._force)
            ratio = float(start_stop_ratio(force_O, c, self.model.f_max(), self.model.m_max()))
            if ratio >= START_RATIO:
                self._say(f"start: eq. 8 ratio {ratio:.2f} at {float(np.hypot(*self._force)):.2f} N: the object slides")
                return
            force = float(np.hypot(*self._force))
            if self.now > deadline and force - last > 0.05 * expected:
                deadline, last = self._deadline("start", 1.0), force
            if force > min(START_FORCE * expected, 0.95 * self._force_limit) or self.now > deadline:
                raise ActionError(
                    "start",
                    f"the object does not slide at {force:.2f} N (eq. 8 ratio {ratio:.2f}; the belief expects "
                    f"about {expected:.2f} N): not the object the robot believes it pushes",
                )
            axis = rotate(float(pose[2]), -c / float(np.hypot(*c)))
            v = axis * START_SPEED * self.gains.speed
            yield (float(v[0]), float(v[1]))

    def _uncertainty(self) -> float:
        """The estimate's position uncertainty (m, the larger axis' standard deviation); 0 for a
        predictor that reports none."""
        return self.predictor.position_std

    def _contact(self, pose: Array, uncertainty: float | None = None) -> Closest | None:
        """Where the finger touches the object by the estimate (the boundary point in frame O, the
        face, its outward normal); None when the finger is clearly off the object."""
        x, y, theta = pose.tolist()
        fx, fy = self._finger.tolist()
        c, s = math.cos(theta), math.sin(theta)
        px, py = rotate_xy(c, -s, fx - x, fy - y)
        where = closest_face(ScalarOps, self._shape.face_table, px, py)
        spread = self._uncertainty() if uncertainty is None else uncertainty
        if where.distance - self._radius > 0.01 + SEARCH_SIGMAS * spread:
            return None
        return where

    def _corner_limits(self, face: int) -> tuple[float, float]:
        """:func:`corner_limits` of a face with the controller's cone, once per face."""
        if face not in self._corners:
            self._corners[face] = corner_limits(self._shape, face, self._cone)
        return self._corners[face]

    def _push(self, goal: Array) -> Generator[Velocity, None, str]:
        """Eq. 23 until the goal, or until contact is lost or slides to a corner."""
        threshold = CONTACT_SIGMAS * self.noise
        quiet = 0
        deadline = self._deadline(
            "push", 10.0 + 4.0 * float(np.hypot(*(self._estimate()[:2] - goal[:2]))) / self.gains.speed
        )
        while True:
            pose = self._estimate()
            fx, fy = self._force.tolist()
            quiet = quiet + 1 if math.sqrt(fx * fx + fy * fy) < threshold else 0
            uncertainty = self._uncertainty()
            where = self._contact(pose, uncertainty)
            if quiet * self._period >= LOST_TIME or where is None:
                self.record.contact_losses += 1
                self.last = None
                return "contact lost"
            lo, hi = self._corner_limits(where.face)
            along = where.along * math.sqrt(self._shape.face_table[where.face].length2)  # m from the start corner
            slack = CORNER_SLACK + 2.0 * uncertainty  # the estimate's own error moves the contact
            if along < lo - slack or along > hi + slack:
                self.last = None
                return "the contact slid towards a corner"
            contact, normal = (where.x, where.y), (where.nx, where.ny)
            x, y, theta = pose.tolist()
            command = self.law.command((x, y, theta), (float(goal[0]), float(goal[1]), float(goal[2])), contact, normal)
            self.last = command
            if command.stop is not None:
                self.last = None
                return command.stop
            if self.now > deadline:
                return "out of time for this push"
            yield (float(command.velocity[0]), float(command.velocity[1]))

    def _back_off_from_object(self) -> Action:
        """Leave the object: away from it along the touched face's normal, by the estimate."""
        pose = self._estimate()
        where = self._contact(pose)
        if where is None:
            return
        yield from self._back_off(rotate(float(pose[2]), -np.array([where.nx, where.ny])))
