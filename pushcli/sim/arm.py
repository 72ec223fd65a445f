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
        self._inv_speed = 1.0 / np.asarray(spec.joint_speed_limits, dtype=float)
        self.tip = fingertip(self.geometry, self.q)
        self.tip_velocity = np.zeros(2)
        self.saturated = False
        self._tip_x, self._tip_y = float(self.tip[0]), float(self.tip[1])
        self._vx = self._vy = 0.0

    def command(self, v_T: tuple[float, float] | NDArray[np.float64], horizon: float) -> None:
        """Set the joint velocities that best follow a fingertip velocity (table frame, m/s).

        Joints that would pass a limit within ``horizon`` seconds are held at the limit;
        all joint speeds are scaled down together to respect the speed limits.
        :attr:`saturated` tells whether the achieved tip velocity differs from the command.
        The joint velocities hold until the next command, which must come within ``horizon``.
        """
        vx, vy = float(v_T[0]), float(v_T[1])
        self.tip, J = tip_and_jacobian(self.geometry, self.q)  # re-anchor the integrated tip
        free = None
        while True:
            Jf = J if free is None else J * free  # held joints contribute nothing
            (a, b), (c, d) = (Jf @ Jf.T).tolist()
            a, d = a + DLS_DAMPING**2, d + DLS_DAMPING**2
            det = a * d - b * c
            qd = Jf.T @ np.array([(d * vx - b * vy) / det, (a * vy - c * vx) / det])
            ahead = self.q + qd * horizon
            blocked = ((ahead < self._lower) & (qd < 0)) | ((ahead > self._upper) & (qd > 0))
            if free is not None:
                blocked &= free
            if not blocked.any():
                break
            free = ~blocked if free is None else free & ~blocked
            if not free.any():
                qd = np.zeros_like(self.q)
                break
        # Approach a limit no faster than reaching it exactly at the horizon.
        qd = np.minimum(np.maximum(qd, (self._lower - self.q) / horizon), (self._upper - self.q) / horizon)
        ratio = float(np.max(np.abs(qd) * self._inv_speed))
        if ratio > 1.0:
            qd /= ratio
        self.qd = qd
        tip_v = J @ qd
        self.tip_velocity = tip_v
        self._tip_x, self._tip_y = float(self.tip[0]), float(self.tip[1])
        self._vx, self._vy = float(tip_v[0]), float(tip_v[1])
        fraction, floor = SATURATION_TOLERANCE
        miss = math.hypot(self._vx - vx, self._vy - vy)
        self.saturated = miss > max(floor, fraction * math.hypot(vx, vy))

    def step(self, dt: float) -> tuple[float, float, float, float]:
        """Advance the joints (and the tip, to first order) by one step.

        Returns
        -------
        tuple of float
            The tip's position and velocity ``(x, y, vx, vy)`` in the table frame.
        """
        self.q += self.qd * dt
        self._tip_x += self._vx * dt
        self._tip_y += self._vy * dt
        return self._tip_x, self._tip_y, self._vx, self._vy
