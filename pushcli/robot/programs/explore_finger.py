"""Exploration's finger friction (paper Fig. 5): press a face and move the finger along it until it
slips and slides; ``mu_s`` where it slips, ``mu_k`` while it slides.

The press is planned so that the object stays put (eq. 8 with the break-away force measured before,
the finger friction seen so far), the finger is stopped if the force ratio passes what the press
was made safe for, and the press is checked to have been held (a finger too soft for it makes the
force into the face swing). The camera checks that the object did not move. Part of
:class:`~pushcli.robot.programs.explore.Explorer`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator

import numpy as np
from numpy.typing import NDArray

from pushcli.errors import EstimationError
from pushcli.model._linalg import dot, matvec
from pushcli.model.se2 import rotate
from pushcli.robot.estimators import finger_friction, force_ratio, resting_motion, travel
from pushcli.robot.programs.explore_record import ExploreRecord, Face, Repetition
from pushcli.robot.programs.program import CONTACT_SIGMAS, ActionError, ArmProgram, Velocity

Array = NDArray[np.float64]

PRESS_RATIO = 0.6  # eq. 8 value the finger press may reach with the worst finger friction
FINGER_MU_FIRST = 1.2  # the finger friction the press is made safe for, before any is measured
FINGER_MU_MARGIN = 2.0  # once measured: the press is made safe for this many times the largest seen
PRESS_SIGMAS = 4.0  # the press must be at least this many force noise deviations; where the safe one
PRESS_RATIO_MAX = 0.9  # is weaker, this press may take eq. 8 to this (the camera checks the object) ...
FINGER_MU_LEAST = 1.25  # once measured, the press is made safe for at least this many times the largest seen
FLOOR_SHARE = 0.8  # ... and a press at the floor for at least this share of the friction planned (a press
# safe for much less reads no friction: light-slippery's read +20 % at half)
BOUND_RAISE = 1.5  # the finger did not slip at the bound: the next attempt's bound is this much higher
RATIO_WINDOW = 12  # samples of the force ratio the test "did not slip at the bound" averages
PRESS_HELD = 0.1  # of the press (or the noise, if more): the force into the face may swing this much (std)
PRESS_TIME = 0.08  # s: time constant of the pressing-force control
SLIP_RATE = 1.5  # 1/s: while the finger sticks, the force along the face rises by this x the press ...
SLIP_RAMP_TIME = 1.1  # s: ... or, once a finger friction is known, it takes this long to reach it
SLIDE_ALONG_SPEED = 0.008  # along the face once the finger slips
SLIP_TIME = 0.4  # s of sliding at least, once the slip is seen
SLIP_TRAVEL = 0.0025  # m the finger slides along the face
MOVED_SIGMAS = 4.5  # the object moved during the finger slide if the camera saw this much more than its noise
MOVED_FLOOR = 0.002  # m: ... and at least this


class FingerFriction(ArmProgram):
    """The finger-friction action of the exploration program (its state is the program's)."""

    record: ExploreRecord
    _stiffness: float
    _bound_raise: float  # on the finger friction the press is made safe for
    _attempt: int  # of the repetition under way: slides last this many times longer

    def _press_plan(self, face: Face) -> tuple[float, float, bool]:
        """How hard to press, and the finger friction that press is made safe for; and whether that
        friction is the most a press above the noise allows (it cannot be raised).

        The friction: 1.2 before any is measured, then twice the largest seen up to 1.2 but at least
        ``FINGER_MU_LEAST`` times it (after a finger that did not slip at it, higher still). The
        press keeps eq. 8 at ``PRESS_RATIO`` in the worst case, with the object's break-away force
        (the median seen: one misread repetition does not set it). Where that press is a little too
        weak to read against the noise, the press is the weakest that reads (``PRESS_SIGMAS``
        deviations), made safe at ``PRESS_RATIO_MAX`` for as much friction as it can be, if that is
        at least ``FLOOR_SHARE`` of the friction planned.
        """
        seen = [r.finger_static.value for r in self.record.repetitions if r.finger_static is not None]
        largest = max(seen) if seen else math.nan
        first = max(min(FINGER_MU_FIRST, FINGER_MU_MARGIN * largest), FINGER_MU_LEAST * largest) if seen else None
        bound = (FINGER_MU_FIRST if first is None else first) * self._bound_raise
        holds = float(np.median([r.holds for r in self.record.repetitions if math.isfinite(r.holds)]))
        reach = 0.002 + SLIP_TRAVEL + SLIP_TIME * self._attempt * SLIDE_ALONG_SPEED  # as far as the slide goes
        press = face.safe_press(self._shape, holds, bound, reach, PRESS_RATIO)
        floor = PRESS_SIGMAS * self.noise
        if press >= floor:
            return press, bound, False
        most = face.safe_friction(self._shape, holds, floor, reach, PRESS_RATIO_MAX)
        least = FLOOR_SHARE * bound
        if most < least:
            raise ActionError(
                "finger friction",
                f"the safe press ({press:.3f} N) is too weak against the force noise ({self.noise:.3g} N): "
                f"a press that reads above it ({floor:.3f} N) keeps the object put only for a finger friction "
                f"up to {most:.2f}",
            )
        return floor, min(bound, most), most < bound

    def _swing(self, normal: Array) -> float:
        """How much the force into the face varied (std, N) beyond the noise."""
        return math.sqrt(max(float(np.var(normal)) - self.noise**2, 0.0)) if len(normal) > 1 else 0.0

    def _held(self, press: float) -> float:
        """The most the force into the face may swing (std, N) with the press held."""
        return max(PRESS_HELD * press, self.noise)

    def _too_soft(self, swing: float, press: float) -> str:
        return (
            f"the force into the face swung by {swing:.3f} N ({100 * swing / press:.0f} % of the {press:.3f} N "
            f"press) beyond the noise; a finger of {self._stiffness:g} N/m is too soft for this press"
        )

    def _press_and_slide(self, face: Face, rep: Repetition) -> Generator[Velocity, None, Array]:
        """Press the face and move the finger along it until it slips and slides (Fig. 5); return the
        object's pose the camera saw meanwhile."""
        press, mu_bound, at_most = self._press_plan(face)
        rep.press = press
        d = face.inward
        s = face.along if rep.index % 2 else -face.along  # alternate, so the finger stays central
        gain = 1.0 / (self._stiffness * PRESS_TIME)

        def pressing() -> float:
            normal = dot(self._force, d)
            return float(np.clip(gain * (press - normal), -0.01, 0.01))

        begin = self.now
        normals: list[float] = []
        # Settled: the last ten readings average within 10 % of the press (or their noise).
        band = max(0.1 * press, 3.0 * self.noise / math.sqrt(10.0))
        while len(normals) < 10 or abs(sum(normals[-10:]) / 10.0 - press) > band:  # press
            normals.append(dot(self._force, d))
            if self.now - begin > 2.0:
                swing = self._swing(np.asarray(normals[-60:]))
                soft = f": {self._too_soft(swing, press)}" if swing > self._held(press) else ""
                raise ActionError(
                    "finger friction", f"the press did not settle at {press:.3f} N in 2 s{soft}", retry=True
                )
            yield scaled(d, pressing())
        raw = yield from self._slide_along(d, s, press, (mu_bound, at_most), pressing, begin)
        return self._finger_friction(face, rep, raw, begin)

    def _slide_along(
        self,
        d: Array,
        s: Array,
        press: float,
        bound: tuple[float, bool],
        pressing: Callable[[], float],
        begin: float,
    ) -> Generator[Velocity, None, list[tuple[float, float, float, float, float]]]:
        """Move the finger along the face (``s``) while pressing it: it sticks, then slips and slides.
        Return the samples (t, force x y, finger x y).

        ``bound``: the finger friction the press is safe for, and whether it is the most any press
        above the noise allows. Where the force ratio passes it (beyond its noise) without a slip,
        the finger stops: the next attempt is made safe for more, unless no more is allowed.
        """
        mu_bound, at_most = bound
        # The ratio's noise, averaged over the window: both forces' noise, the press's scale.
        ratio_noise = self.noise * math.sqrt(1.0 + mu_bound**2) / (press * math.sqrt(RATIO_WINDOW))
        threshold = CONTACT_SIGMAS * self.noise
        origin = dot(self._finger, s)
        raw: list[tuple[float, float, float, float, float]] = []
        advances: list[float] = []
        statics = [r.finger_static.value for r in self.record.repetitions if r.finger_static is not None]
        rate = min(SLIP_RATE, max(statics) / SLIP_RAMP_TIME) if statics else SLIP_RATE
        along_speed = rate * press / self._stiffness
        slip_time = SLIP_TIME * self._attempt
        slipped: float | None = None  # when the slip was seen
        while True:
            tangential = dot(self._force, s)
            advances.append(dot(self._finger, s) - origin)
            (fx, fy), (px, py) = self._force.tolist(), self._finger.tolist()
            raw.append((self.now, fx, fy, px, py))
            if advances[-1] > 0.002 + SLIP_TRAVEL and slipped is not None and self.now - slipped > slip_time:
                return raw
            if travel(advances) > 0.0005:  # it slips
                along_speed = SLIDE_ALONG_SPEED
                slipped = self.now if slipped is None else slipped
            elif (
                len(raw) >= RATIO_WINDOW
                and force_ratio(raw[-RATIO_WINDOW:], d, s) > mu_bound + 2.0 * ratio_noise
                and tangential > threshold
            ):
                if at_most:
                    raise ActionError(
                        "finger friction",
                        f"the finger did not slip at a friction ratio of {mu_bound:.3g}, the most a press above "
                        f"the force noise ({press:.3f} N) can be made safe for on this object",
                    )
                self._bound_raise *= BOUND_RAISE
                raise ActionError(
                    "finger friction",
                    f"the finger did not slip at a friction ratio of {mu_bound:.3g}, the most the press "
                    f"was made safe for (from now on it is made safe for {BOUND_RAISE:g} times more)",
                    retry=True,
                )
            if self.now - begin > 8.0:
                raise ActionError("finger friction", "the finger did not slide along the face in time", retry=True)
            v = d * pressing() + s * along_speed
            yield (float(v[0]), float(v[1]))

    def _finger_friction(
        self, face: Face, rep: Repetition, raw: list[tuple[float, float, float, float, float]], begin: float
    ) -> Array:
        """The finger friction from a press and slide begun at ``begin``, and the check that the
        object stayed put; return the object's pose the camera saw meanwhile."""
        end = self.now
        # The face's direction as the camera saw it while the finger pressed (the push before may
        # have turned the object a little): a degree off reads a friction ratio near 1 two percent off.
        seen = [p for p in self._poses if begin <= p[0] <= end]
        theta = float(self._mean_pose(begin, end)[2]) if len(seen) >= 4 else None
        d = face.inward
        s = face.along if rep.index % 2 else -face.along
        if theta is not None:
            d = rotate(theta, face.inward_O)
            s = rotate(theta, face.along_O if rep.index % 2 else -face.along_O)
        rows = np.asarray(raw)
        t, force, finger = rows[:, 0], rows[:, 1:3], rows[:, 3:5]
        normal_, tangential_, advance_ = matvec(force, d), matvec(force, s), matvec(finger - finger[0], s)
        rep.samples["finger"] = np.stack([t, normal_, tangential_, advance_])
        # The ratio of the forces is the friction only if the press was held: a finger too soft for
        # the press control makes the force into the face swing (by 40 % of it at 100 N/m).
        swing = self._swing(normal_)
        if swing > self._held(rep.press):
            raise ActionError(
                "finger friction",
                f"the press was not held while the finger slid: {self._too_soft(swing, rep.press)}",
                retry=True,
            )
        try:
            rep.finger_static, rep.finger_kinetic = finger_friction(t, normal_, tangential_, advance_, self.noise)
        except EstimationError as exc:
            raise ActionError("finger friction", f"the finger's force along the face: {exc}", retry=True) from None
        static, kinetic = rep.finger_static, rep.finger_kinetic
        if static.value < kinetic.value - 2.0 * math.hypot(static.std, kinetic.std):
            rep.finger_static = rep.finger_kinetic = None  # static friction is never below kinetic
            raise ActionError(
                "finger friction",
                f"the slip was misplaced: static {static.value:.3f} +- {static.std:.2g} below kinetic "
                f"{kinetic.value:.3f} +- {kinetic.std:.2g}",
                retry=True,
            )
        # The object must not have moved: compare the camera's first and last poses of the action.
        if len(seen) >= 6:
            rep.moved, limit = resting_motion(np.array([p[1:3] for p in seen]), MOVED_SIGMAS, MOVED_FLOOR)
            if rep.moved > limit:
                raise ActionError(
                    "finger friction",
                    f"the object moved {1000 * rep.moved:.1f} mm while the finger slid along it "
                    f"(more than the camera's noise explains: {1000 * limit:.1f} mm)",
                    retry=True,
                )
        self._say(
            f"finger friction: press {rep.press:.3f} N, static {rep.finger_static.value:.3f}, "
            f"kinetic {rep.finger_kinetic.value:.3f}, "
            + (
                f"object moved {1000 * rep.moved:.1f} mm (camera)"
                if not math.isnan(rep.moved)
                else "too few camera poses to check that the object stayed put"
            )
        )
        return self._mean_pose(begin, end) if seen else self._mean_pose(begin - 1.0, math.inf)


def scaled(direction: Array, speed: float) -> Velocity:
    return float(direction[0] * speed), float(direction[1] * speed)
