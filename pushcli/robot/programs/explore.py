"""The exploration program: the robot measures weight, table friction and finger friction by acting
on the object (paper Sec. V, Fig. 5, Table I; docs/model.md#friction-and-weight-cancel).

One repetition, all on one face of the object, chosen each time so as to push the object back
towards where it was first seen (re-centring):

1. go around the object to a point in front of the face, and touch the face at the point where the
   line through the object's centre meets it (force above the noise);
2. **table friction**: load the face (fast to most of the break-away force seen before, a first
   pacing push finds it, then slowly) until the object breaks away (``mu_s m g``, the force spike
   of Sec. V), then slide it steadily (``mu_k m g``);
3. **mass**: speed the push up and down again; the force that accelerates the sliding object
   separates its mass from the friction (``F = mu_k m g + m a``);
4. **finger friction** (Fig. 5): press the face with a force that eq. 8, with the break-away force
   just measured and the finger friction seen so far, keeps well inside the static limit surface,
   and move the finger along the face: ``mu_s`` where it slips, ``mu_k`` while it slides. The
   camera checks that the object stayed put (:mod:`pushcli.robot.programs.explore_finger`);
5. back off.

The actions adapt to what they measure. A measurement that fails for want of signal (the force
stayed in the noise, a slide too brief to read, a slip misplaced below the sliding friction, a
finger that did not slip where the press was made safe, an object that moved) repeats the
repetition, up to three attempts, its slides longer each time and, after a finger that did not
slip, its press made safe for more friction. What the physics rules out (too heavy for the arm, too
light and grippy for any press above the noise, a finger too soft to hold a press) ends exploration
with which action failed and why. Each attempt tried again is in the record (``retried``); what
makes the estimates less reliable than their standard errors say is a warning (``warnings``).

It is a :class:`~pushcli.robot.base.RobotStack`: it sees the fingertip sensor, the arm's joints and
camera poses, and knows the object's footprint (from vision, as the paper assumes) and its own arm,
finger and force limit. The program is a generator that yields one fingertip velocity per fingertip
sample; each action is a generator of its own, so the code reads as the robot's script.
"""

from __future__ import annotations

import math
from collections.abc import Generator

import numpy as np
from numpy.typing import NDArray

from pushcli.errors import EstimationError
from pushcli.model._linalg import dot
from pushcli.model.arm import ArmGeometry, reachable
from pushcli.model.shapes import Shape
from pushcli.robot.estimators import (
    breakaway_and_sliding,
    mass_from_acceleration,
    mass_window,
    travel,
)
from pushcli.robot.programs.explore_finger import FingerFriction, scaled
from pushcli.robot.programs.explore_record import ExploreRecord, Face, Failure, PushTrace, Repetition, faces_to_push
from pushcli.robot.programs.program import (
    CLEARANCE,
    CONTACT_SIGMAS,
    TOUCH_SPEED,
    Action,
    ActionError,
    Velocity,
)

Array = NDArray[np.float64]

