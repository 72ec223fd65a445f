"""Table friction on the simulated object: Coulomb friction at every support point.

Each support point ``i`` carries the normal force ``N_i = w_i m g`` and, while the object
slides, a friction force ``-mu N_i v_i / |v_i|`` opposite to its own sliding velocity ``v_i``.
The sum over the points is the exact friction wrench of the discretised support, not the
paper's ellipsoid (paper/NOTES.md §4): the model is judged against this.

Static and kinetic friction are applied at two moments of a step:

* A sliding object gets the whole kinetic friction impulse *before* the engine resolves the
  contacts (:meth:`TableFriction.kinetic_step`), so the finger's contact sees the slowed object
  and its stick or slip stays consistent with it. After the contacts
  (:meth:`TableFriction.moves_on`), an object whose motion reversed, or whose energy rose with
  nothing pushing it, comes to rest and is ``stuck``.
* A resting object (``stuck``) is checked *after* the contacts have acted
  (:meth:`TableFriction.hold`): if the static friction impulse would stop or reverse the motion
  they gave it, the applied wrench is inside the static limit and the object stays exactly at
  rest; otherwise it breaks away and slides from the next step on.

So friction never adds energy, and an object at rest does not creep.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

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
        # v_i = v + omega x r_i: x parts are Ax @ twist, y parts Ay @ twist.
        self._Ax = np.column_stack([np.ones(n), np.zeros(n), -r[:, 1]])
        self._Ay = np.column_stack([np.zeros(n), np.ones(n), r[:, 0]])
        self._AxT = np.ascontiguousarray(self._Ax.T)
        self._AyT = np.ascontiguousarray(self._Ay.T)
        normal = support.weights * mass * GRAVITY
        self._limit_static = coefficients.static * normal
        self._limit_kinetic = coefficients.kinetic * normal
        self._mass = (mass, mass, inertia)
        self.stuck = True

    def wrench(self, twist: Array, kinetic: bool) -> Array:
        """Return the friction wrench ``[Fx, Fy, M]`` (body frame, about the centre of mass).

        Parameters
        ----------
        twist : ndarray, shape (3,)
            ``[vx, vy, omega]`` of the centre of mass, body frame (m/s, rad/s).
        kinetic : bool
            Use the kinetic coefficient (else the static one).
        """
        vx, vy = np.dot(self._Ax, twist), np.dot(self._Ay, twist)
        limit = self._limit_kinetic if kinetic else self._limit_static
        # A point at rest (speed 0) has v = 0, so the tiny floor only avoids 0 / 0.
        scale = limit / (np.hypot(vx, vy) + 1e-300)
        return np.asarray(-(np.dot(self._AxT, vx * scale) + np.dot(self._AyT, vy * scale)))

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
        """Whether static friction keeps a resting object at rest against a step's contact impulses.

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
            True if the friction impulse would stop (or reverse) that motion: the object stays
            at rest. False if it breaks away or keeps sliding (:attr:`stuck` is cleared).

        Notes
        -----
        The test is made along the direction the contacts alone would move the object
        (``M^-1 W``), which is exact for pure forces and pure moments about the centre; for a
        wrench mixing both it can hold an object a few per cent beyond the static limit surface
        (measured up to 7 % on a 6:1 box), delaying an off-centre break-away slightly.
        """
        fx, fy, moment = self.wrench(twist, kinetic=kinetic).tolist()
        u = twist.tolist()
        m = self._mass
        after = [u[0] + fx * dt / m[0], u[1] + fy * dt / m[1], u[2] + moment * dt / m[2]]
        along = m[0] * (u[0] * after[0] + u[1] * after[1]) + m[2] * u[2] * after[2]
        self.stuck = along <= 0.0
        return self.stuck
