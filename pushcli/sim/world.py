"""The pymunk world: the object on the table, the fingertip on its impedance, and the arm.

Top-down and gravity-free in pymunk's sense: the table is not a body; its friction acts through
:class:`~pushcli.sim.friction.TableFriction`. SI units. One step:

1. the arm's tip moves on with the commanded velocity (the joints catch up at the next command or
   joint reading); the fingertip is pulled towards it by the Cartesian impedance
   ``F = K (x_tip - x) + D (v_tip - v)``, limited to ``finger.force_limit``;
2. pymunk steps: a *sliding* object's velocity update applies kinetic table friction (a force
   and moment set from its velocity at the step's start), then the finger-object contact is
   resolved, its Coulomb coefficient switched between static and kinetic on the slip detected
   at about 120 Hz (pymunk has one coefficient);
3. after the step, a sliding object whose motion reversed comes to rest, and a *resting* object
   (a kinematic body: exactly still) is tested against static friction with the impulse the
   finger gave it, breaking away if that exceeds the static limit.

While the object rests and the finger moves clear of it, pymunk has nothing to do but integrate
the finger: the world then does that itself, with pymunk's own arithmetic (a step the same to the
last bit, at a fraction of the cost), and hands the finger back to pymunk before it nears the object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk
from numpy.typing import NDArray

from pushcli.config.types import TrialSpec
from pushcli.model.params import FrictionPair
from pushcli.model.shapes import Shape
from pushcli.sim.arm import ArmSim
from pushcli.sim.friction import TableFriction
from pushcli.sim.support import support_grid

Array = NDArray[np.float64]

OBJECT, FINGER = 1, 2
#: The setters of pymunk's force and torque properties, called as functions: a body's attribute
#: assignment goes through a typing mixin's ``__setattr__`` first, twice the cost (three per step).
_SET_FORCE, _SET_TORQUE = vars(pymunk.Body)["force"].fset, vars(pymunk.Body)["torque"].fset
#: Relative tangential speed (m/s) above which the finger counts as slipping on the object.
SLIP_SPEED = 1e-4
#: How often (Hz) the finger's slip is checked to switch its static and kinetic coefficient.
SLIP_CHECK_RATE = 120.0
#: Contact solver settings for metre-sized bodies (pymunk's defaults suit pixels).
COLLISION_SLOP = 1e-4  # m of allowed overlap
SOLVER_ITERATIONS = 20
#: m of clearance between the finger's and the resting object's bounding boxes below which pymunk
#: steps the finger (it may touch the object only where the boxes overlap).
FREE_CLEARANCE = 1e-3


@dataclass
class Contact:
    """The finger-object contact as the engine resolved it in the last step."""

    touching: bool = False
    force: tuple[float, float] = (0.0, 0.0)  # N the finger applied to the object, table frame
    slipping: bool = False


def moment_of_inertia(shape: Shape, mass: float) -> float:
    """Moment of inertia of a uniform prism with this footprint about its centroid (kg m^2)."""
    return float(pymunk.moment_for_poly(mass, [tuple(v) for v in shape.vertices]))


class World:
    """The simulated scene of one trial.

    Parameters
    ----------
    trial : TrialSpec
        The trial; only its truth (object, robot, table, sim settings, start) is used.
    """

    def __init__(self, trial: TrialSpec) -> None:
        obj, robot = trial.object, trial.robot
        self.dt = 1.0 / trial.sim.rate
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.collision_slop = COLLISION_SLOP
        self.space.iterations = SOLVER_ITERATIONS

        inertia = moment_of_inertia(obj.shape, obj.mass)
        self.object = pymunk.Body(obj.mass, inertia)
        # Frame O (the footprint centroid) is the body's local origin and pymunk's body position;
        # the centre of gravity sits at com_offset in it. The body turns about its centre of
        # gravity, so the angle is set before the position.
        self.object.center_of_gravity = obj.com_offset
        self.object.angle = trial.start[2]
        self.object.position = (trial.start[0], trial.start[1])
        box = pymunk.Poly(self.object, [tuple(v) for v in obj.shape.vertices])
        box.collision_type = OBJECT
        box.friction = 1.0
        self._shape = box
        self.space.add(self.object, box)
        support = support_grid(obj.shape, trial.sim.support_grid, obj.com_offset)
        self._support = support
        self.table = TableFriction(support, obj.mass, inertia, obj.table, obj.com_offset)
        self._mu_stick, self._mu_slide = obj.finger.static, obj.finger.kinetic

        self.arm = ArmSim(robot.arm)
        # The finger's body; while it flies free (see _fly) its position and velocity are the world's
        # (finger_position, finger_velocity), written back before pymunk steps it again.
        self.finger = pymunk.Body(robot.finger.mass, math.inf)
        self.finger.position = tuple(self.arm.tip)
        tip = pymunk.Circle(self.finger, robot.finger.radius)
        tip.collision_type = FINGER
        tip.friction = obj.finger.static  # the object's shape has 1.0: the pair's coefficient is this
        self._tip = tip
        self.space.add(self.finger, tip)
        self._finger_radius = robot.finger.radius
        self._stiffness = robot.finger.stiffness
        self._damping = robot.finger.damping
        self._force_limit = robot.finger.force_limit
        self._inv_mass = 1.0 / robot.finger.mass  # as Chipmunk keeps it (cpBodySetMass)
        self._flight_damping = self.space.damping**self.dt  # as cpSpaceStep's velocity update: 1
        self._gravity = (self.space.gravity.x, self.space.gravity.y)
        # The finger in free flight (pymunk steps nothing else; see _fly): its position and velocity,
        # the body's own once pymunk steps again.
        self.free_flight = True  # fly the finger through free steps (False: pymunk steps every step)
        self._flying: tuple[float, float, float, float] | None = None
        self._apart = 0  # pymunk steps since the finger last touched the object
        # A contact lost is cached this many steps (a new contact would resume its impulses).
        self._forgotten = self.space.collision_persistence + 1
        self._box: tuple[float, float, float, float] | None = None  # the resting object's, widened
        self._pose: tuple[float, float, float] | None = None  # the object's, until pymunk steps again

        self._mass, self._inertia, self._cog = obj.mass, inertia, obj.com_offset
        self._contact_point: pymunk.Vec2d | None = None
        self._before = (0.0, 0.0, 0.0)  # the sliding object's twist at the start of the step
        self._freeze()

        self.contact = Contact()
        self._contact_seen = False
        self.space.on_collision(OBJECT, FINGER, post_solve=self._post_solve)
        self._slip_every = max(1, round(trial.sim.rate / SLIP_CHECK_RATE))
        self._impulse_x = self._impulse_y = 0.0  # contact impulse since the force was last sensed
        self._steps = 0  # ... and the steps it was summed over
        self._slip_count = 0

    # --- contact callbacks (pymunk calls them inside space.step) --------------------------------

    def _check_slip(self, arbiter: pymunk.Arbiter) -> None:
        """Set the finger's Coulomb coefficient from the slip the last step resolved.

        Slip is the finger's velocity relative to the object's material at the contact point,
        one radius from the finger's centre against the normal (which points object -> finger),
        across the normal. Sticking contacts leave none; a sliding finger gets the kinetic
        coefficient until it sticks again. Checked every few steps (about 120 Hz), not every
        step: the Python callback per step would cost a tenth of the simulator's time.
        """
        finger = self.finger
        # An arbiter from the finger's side lists the finger first and its normal points away.
        normal = -arbiter.normal if arbiter.shapes[0] is self._tip else arbiter.normal
        point = finger.position - normal * self._finger_radius
        relative = finger.velocity - self.object.velocity_at_world_point(point)
        slipping = abs(relative.cross(normal)) > SLIP_SPEED
        self._tip.friction = self._mu_slide if slipping else self._mu_stick
        self.contact.slipping = slipping

    def _post_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        # total_impulse is the impulse on the first shape of the pair: the object.
        impulse = arbiter.total_impulse
        self.contact.touching = True
        self.contact.force = (impulse.x / self.dt, impulse.y / self.dt)
        self._impulse_x += impulse.x
        self._impulse_y += impulse.y
        self._contact_seen = True
        if self.table.stuck:
            self._contact_point = arbiter.contact_point_set.points[0].point_a
        # The solver is done: the velocities and positions are the step's last, as after it.
        self._slip_count += 1
        if self._slip_count >= self._slip_every:
            self._slip_count = 0
            self._check_slip(arbiter)

    # --- stepping -------------------------------------------------------------------------------

    def step(self) -> None:
        """Advance the world by one step of ``dt``."""
        self.advance(1)

    def advance(self, steps: int) -> None:
        """Advance the world by ``steps`` steps of ``dt`` (:meth:`step` as many times)."""
        dt, arm, finger = self.dt, self.arm, self.finger
        stiffness, damping, limit = self._stiffness, self._damping, self._force_limit
        may_fly = self._frozen and self._apart >= self._forgotten and self.free_flight
        for _ in range(steps):
            self._steps += 1
            x, y, vx, vy = arm.step(dt)
            flying = self._flying
            if flying is None:
                p, v = finger.position, finger.velocity
                px, py, ux, uy = p.x, p.y, v.x, v.y
            else:
                px, py, ux, uy = flying
            fx = stiffness * (x - px) + damping * (vx - ux)
            fy = stiffness * (y - py) + damping * (vy - uy)
            norm = math.hypot(fx, fy)
            if norm > limit:
                fx, fy = fx * limit / norm, fy * limit / norm
            if may_fly and self._fly(px, py, ux, uy, fx, fy):
                continue
            if flying is not None:  # pymunk steps the finger again: from where it flew to
                finger.position, finger.velocity = (px, py), (ux, uy)
                self._flying = None
            self._solve(fx, fy)
            may_fly = self._frozen and self._apart >= self._forgotten and self.free_flight

    def _solve(self, fx: float, fy: float) -> None:
        """pymunk's step, the finger pulled with ``(fx, fy)``; then the object's rest or motion."""
        dt = self.dt
        _SET_FORCE(self.finger, (fx, fy))
        self._contact_seen = False
        self._contact_point = None
        if not self._frozen:
            self._kinetic_friction(dt)
        self.space.step(dt)
        self._box = self._pose = None
        self._apart = 0 if self._contact_seen else self._apart + 1
        if not self._contact_seen and self.contact.touching:
            self.contact = Contact()
            self._tip.friction = self._mu_stick
        if not self._frozen:
            body = self.object
            v = body.velocity
            if not self.table.moves_on(self._before, (v.x, v.y, body.angular_velocity), pushed=self._contact_seen):
                self._freeze()
        elif self._contact_point is not None:
            impulse = pymunk.Vec2d(*self.contact.force) * dt
            self._strike(impulse, self._contact_point)

    def _fly(self, px: float, py: float, ux: float, uy: float, fx: float, fy: float) -> bool:
        """Step the finger (at ``(px, py)``, moving at ``(ux, uy)``) under force ``(fx, fy)`` as pymunk
        would, if it stays clear of the object.

        Only while the object rests (a kinematic body: pymunk leaves it where it is) and no lost
        contact is cached any more. pymunk's step (cpSpaceStep) moves the finger first,
        ``p += (v + v_bias) dt`` (no bias velocity without a contact), and finds the contacts there:
        none while the bounding boxes are apart. Then ``v = v damping + (gravity + f / m) dt`` with
        the space's damping (``1 ** dt``) and gravity (none). Whether the finger flew is returned.
        """
        dt = self.dt
        px, py = px + (ux + 0.0) * dt, py + (uy + 0.0) * dt
        box = self._box
        if box is None:
            bb = self._shape.bb
            r = self._finger_radius + FREE_CLEARANCE
            box = self._box = (bb.left - r, bb.bottom - r, bb.right + r, bb.top + r)
        if box[0] <= px <= box[2] and box[1] <= py <= box[3]:
            return False
        inv_mass, damping, (gx, gy) = self._inv_mass, self._flight_damping, self._gravity
        ux, uy = ux * damping + (gx + fx * inv_mass) * dt, uy * damping + (gy + fy * inv_mass) * dt
        self._flying = (px, py, ux, uy)
        return True

    # --- static and sliding states -------------------------------------------------------------

    def _kinetic_friction(self, dt: float) -> None:
        """The sliding object's kinetic table friction over the coming step, as the force and moment
        pymunk's velocity update applies before it resolves the contacts (from the velocity at the
        step's start: the position update before it leaves the velocity as it is)."""
        body = self.object
        angle = body.angle
        v, omega = body.velocity, body.angular_velocity
        self._before = (v.x, v.y, omega)  # table frame: moves_on compares in any one frame
        c, s = math.cos(angle), math.sin(angle)
        fx, fy, moment = self.table.kinetic_wrench(c * v.x + s * v.y, c * v.y - s * v.x, omega)
        _SET_FORCE(body, (c * fx - s * fy, s * fx + c * fy))
        _SET_TORQUE(body, moment)

    def _freeze(self) -> None:
        """Hold the object at rest: immovable for the contact solver while static friction holds."""
        body = self.object
        body.velocity = (0.0, 0.0)
        body.angular_velocity = 0.0
        body.body_type = pymunk.Body.KINEMATIC
        self.table.stuck = True
        self._frozen = True

    def _strike(self, impulse: pymunk.Vec2d, point: pymunk.Vec2d, sudden: bool = False) -> None:
        """An impulse (table frame) at a world point of the resting object: does it break away?

        A ``sudden`` strike (a poke, not the finger's steady push) also gets half a step of
        kinetic friction at once: pymunk moves a body with the velocity it had at the start of
        each step, so this centres the friction over the step (the midpoint rule) and keeps a
        short coast from overshooting by ``v dt / 2``.
        """
        body = self.object
        cog = body.local_to_world(body.center_of_gravity)
        moment = (point - cog).cross(impulse)
        v = impulse.rotated(-body.angle) / self._mass
        twist = np.array([v.x, v.y, moment / self._inertia])
        if self.table.hold(twist, self.dt):
            return
        if sudden:
            twist = self.table.slide(twist, 0.5 * self.dt)
            if self.table.stuck:
                return
        self._release(twist)

    def _release(self, twist: Array) -> None:
        """Let the object slide with a twist (body frame, about the centre of mass)."""
        body = self.object
        position, angle = body.position, body.angle
        body.body_type = pymunk.Body.DYNAMIC
        body.mass, body.moment, body.center_of_gravity = self._mass, self._inertia, self._cog
        body.position, body.angle = position, angle
        self._set_twist(twist)
        self.table.stuck = False
        self._frozen = False

    def _twist(self) -> Array:
        """The object's twist about its centre of mass, body frame."""
        body = self.object
        v = body.velocity.rotated(-body.angle)
        return np.array([v.x, v.y, body.angular_velocity])

    def _set_twist(self, twist: Array) -> None:
        body = self.object
        body.velocity = pymunk.Vec2d(float(twist[0]), float(twist[1])).rotated(body.angle)
        body.angular_velocity = float(twist[2])

    def apply_impulse(self, impulse_T: tuple[float, float], point_O: tuple[float, float]) -> None:
        """Strike the object: an impulse (N s, table frame) at a point of the object (m, frame O)."""
        self._pose = None
        point = self.object.local_to_world(point_O)
        if self.table.stuck:
            self._strike(pymunk.Vec2d(*impulse_T), point, sudden=True)
        else:
            self.object.apply_impulse_at_world_point(impulse_T, point)

    def change_friction(self, finger: FrictionPair | None, table: FrictionPair | None) -> None:
        """From now on the finger-object and/or the object-table coefficients are these (a trial's
        ``friction_changes``: the truth changes, the robot is not told)."""
        if finger is not None:
            self._mu_stick, self._mu_slide = finger.static, finger.kinetic
            self._tip.friction = self._mu_slide if self.contact.slipping else self._mu_stick
        if table is not None:
            stuck = self.table.stuck
            self.table = TableFriction(self._support, self._mass, self._inertia, table, self._cog)
            self.table.stuck = stuck

    # --- state ----------------------------------------------------------------------------------

    def sensed_force(self) -> tuple[float, float]:
        """The finger's mean force on the object since the last call (N, table frame).

        What a force sensor sampling at a lower rate than the simulator reports: the impulse over
        the sampling interval divided by its length (an integrating, anti-aliased reading). A
        single step's force would alias: every change of the commanded velocity kicks the
        finger's damper, a sawtooth at the command rate that a sample at one step reads at one
        phase only.
        """
        steps = max(self._steps, 1)
        force = (self._impulse_x / (steps * self.dt), self._impulse_y / (steps * self.dt))
        self._impulse_x = self._impulse_y = 0.0
        self._steps = 0
        return force

    @property
    def object_pose(self) -> tuple[float, float, float]:
        """Pose of frame O (footprint centroid) in the table frame."""
        if self._pose is None:
            p = self.object.position  # pymunk's body position is its local origin: frame O
            self._pose = (p.x, p.y, self.object.angle)
        return self._pose

    @property
    def finger_position(self) -> tuple[float, float]:
        """Centre of the fingertip disc, table frame (m)."""
        if self._flying is not None:
            return self._flying[:2]
        p = self.finger.position
        return (p.x, p.y)

    @property
    def finger_velocity(self) -> tuple[float, float]:
        """Velocity of the fingertip disc, table frame (m/s)."""
        if self._flying is not None:
            return self._flying[2:]
        v = self.finger.velocity
        return (v.x, v.y)

    @property
    def object_at_rest(self) -> bool:
        """The object is held by static friction (not moving)."""
        return self.table.stuck