# The program's settings. Speeds in m/s, forces relative to the measured noise or limits.
CORNER_MARGIN = 0.01  # m between a touched point and the face's corners (docs/model.md#the-push-controllers-constants)
PROBE_SPEED = (0.003, 0.003)  # m/s and m/s^2: the first, pacing push starts slow and speeds up
LOAD_FAST_TIME = 0.2  # s: a load rises this fast to most of the expected break-away force ...
LOAD_SLOW_TIME = 0.35  # s: ... and its last part, at least this long, slowly:
LOAD_SLOW_SHARE = 0.3  # (and at least this share of the expected force)
LOAD_OVERSHOOT = 0.003  # the force overshoots the break-away by k v^2 / (2 a F) (a ~ 0.3 m/s^2)
SLIDES = 0.0007  # m of smoothed travel: the object slides
SLIDE_SPEED = 0.015  # steady sliding (fast enough that the table's kinetic friction reads exactly)
SLIDE_DISTANCE = 0.008  # m of steady sliding, and at least ...
SLIDE_TIME = 0.5  # s (a heavy object leaps ahead as the finger's spring unloads at break-away)
ACCELERATION = (1.5, 0.1)  # m/s^2 and s: the speed-up of the mass push
MASS_PRECISION = 0.05  # a repetition's mass fit must be at least this precise (relative standard error)
ACCELERATION_FORCE = 0.9  # of the finger's force limit: the speed-up stops short of it
DECELERATION = 0.6  # m/s^2: slower than friction brakes the object, so the finger stays on it
# Once the mass and the sliding friction are known, the speed-up is sized to the object:
SPEED_UP_FORCE = 0.5  # N of force to accelerate the object (m a), for a signal well above the noise
SPEED_UP_LIMITS = (1.5, 4.0)  # m/s^2
SLOW_DOWN_SHARE = 0.5  # of the friction's own deceleration (mu_k g), so the finger stays on it
FORCE_SAFETY = 0.95  # of the finger's force limit: a push that needs more is refused, when it lasts
REFUSE_SAMPLES = 12  # ... this many samples in a row (0.1 s) with the object not moving
QUIET = 0.002  # N: a force noise below this is no real sensor's (the change-point costs need some)
ATTEMPTS = 3  # tries of a repetition whose measurement failed (the force in the noise, too brief)


