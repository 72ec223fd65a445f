"""Simulated sensors: the fingertip (position and force) and the camera (object pose).

Each sensor draws from its own generator, so changing one sensor's noise or rate leaves the
other's draws untouched; a sensor draws the same numbers whether or not a frame is dropped.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from pushcli.config.types import CameraSpec, FingertipSensorSpec
from pushcli.streams import NS, Fingertip, Pose2D

#: Fingertip measurements whose noise is drawn at once (numpy's per-call cost dominates one's four).
NOISE_BLOCK = 128


class FingertipSensor:
    """Fingertip centre and the force it applies to what it touches, table frame, with noise.

    Parameters
    ----------
    spec : FingertipSensorSpec
        Rate and noise (standard deviations).
    rng : numpy.random.Generator
        This sensor's own generator.
    """

    def __init__(self, spec: FingertipSensorSpec, rng: np.random.Generator) -> None:
        self._scale = np.array([spec.position_noise, spec.position_noise, spec.force_noise, spec.force_noise])
        self._rng = rng
        self._noise: list[list[float]] = []  # the noise of the coming measurements, the next last

    def measure(self, t: int, position: tuple[float, float], force: tuple[float, float]) -> Fingertip:
        """Return one measurement at time ``t`` (ns) of the true position (m) and force (N)."""
        if not self._noise:
            # Drawn NOISE_BLOCK measurements ahead: the generator's normals come one after the
            # other however many are asked for at once, so each measurement's are the same.
            block = self._rng.standard_normal((NOISE_BLOCK, 4)) * self._scale
            self._noise = block.tolist()[::-1]
        n = self._noise.pop()
        return Fingertip(t, position[0] + n[0], position[1] + n[1], force[0] + n[2], force[1] + n[3])


class Camera:
    """Object poses with Gaussian noise and a constant bias, delivered late, sometimes lost.

    Parameters
    ----------
    spec : CameraSpec
        Rate, noise, bias, latency and dropout probability.
    rng : numpy.random.Generator
        This sensor's own generator.
    """

    def __init__(self, spec: CameraSpec, rng: np.random.Generator) -> None:
        self._scale = np.array([spec.position_noise, spec.position_noise, spec.angle_noise])
        self._bias = spec.bias
        self._latency = round(spec.latency * NS)
        self._dropout = spec.dropout
        self._rng = rng
        self._queue: deque[tuple[int, Pose2D]] = deque()
        self.captured = 0
        self.dropped = 0

    def capture(self, t: int, pose: tuple[float, float, float]) -> None:
        """Take a picture at time ``t`` (ns) of the object at its true pose; it arrives ``latency`` later."""
        noise = (self._rng.standard_normal(3) * self._scale).tolist()
        lost = bool(self._rng.random() < self._dropout)
        self.captured += 1
        if lost:
            self.dropped += 1
            return
        b = self._bias
        seen = Pose2D(t, pose[0] + b[0] + noise[0], pose[1] + b[1] + noise[1], pose[2] + b[2] + noise[2])
        self._queue.append((t + self._latency, seen))

    @property
    def next_delivery(self) -> int | None:
        """When the next pose arrives (ns), or None when none is on its way."""
        return self._queue[0][0] if self._queue else None

    def deliveries(self, now: int) -> list[Pose2D]:
        """Poses that have arrived by ``now`` (ns), oldest first; each stamped with its capture time."""
        out = []
        while self._queue and self._queue[0][0] <= now:
            out.append(self._queue.popleft()[1])
        return out
