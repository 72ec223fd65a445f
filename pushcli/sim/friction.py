"""Table friction on the simulated object: Coulomb friction at every support point.

Each support point ``i`` carries the normal force ``N_i = w_i m g`` and, while the object
slides, a friction force ``-mu N_i v_i / |v_i|`` opposite to its own sliding velocity ``v_i``.
The sum over the points is the exact friction wrench of the discretised support, not the
paper's ellipsoid (docs/model.md#the-simulators-table-friction): the model is judged against this.

Static and kinetic friction are applied at two moments of a step:

* A sliding object gets the whole kinetic friction impulse *before* the engine resolves the
  contacts (:meth:`TableFriction.kinetic_step`), so the finger's contact sees the slowed object
  and its stick or slip stays consistent with it. After the contacts
  (:meth:`TableFriction.moves_on`), an object whose motion reversed, or whose energy rose with
  nothing pushing it, comes to rest and is ``stuck``.
* A resting object (``stuck``) is checked *after* the contacts have acted
  (:meth:`TableFriction.hold`): while the wrench they applied lies inside the support's static
  limit surface the object stays exactly at rest; otherwise it breaks away and slides from the
  next step on.

So friction never adds energy, and an object at rest does not creep.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from pushcli.model._linalg import dot, matmul, matvec, norm, solve
from pushcli.model.limit_surface import GRAVITY
from pushcli.model.params import FrictionPair
from pushcli.sim.support import Support

Array = NDArray[np.float64]


class TableFriction:
    """Friction between an object and the table, in the object's body frame.

    Parameters
    ----------
    support : Support
        Support points (frame O) and their weight shares.
    mass : float
        Object mass (kg).
    inertia : float
        Moment of inertia about the centre of mass (kg m^2).
    coefficients : FrictionPair
        Object-table static and kinetic coefficients.
    centre_of_mass : array_like, shape (2,)
        Centre of mass in frame O (m); twists are taken about it.
    """

    def __init__(
        self,
        support: Support,
        mass: float,
        inertia: float,
        coefficients: FrictionPair,
        centre_of_mass: tuple[float, float] = (0.0, 0.0),
    ) -> None:
        r = support.points - np.asarray(centre_of_mass, dtype=float)
        n = len(r)
        # Velocity of every point from the twist [vx, vy, omega] about the centre of mass,
        # v_i = v + omega x r_i: x parts are Ax twist, y parts Ay twist.
        self._Ax = np.column_stack([np.ones(n), np.zeros(n), -r[:, 1]])
        self._Ay = np.column_stack([np.zeros(n), np.ones(n), r[:, 0]])
        self._AxT = np.ascontiguousarray(self._Ax.T)
        self._AyT = np.ascontiguousarray(self._Ay.T)
        self._AT = np.ascontiguousarray(np.vstack([self._Ax, self._Ay]).T)  # both at once: (3, 2n)
        normal = support.weights * mass * GRAVITY
        self._limit_static = coefficients.static * normal
        self._limit_kinetic = coefficients.kinetic * normal
        self._mass = (mass, mass, inertia)
        # The kinetic wrench runs at every step of a sliding object: its arrays are kept, not made
        # (numpy's cost per call, not the arithmetic, is what a step pays here).
        self._negated = {id(self._limit_kinetic): -self._limit_kinetic, id(self._limit_static): -self._limit_static}
        self._lever = self._AT[2].copy()  # omega x r_i per unit omega (x parts, then y)
        self._offset = np.empty((2, 1))  # the twist's linear part, for the x and the y parts
        self._products = np.empty((3, 2 * n))  # of AT and the points' forces
        self._velocities = np.empty(2 * n)  # x parts, then y parts
        self._by_axis = self._velocities.reshape(2, n)  # the same memory: x parts, y parts
        self._x_parts, self._y_parts = self._by_axis  # (views kept: making them costs a step)
        self._scale = np.empty(n)  # -limit_i / |v_i| per point
        self._floor = np.full(n, 1e-300)  # a point at rest (speed 0) has v = 0: this only avoids 0 / 0
        self._wrench_buffer = np.empty(3)
        self.stuck = True
        # An inner bound of the limit surface, for a quick answer far from it (see hold).
        self._pure = {False: _pure_limits(r, self._limit_static), True: _pure_limits(r, self._limit_kinetic)}

    def wrench(self, twist: Array, kinetic: bool) -> Array:
        """Return the friction wrench ``[Fx, Fy, M]`` (body frame, about the centre of mass).

        Parameters
        ----------
        twist : ndarray, shape (3,)
            ``[vx, vy, omega]`` of the centre of mass, body frame (m/s, rad/s).
        kinetic : bool
            Use the kinetic coefficient (else the static one).
        """
        return self._friction(twist, self._limit_kinetic if kinetic else self._limit_static)

    def kinetic_wrench(self, vx: float, vy: float, omega: float) -> tuple[float, float, float]:
        """:meth:`wrench` with the kinetic coefficient, for a twist and a wrench of plain floats
        (the simulator's step: the velocity update applies it as a force and moment)."""
        fx, fy, moment = self._sum((vx, vy, omega), self._limit_kinetic).tolist()
        return fx, fy, moment

    def _friction(self, twist: Array, limit: Array) -> Array:
        """``-sum_i limit_i v_i / |v_i|`` and its moment, the points' velocities stacked (x parts, then y)."""
        return self._sum(twist, limit).copy()

    def _sum(self, twist: Array | tuple[float, float, float], limit: Array) -> Array:
        """:meth:`_friction` in this object's buffers: the result is overwritten by the next call."""
        v, speed, products = self._velocities, self._scale, self._products
        # v_i = v + omega x r_i and A^T f by element-wise products and numpy's sums, not BLAS (whose
        # kernel, chosen by the CPU, would set the order of the sums).
        vx, vy, omega = twist if isinstance(twist, tuple) else twist.tolist()
        np.multiply(self._lever, omega, out=v)
        self._offset[0, 0], self._offset[1, 0] = vx, vy
        np.add(self._by_axis, self._offset, out=self._by_axis)
        np.hypot(self._x_parts, self._y_parts, out=speed)
        np.add(speed, self._floor, out=speed)
        np.divide(self._negated[id(limit)], speed, out=speed)
        np.multiply(self._by_axis, speed, out=self._by_axis)
        np.multiply(self._AT, v, out=products)
        return np.add.reduce(products, axis=1, out=self._wrench_buffer)

    def kinetic_step(self, twist: Array, dt: float) -> Array:
        """Return a sliding object's twist after one step of kinetic friction, before the contacts.

        The whole impulse ``mu_k N dt`` of every point is applied, even where it would reverse the
        motion by itself: within the step the contacts may push back (a finger pushing slower
        than ``mu_k g dt`` per step still slides the object at the kinetic force). Whether the
        object moves on is decided after the contacts, by :meth:`moves_on`.

        Parameters
        ----------
        twist : ndarray, shape (3,)
            Twist at the start of the step, body frame, about the centre of mass.
        dt : float
            Step length (s).
        """
        fx, fy, moment = self.wrench(twist, kinetic=True).tolist()
        u0, u1, u2 = twist.tolist()
        m, _, inertia = self._mass
        return np.array([u0 + fx * dt / m, u1 + fy * dt / m, u2 + moment * dt / inertia])

    def moves_on(self, before: Sequence[float], after: Sequence[float], pushed: bool) -> bool:
        """Whether a sliding object is still sliding after a step; if not, it is :attr:`stuck`.

        It stops when its motion reversed against the direction it slid in (friction alone
        cannot reverse it) or, unless something pushed it in the step, when its kinetic energy
        did not fall (friction alone cannot raise it). Both twists about the centre of mass, in
        any one frame (the test does not depend on which).
        """
        m, _, inertia = self._mass
        u, a = before, after
        along = m * (u[0] * a[0] + u[1] * a[1]) + inertia * u[2] * a[2]
        energy_before = m * (u[0] * u[0] + u[1] * u[1]) + inertia * u[2] * u[2]
        energy_after = m * (a[0] * a[0] + a[1] * a[1]) + inertia * a[2] * a[2]
        self.stuck = not (along > 0.0 and (pushed or energy_after < energy_before))
        return not self.stuck

    def slide(self, twist: Array, dt: float) -> Array:
        """One step of kinetic friction with nothing else acting: the slowed twist, or zero if it stops."""
        after = self.kinetic_step(twist, dt)
        return after if self.moves_on(twist.tolist(), after.tolist(), pushed=False) else np.zeros(3)

    def hold(self, twist: Array, dt: float, kinetic: bool = False) -> bool:
        """Whether friction keeps a resting object at rest against a step's contact impulses.

        The impulses ``J = M twist`` are held exactly when the wrench ``J / dt`` lies inside the
        limit surface of the support, ``{sum_i (f_i, r_i x f_i) : |f_i| <= mu N_i}``; that is,
        when ``W . d <= h(d) = sum_i mu N_i |v_i(d)|`` for every twist direction ``d`` (``h`` is
        the surface's support function). :meth:`_worst_direction` finds the direction that
        comes closest to breaking the inequality.

        Parameters
        ----------
        twist : ndarray, shape (3,)
            Twist the contacts gave the resting object in this step, body frame, about the
            centre of mass.
        dt : float
            Step length (s).
        kinetic : bool
            Test against kinetic friction: for an object that was sliding until this step.

        Returns
        -------
        bool
            True if the object stays at rest; False if it breaks away or keeps sliding
            (:attr:`stuck` is cleared).
        """
        m, _, inertia = self._mass
        W = np.array([m * twist[0], m * twist[1], inertia * twist[2]]) / dt
        # Quick answer well inside: friction can resist the largest pure force and the largest
        # pure moment, so by convexity every wrench of their double cone.
        force, moment, slack = self._pure[kinetic]
        if math.hypot(W[0], W[1]) / force + abs(W[2]) / moment <= 1.0 - slack:
            self.stuck = True
            return True
        limit = self._limit_kinetic if kinetic else self._limit_static
        self.stuck = self._margin(W, twist, limit) >= 0.0
        return self.stuck

    def _support(self, d: Array, limit: Array) -> tuple[float, Array, Array]:
        """``h(d)``, its gradient and Hessian (about the centre of mass, body frame)."""
        vx, vy = matvec(self._Ax, d), matvec(self._Ay, d)
        speed = np.hypot(vx, vy)
        floor = 1e-12 * (float(speed.max()) + 1e-300)
        speed = np.maximum(speed, floor)
        ux, uy = vx / speed, vy / speed
        gradient = matvec(self._AxT, limit * ux) + matvec(self._AyT, limit * uy)
        w = limit / speed
        xx, xy, yy = w * (1.0 - ux * ux), -w * ux * uy, w * (1.0 - uy * uy)
        hessian = (
            matmul(self._AxT * xx, self._Ax)
            + matmul(self._AxT * xy, self._Ay)
            + matmul(self._AyT * xy, self._Ax)
            + matmul(self._AyT * yy, self._Ay)
        )
        return dot(limit, speed), gradient, hessian

    def _margin(self, W: Array, start: Array, limit: Array, iterations: int = 12) -> float:
        """``min_d h(d) - W . d`` over directions near ``start`` (< 0: ``W`` is outside the surface).

        ``h(d) - W . d`` is convex and positively homogeneous, so it is minimised on the plane
        through ``start`` orthogonal to it, by Newton's method with a backtracking line search.
        """
        if not W.any():
            return 0.0
        d0 = start / norm(start)
        # Two unit directions orthogonal to d0 span the plane of search.
        helper = np.eye(3)[int(np.argmin(np.abs(d0)))]
        e1 = np.cross(d0, helper)
        e1 /= norm(e1)
        E = np.stack([e1, np.cross(d0, e1)], axis=1)  # (3, 2)
        x = np.zeros(2)
        h, grad, hess = self._support(d0, limit)
        value = h - dot(W, d0)
        scale = abs(h) + 1e-300
        for _ in range(iterations):
            if value < -1e-9 * scale:
                return value  # a direction in which the wrench beats friction: it moves
            g = matvec(E.T, grad - W)
            H = matmul(matmul(E.T, hess), E) + 1e-12 * scale * np.eye(2)
            step = -solve(H, g)
            if -0.5 * dot(g, step) < 0.1 * value:
                return value  # Newton cannot lower it below zero from here: comfortably inside
            for _ in range(8):
                d = d0 + matvec(E, x + step)
                h_new, grad_new, hess_new = self._support(d, limit)
                trial = h_new - dot(W, d)
                if trial <= value:
                    break
                step *= 0.5
            else:
                return value
            x, value, grad, hess = x + step, trial, grad_new, hess_new
            if norm(step) < 1e-10:
                break
        return value


def _pure_limits(r: Array, limit: Array) -> tuple[float, float, float]:
    """The largest pure force and pure moment friction can resist, and a margin for their cone.

    A pure translation gives the force ``sum_i limit_i`` (its moment about the centre of mass
    vanishes when that is the support's weighted centre, which the support is built to have; the
    margin covers what is left). A pure moment comes from turning about the point where the
    friction forces cancel: ``min_p sum_i limit_i |p - q_i|`` with ``q_i`` the points turned by
    90 degrees, a weighted geometric median (Weiszfeld's iteration).
    """
    force = float(limit.sum())
    q = np.column_stack([r[:, 1], -r[:, 0]])
    p = (limit[:, None] * q).sum(axis=0) / force
    for _ in range(200):
        distance = np.maximum(np.hypot(*(p - q).T), 1e-12)
        w = limit / distance
        p_new = (w[:, None] * q).sum(axis=0) / w.sum()
        if float(np.hypot(*(p_new - p))) < 1e-12:
            p = p_new
            break
        p = p_new
    moment = float((limit * np.hypot(*(p - q).T)).sum())
    # Left-over offset of the weighted centre, and of the pure moment's force balance.
    offset = float(np.hypot(*((limit[:, None] * r).sum(axis=0)))) / force
    distance = np.maximum(np.hypot(*(p - q).T), 1e-12)
    residual = float(np.hypot(*((limit / distance)[:, None] * (p - q)).sum(axis=0)))
    slack = offset * force / moment + residual / force + 1e-6
    return force, moment, slack
