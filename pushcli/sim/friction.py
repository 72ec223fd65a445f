"""Table friction on the simulated object: Coulomb friction at every support point.

Each support point ``i`` carries the normal force ``N_i = w_i m g`` and, while the object
slides, a friction force ``-mu N_i v_i / |v_i|`` opposite to its own sliding velocity ``v_i``.
The sum over the points is the exact friction wrench of the discretised support, not the
paper's ellipsoid (paper/NOTES.md §4): the model is judged against this.

The force enters as an impulse on the body's velocity after the physics engine has applied the
contact impulses of the step (the finger's push), so the next step moves the body with the
friction already taken into account. Static and kinetic friction:

* A resting object (``stuck``) receives the friction impulse with ``mu_s``. If it would stop or
  reverse the motion the contacts gave it, the object stays exactly at rest: the applied
  wrench is inside the static limit. Otherwise it breaks away.
* A sliding object receives the impulse with ``mu_k``; when that would stop or reverse it, or
  raise its kinetic energy, it comes to rest and is ``stuck`` again.

So friction never adds energy, and an object at rest does not creep.
"""

from __future__ import annotations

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
        vx, vy = self._Ax @ twist, self._Ay @ twist
        limit = self._limit_kinetic if kinetic else self._limit_static
        # A point at rest (speed 0) has v = 0, so the tiny floor only avoids 0 / 0.
        scale = limit / (np.hypot(vx, vy) + 1e-300)
        return np.asarray(-(self._AxT @ (vx * scale) + self._AyT @ (vy * scale)))

    def update(self, twist: Array, dt: float) -> Array:
        """Apply one step of friction to a body twist; return the new twist.

        Parameters
        ----------
        twist : ndarray, shape (3,)
            Twist after the step's contact impulses, body frame, about the centre of mass.
        dt : float
            Step length (s).

        Returns
        -------
        ndarray, shape (3,)
            The twist after friction: exactly zero when the object is (or comes to) rest.
        """
        if self.stuck and not twist.any():
            return twist
        fx, fy, moment = self.wrench(twist, kinetic=not self.stuck).tolist()
        u = twist.tolist()
        m = self._mass
        after = [u[0] + fx * dt / m[0], u[1] + fy * dt / m[1], u[2] + moment * dt / m[2]]
        along = m[0] * (u[0] * after[0] + u[1] * after[1]) + m[2] * u[2] * after[2]
        energy_before = m[0] * (u[0] * u[0] + u[1] * u[1]) + m[2] * u[2] * u[2]
        energy_after = m[0] * (after[0] * after[0] + after[1] * after[1]) + m[2] * after[2] * after[2]
        if along > 0.0 and energy_after < energy_before:
            self.stuck = False
            return np.array(after)
        self.stuck = True
        return np.zeros(3)
