"""The simulated arm: joint motion from fingertip velocity commands (inverse velocity kinematics).

The robot side commands a fingertip velocity in the table frame; the arm turns it into joint
velocities by damped least squares, keeps every joint inside its position and speed limits, and
integrates. The arm's tip is where the impedance of :mod:`pushcli.sim.world` pulls the fingertip.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from pushcli.config.types import ArmSpec
from pushcli.model.arm import fingertip, tip_and_jacobian

Array = NDArray[np.float64]

#: Damping of the least-squares inverse (m): keeps joint speeds finite near singular postures.
DLS_DAMPING = 0.02
#: A command counts as followed when the tip moves within this of it (fraction, m/s floor).
SATURATION_TOLERANCE = (0.05, 1e-4)


class ArmSim:
    """A planar arm moving under fingertip velocity commands.

    Parameters
    ----------
    spec : ArmSpec
        Geometry, limits and home posture.
    """

    def __init__(self, spec: ArmSpec) -> None:
        self.geometry = spec.geometry
        self.q = np.array(spec.home, dtype=float)
        self.qd = np.zeros_like(self.q)
        self._lower, self._upper = self.geometry.lower, self.geometry.upper
        self._inv_speed = [1.0 / limit for limit in spec.joint_speed_limits]
        self._lo, self._hi = self._lower.tolist(), self._upper.tolist()
        self.tip = fingertip(self.geometry, self.q)
        self.tip_velocity = np.zeros(2)
        self.saturated = False
        self._tip_x, self._tip_y = float(self.tip[0]), float(self.tip[1])
        self._vx = self._vy = 0.0
        self._elapsed = 0.0  # s since the joints were last brought up to date

    def command(self, v_T: tuple[float, float] | NDArray[np.float64], horizon: float) -> None:
        """Set the joint velocities that best follow a fingertip velocity (table frame, m/s).

        Joints that would pass a limit within ``horizon`` seconds are held at the limit;
        all joint speeds are scaled down together to respect the speed limits.
        :attr:`saturated` tells whether the achieved tip velocity differs from the command.
        The joint velocities hold until the next command, which must come within ``horizon``.
        """
        self.sync()
        vx, vy = float(v_T[0]), float(v_T[1])
        tip, J = tip_and_jacobian(self.geometry, self.q)  # re-anchor the integrated tip
        jx, jy = J.tolist()
        q = self.q.tolist()
        n = len(q)
        free = [True] * n
        damping = DLS_DAMPING**2
        qd = [0.0] * n
        # Damped least squares, qd = J^T (J J^T + lambda^2 I)^-1 v, in plain floats (2 x n, n <= 4):
        # numpy's per-call overhead would dominate at this size.
        for _ in range(n):
            a, b, d = damping, 0.0, damping
            for k in range(n):
                if free[k]:
                    x, y = jx[k], jy[k]
                    a, b, d = a + x * x, b + x * y, d + y * y
            det = a * d - b * b
            ux, uy = (d * vx - b * vy) / det, (a * vy - b * vx) / det
            qd = [(jx[k] * ux + jy[k] * uy) if free[k] else 0.0 for k in range(n)]
            blocked = [
                free[k]
                and (
                    (q[k] + qd[k] * horizon < self._lo[k] and qd[k] < 0)
                    or (q[k] + qd[k] * horizon > self._hi[k] and qd[k] > 0)
                )
                for k in range(n)
            ]
            if not any(blocked):
                break
            free = [free[k] and not blocked[k] for k in range(n)]
        # Approach a limit no faster than reaching it exactly at the horizon; then the speed limits.
        qd = [min(max(qd[k], (self._lo[k] - q[k]) / horizon), (self._hi[k] - q[k]) / horizon) for k in range(n)]
        ratio = max(abs(qd[k]) * self._inv_speed[k] for k in range(n))
        if ratio > 1.0:
            qd = [v / ratio for v in qd]
        self.qd = np.array(qd)
        self._vx = sum(jx[k] * qd[k] for k in range(n))
        self._vy = sum(jy[k] * qd[k] for k in range(n))
        self.tip = tip
        self.tip_velocity = np.array([self._vx, self._vy])
        self._tip_x, self._tip_y = float(tip[0]), float(tip[1])
        fraction, floor = SATURATION_TOLERANCE
        miss = math.hypot(self._vx - vx, self._vy - vy)
        self.saturated = miss > max(floor, fraction * math.hypot(vx, vy))

    def step(self, dt: float) -> tuple[float, float, float, float]:
        """Advance the tip (to first order) by one step; the joints follow at the next command.

        Returns
        -------
        tuple of float
            The tip's position and velocity ``(x, y, vx, vy)`` in the table frame.
        """
        self._elapsed += dt
        self._tip_x += self._vx * dt
        self._tip_y += self._vy * dt
        return self._tip_x, self._tip_y, self._vx, self._vy

    @property
    def posture(self) -> Array:
        """The joint angles now, without bringing :attr:`q` up to date: a run does that at set times
        only (the next command, a joint reading, the scene), so that it stays the same to the last bit."""
        posture: Array = self.q + self.qd * self._elapsed
        return posture

    def sync(self) -> None:
        """Bring the joint angles up to date (they move at ``qd`` since the last command)."""
        if self._elapsed:
            self.q = self.q + self.qd * self._elapsed
            self._elapsed = 0.0
