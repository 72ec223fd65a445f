"""The simulated arm: joint motion from fingertip velocity commands (inverse velocity kinematics).

The robot side commands a fingertip velocity in the table frame; the arm turns it into joint
velocities by damped least squares, keeps every joint inside its position and speed limits, and
integrates. The arm's tip is where the impedance of :mod:`pushcli.sim.world` pulls the fingertip.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from pushcli.config.types import ArmSpec
from pushcli.model.arm import fingertip, tip_and_jacobian_of

Array = NDArray[np.float64]

#: Damping of the least-squares inverse (m): keeps joint speeds finite near singular postures.
DLS_DAMPING = 0.02
#: A command counts as followed when the tip moves within this of it (fraction, m/s floor).
SATURATION_TOLERANCE = (0.05, 1e-4)


class ArmSim:
    """A planar arm moving under fingertip velocity commands.

    Kept in plain floats: numpy's per-call cost would dominate at this size (2 x n, n <= 4).

    Parameters
    ----------
    spec : ArmSpec
        Geometry, limits and home posture.
    """

    def __init__(self, spec: ArmSpec) -> None:
        self.geometry = spec.geometry
        self._q = [float(v) for v in spec.home]
        self._qd = [0.0] * len(self._q)
        self._damping = DLS_DAMPING**2
        self._inv_speed = [1.0 / limit for limit in spec.joint_speed_limits]
        self._lo, self._hi = self.geometry.lower.tolist(), self.geometry.upper.tolist()
        tip = fingertip(self.geometry, self._q)
        self._anchor = (float(tip[0]), float(tip[1]))  # the tip at the last command
        self.saturated = False
        self._tip_x, self._tip_y = self._anchor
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
        tip, jx, jy = tip_and_jacobian_of(self.geometry, self._q)  # re-anchor the integrated tip
        q, lo, hi = self._q, self._lo, self._hi
        n = len(q)
        free: Sequence[int] = range(n)  # the joints not held at a limit
        qd = [0.0] * n
        # Damped least squares, qd = J^T (J J^T + lambda^2 I)^-1 v, over the free joints.
        for _ in range(n):
            a = d = self._damping
            b = 0.0
            for k in free:
                x, y = jx[k], jy[k]
                a, b, d = a + x * x, b + x * y, d + y * y
            det = a * d - b * b
            ux, uy = (d * vx - b * vy) / det, (a * vy - b * vx) / det
            qd = [0.0] * n
            held = []
            for k in free:
                v = qd[k] = jx[k] * ux + jy[k] * uy
                reach = q[k] + v * horizon
                if (reach < lo[k] and v < 0) or (reach > hi[k] and v > 0):
                    held.append(k)
            if not held:
                break
            free = [k for k in free if k not in held]
        # Approach a limit no faster than reaching it exactly at the horizon; then the speed limits.
        qd = [
            min(max(v, (lk - qk) / horizon), (hk - qk) / horizon) for v, qk, lk, hk in zip(qd, q, lo, hi, strict=True)
        ]
        ratio = max([abs(v) * inv for v, inv in zip(qd, self._inv_speed, strict=True)])
        if ratio > 1.0:
            qd = [v / ratio for v in qd]
        self._qd = qd
        self._vx, self._vy = sum(map(operator.mul, jx, qd)), sum(map(operator.mul, jy, qd))
        self._anchor = tip
        self._tip_x, self._tip_y = tip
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
    def q(self) -> Array:
        """The joint angles (rad) as last brought up to date (:meth:`sync`)."""
        return np.array(self._q)

    @property
    def qd(self) -> Array:
        """The joint velocities (rad/s) since the last command."""
        return np.array(self._qd)

    @property
    def tip(self) -> Array:
        """The fingertip (table frame, m) at the last command (forward kinematics of its posture)."""
        return np.array(self._anchor)

    @property
    def tip_velocity(self) -> Array:
        """The tip's velocity (table frame, m/s) since the last command."""
        return np.array([self._vx, self._vy])

    @property
    def moving(self) -> bool:
        """Whether the tip has a velocity (``tip_velocity.any()``)."""
        return bool(self._vx or self._vy)

    def joints(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """The joint angles and velocities now, :attr:`q` brought up to date first (:meth:`sync`)."""
        self.sync()
        return tuple(self._q), tuple(self._qd)

    @property
    def posture(self) -> Array:
        """The joint angles now, without bringing :attr:`q` up to date: a run does that at set times
        only (the next command, a joint reading, the scene), so that it stays the same to the last bit."""
        e = self._elapsed
        return np.array([q + v * e for q, v in zip(self._q, self._qd, strict=True)])

    def sync(self) -> None:
        """Bring the joint angles up to date (they move at ``qd`` since the last command)."""
        if self._elapsed:
            e = self._elapsed
            self._q = [q + v * e for q, v in zip(self._q, self._qd, strict=True)]
            self._elapsed = 0.0