class Explorer(FingerFriction):
    """Explore an object with a planar arm and one fingertip (see the module docstring).

    Parameters
    ----------
    shape : Shape
        The object's footprint (frame O: origin at its centre).
    arm : ArmGeometry
        The robot's own kinematics.
    radius, stiffness, force_limit : float
        The fingertip's radius (m), its Cartesian impedance stiffness (N/m) and the largest force
        it may apply (N).
    period : float
        Time between fingertip samples, and so between commands (s).
    repetitions : int
        How many times the whole sequence runs.
    """

    def __init__(
        self,
        shape: Shape,
        arm: ArmGeometry,
        radius: float,
        stiffness: float,
        force_limit: float,
        period: float,
        repetitions: int = 10,
    ) -> None:
        super().__init__(shape, arm, radius, period)
        self._stiffness, self._force_limit = stiffness, force_limit
        self._repetitions = repetitions
        self.record = ExploreRecord()
        self._last_push: Array | None = None
        self._home: Array | None = None
        self._bound_raise = 1.0  # on the finger friction the press is made safe for
        self._attempt = 1  # of the repetition under way: slides last this many times longer
        self._face: Face | None = None  # the face being explored

    def _warn(self, text: str) -> None:
        """Something that makes the estimates less reliable than their standard errors say."""
        self.record.warnings.append(text)
        self._say(f"warning: {text}")

    def _failed(self, error: ActionError) -> None:
        self.record.failure = Failure(error.action, len(self.record.repetitions), str(error))
        self._say(f"exploration failed: {self.record.failure}")

    def _finished(self) -> None:
        self._say("exploration finished")

    def _run(self) -> Action:
        start = self.now
        yield from self._measure_noise()
        self.record.noise = self.noise
        if self.noise < QUIET:
            self._warn(
                f"the force noise measured at rest is {self.noise:.2g} N, below {QUIET:g} N: a noiseless sensor. "
                "The break-away and slip change points are scored in units of the noise, and with none the "
                "repetitions agree to the last digit while the estimators keep their own small bias (about 2 % "
                "on the finger's static friction in the simulator): the standard errors understate the errors"
            )
        pose = yield from self._look(start)
        self._home = pose.copy()
        for index in range(1, self._repetitions + 1):
            for attempt in range(1, ATTEMPTS + 1):
                self._attempt = attempt
                repetition = Repetition(index)
                self.record.repetitions.append(repetition)
                try:
                    pose = yield from self._repetition(repetition, pose)
                    break
                except ActionError as error:
                    if not error.retry or attempt == ATTEMPTS:
                        raise
                    self.record.repetitions.pop()  # what it measured is not used
                    self.record.retried.append(Failure(error.action, index, str(error)))
                    self._say(f"{error.action}: {error}; repetition {index} again (attempt {attempt + 1}/{ATTEMPTS})")
                    pose = yield from self._recover()

    def _recover(self) -> Generator[Velocity, None, Array]:
        """After a failed measurement: leave the face, let the object rest, and look at it again."""
        if self._face is not None:
            yield from self._back_off(self._face.inward)
        yield from self._hold(0.3)
        return (yield from self._look(self.now))

    def _repetition(self, rep: Repetition, pose: Array) -> Generator[Velocity, None, Array]:
        n = self._repetitions
        face = self._choose_face(pose)
        self._face = face
        rep.face = face.index
        self._say(f"repetition {rep.index}/{n}: face {face.index} (push along {_direction(face.inward)})")
        yield from self._go_around(pose, self._front(face))
        self._say("at the face")
        yield from self._touch(face.point, face.inward)
        yield from self._push(face, rep)
        after = yield from self._press_and_slide(face, rep)
        yield from self._back_off(face.inward)
        return after

    # Actions ----------------------------------------------------------------------------------

    def _choose_face(self, pose: Array) -> Face:
        """The face whose push brings the object back towards where it was first seen."""
        candidates = faces_to_push(self._shape, pose, CORNER_MARGIN + self._radius)
        if not candidates:
            raise ActionError("choose a face", "no face can be pushed through the object's centre away from corners")
        # Push along the object's short side: its long faces stand the finger's press best.
        thin = min(f.depth for f in candidates)
        candidates = [f for f in candidates if f.depth <= 1.25 * thin]
        reach = reachable(self._arm, np.array([self._front(f) for f in candidates]))
        candidates = [f for f, ok in zip(candidates, reach, strict=True) if ok]
        if not candidates:
            x, y = pose[:2]
            raise ActionError("reach", f"the arm cannot reach a face of the object at ({x:.3f}, {y:.3f}) m")
        assert self._home is not None
        back = self._home[:2] - pose[:2]
        if float(np.hypot(*back)) > 0.005:
            want = back / float(np.hypot(*back))
            return max(candidates, key=lambda f: dot(f.inward, want))
        if self._last_push is not None:
            last = self._last_push
            return max(candidates, key=lambda f: -dot(f.inward, last))
        return min(candidates, key=lambda f: float(np.hypot(*(self._front(f) - self._finger))))

    def _front(self, face: Face) -> Array:
        """Where the finger waits in front of a face."""
        return face.point - face.inward * (self._radius + CLEARANCE)

    def _too_heavy(self, force: float) -> ActionError:
        return ActionError(
            "table friction",
            f"the object did not move at {force:.1f} N ({100 * FORCE_SAFETY:.0f} % of the finger's "
            f"{self._force_limit:g} N force limit): too heavy for this arm",
        )

    def _probe(self, face: Face) -> Generator[Velocity, None, float]:
        """Push until the object gives, to learn roughly how hard: the pace of the measured loads.

        Needed while no repetition has kept a break-away force; the object rests again, touched,
        when it returns.
        """
        d = face.inward
        advances: list[float] = []
        peak = 0.0
        refuse = FORCE_SAFETY * self._force_limit
        speed, rise = PROBE_SPEED
        over = 0  # samples in a row above the force the arm may use
        deadline = self._deadline("table friction", 15.0)
        while travel(advances) <= 0.001:
            self._late(deadline, "table friction", "the object's break-away")
            along = dot(self._force, d)
            advances.append(dot(self._finger, d))
            peak = max(peak, along)
            over = over + 1 if along > refuse else 0
            if over >= REFUSE_SAMPLES:
                raise self._too_heavy(along)
            speed += rise * self._period
            yield scaled(d, speed)
        # Let go (back off until the finger feels nothing), let the object settle, and touch it
        # again: the load must start from rest.
        threshold = CONTACT_SIGMAS * self.noise
        deadline = self._deadline("table friction", 5.0)
        while float(np.hypot(*self._force)) > threshold:
            self._late(deadline, "table friction", "letting go after the first push")
            yield scaled(d, -0.03)
        assert self._tip is not None
        yield from self._move(self._tip - d * 0.002, 0.02)
        yield from self._hold(0.3)
        deadline = self._deadline("touch", 3.0)
        while float(np.hypot(*self._force)) <= threshold:
            self._late(deadline, "touch", "contact with the face after the first push")
            yield scaled(d, TOUCH_SPEED)
        self._say(f"probe: the object gave at about {peak:.2f} N")
        return peak

    def _push(self, face: Face, rep: Repetition) -> Action:
        """Load the face until the object breaks away and slide it (table friction), then speed up
        and slow down (mass)."""
        trace, speed = yield from self._table_friction(face, rep)
        yield from self._mass(face, rep, trace, speed)
        self._last_push = face.inward.copy()
        yield from self._hold(0.1)

    def _table_friction(self, face: Face, rep: Repetition) -> Generator[Velocity, None, tuple[PushTrace, float]]:
        """Load the face until the object breaks away, then slide it steadily; return the push's
        trace so far and the finger's speed.

        The load rises fast to most of the break-away force seen before, then slowly: a fast
        load overshoots, the force still rising while the object gets going, by about
        ``k v^2 / (2 a F)`` at finger speed ``v``, stiffness ``k``, break-away force ``F`` and the
        object's first acceleration ``a``; the slow speed keeps that near ``LOAD_OVERSHOOT``.
        """
        d = face.inward
        previous = [r.breakaway.value for r in self.record.repetitions if r.breakaway is not None]
        expected = float(np.median(previous)) if previous else (yield from self._probe(face))
        k = self._stiffness
        fast = float(np.clip(expected / (k * LOAD_FAST_TIME), 0.001, 0.05))
        slow = float(np.clip(math.sqrt(2.0 * LOAD_OVERSHOOT * 0.3 * expected / k), 0.0005, fast))
        slow_from = expected - max(LOAD_SLOW_SHARE * expected, LOAD_SLOW_TIME * k * slow)
        trace = PushTrace(dot(self._finger, d), d)
        refuse = FORCE_SAFETY * self._force_limit
        over = 0
        load_speed = fast
        deadline = self._deadline("table friction", 10.0 + LOAD_FAST_TIME)
        while True:  # load
            self._late(deadline, "table friction", "the object's break-away")
            along, _ = trace.sample(self.now, self._force, self._finger)
            if travel([r[2] for r in trace.rows]) > SLIDES:
                break
            over = over + 1 if along > refuse else 0
            if over >= REFUSE_SAMPLES:  # (a break-away can spike the force for a moment)
                raise self._too_heavy(along)
            if along > slow_from:
                load_speed = slow
            yield scaled(d, load_speed)
        speed = load_speed
        gave = self.now
        deadline = self._deadline("table friction", 5.0)
        while True:  # slide steadily
            self._late(deadline, "table friction", "the steady slide")
            _, advance = trace.sample(self.now, self._force, self._finger)
            if advance > 0.001 + SLIDE_DISTANCE * self._attempt and self.now - gave > SLIDE_TIME * self._attempt:
                break
            speed = min(SLIDE_SPEED, speed + 0.1 * self._period)  # 0.1 m/s^2: no jolt
            yield scaled(d, speed)
        trace.steady = len(trace.rows)
        t, force, advance_ = trace.arrays()
        try:
            breakaway, rep.sliding = breakaway_and_sliding(t, force, advance_, self.noise)
        except EstimationError as exc:
            raise ActionError("table friction", str(exc), retry=True) from None
        rep.holds = breakaway.value
        if load_speed == fast and slow < fast:
            rep.holds = min(breakaway.value, expected)  # the overshooting reading is not the limit
            # It gave before the slow part: the fast load overshoots, so this one is not used.
            self._say(
                f"table friction: the object gave early, during the fast part of the load (at about "
                f"{breakaway.value:.3f} N); its break-away force is not used; sliding {rep.sliding.value:.3f} N"
            )
        else:
            rep.breakaway = breakaway
            self._say(f"table friction: break-away {breakaway.value:.3f} N, sliding {rep.sliding.value:.3f} N")
        return trace, speed

    def _mass(self, face: Face, rep: Repetition, trace: PushTrace, speed: float) -> Action:
        """Speed the sliding object up and slow it down again: its mass from ``F = mu_k m g + m a``."""
        d = face.inward
        assert rep.sliding is not None
        up, down, duration = self._speed_up_profile()
        steps = round(duration / self._period)
        limited = False  # the speed-up stopped at the force limit
        for step in range(steps):  # speed up ...
            along, _ = trace.sample(self.now, self._force, self._finger)
            if along > ACCELERATION_FORCE * self._force_limit:  # stay clear of the force limit
                if step < 3:  # too little speed-up to tell the mass
                    raise ActionError(
                        "mass",
                        f"sliding it takes {rep.sliding.value:.1f} N, too close to the finger's "
                        f"{self._force_limit:g} N force limit to also accelerate it",
                    )
                limited = True
                break
            speed += up * self._period
            yield scaled(d, speed)
        sliding = 0  # rows while the object surely still slides (F = mu_k m g + m a holds)
        while speed > 0.0:  # ... and slow down to a stop
            trace.sample(self.now, self._force, self._finger)
            if speed >= SLIDE_SPEED:
                sliding = len(trace.rows)
            speed = max(0.0, speed - down * self._period)
            yield scaled(d, speed)
        t, force, advance_ = trace.arrays()
        settle = 0.5 * SLIDE_DISTANCE / SLIDE_SPEED
        first, last = mass_window(
            t, force, advance_, trace.steady, sliding, CONTACT_SIGMAS * self.noise, settle, SLIDE_SPEED
        )
        rep.samples["mass"] = np.stack([t[first:last], force[first:last], advance_[first:last]])
        rep.samples["push"] = np.stack([t, force, advance_])
        try:
            rep.mass, _ = mass_from_acceleration(t[first:last], force[first:last], advance_[first:last])
        except EstimationError as exc:
            raise ActionError("mass", str(exc), retry=True) from None
        if rep.mass.std > MASS_PRECISION * rep.mass.value:
            found, rep.mass = rep.mass, None
            why = f" (the finger's {self._force_limit:g} N force limit cut it short)" if limited else ""
            raise ActionError(
                "mass",
                f"the speed-up was too small to tell the mass ({found.value:.3g} +- {found.std:.2g} kg "
                f"from the fit){why}",
                retry=not limited,
            )
        self._say(f"mass: {rep.mass.value:.4f} kg")

    def _speed_up_profile(self) -> tuple[float, float, float]:
        """Acceleration, deceleration (m/s^2) and duration (s) of the mass push.

        The first time, the defaults; then sized by the mass and the sliding friction measured so
        far: an acceleration that needs ``SPEED_UP_FORCE``, a deceleration friction alone exceeds.
        """
        up, duration = ACCELERATION
        masses = [r.mass.value for r in self.record.repetitions if r.mass is not None]
        slides = [r.sliding.value for r in self.record.repetitions if r.sliding is not None and r.mass is not None]
        if not masses or not slides:
            return up, DECELERATION, duration
        mass = float(np.median(masses))
        friction_deceleration = float(np.median(slides)) / mass  # mu_k g
        up = float(np.clip(SPEED_UP_FORCE / mass, *SPEED_UP_LIMITS))
        down = float(np.clip(SLOW_DOWN_SHARE * friction_deceleration, DECELERATION, SPEED_UP_LIMITS[1]))
        return up, down, duration


def _direction(v: Array) -> str:
    return f"({v[0]:+.2f}, {v[1]:+.2f})"
