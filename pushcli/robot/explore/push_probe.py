"""A pushing probe: touch the object's -x face at its centre, load it slowly until it breaks away,
then slide it at a steady speed (the table-friction action of paper Sec. V).

A robot-side stack: it sees the camera's object pose, its own joints and the fingertip sensor,
and records what the estimators need. It assumes the straight way from the fingertip to a point
behind the face is clear of the object (true from the arm's home for the shipped trials).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pushcli.model.arm import ArmGeometry, fingertip
from pushcli.model.se2 import rotate, transform_points
from pushcli.model.shapes import Shape
from pushcli.streams import FingerCommand, Fingertip, JointState, Pose2D


@dataclass
class ProbeRecord:
    """What the probe measured, phase by phase: rows of (t s, force along the push N, advance m)."""

    load: list[tuple[float, float, float]] = field(default_factory=list)
    slide: list[tuple[float, float, float]] = field(default_factory=list)

    def arrays(self, phase: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Times, forces and advances of a phase as arrays."""
        rows = np.asarray(getattr(self, phase), dtype=float).reshape(-1, 3)
        return rows[:, 0], rows[:, 1], rows[:, 2]


class PushProbe:
    """Touch, load and slide, using only sensor messages (see :class:`~pushcli.robot.base.RobotStack`).

    Parameters
    ----------
    shape : Shape
        The object's footprint (from vision, as the paper assumes).
    arm : ArmGeometry
        The robot's own kinematics.
    radius : float
        Fingertip radius (m).
    force_noise : float
        The fingertip force sensor's noise (N, std): contact is a force above 5 of these.
    period : float
        Time between commands (s).
    load_speed, slide_speed : float
        Fingertip speed (m/s) while loading the resting object and while sliding it.
    slide_distance : float
        How far (m) to slide the object once it moves.
    frames : int
        Camera poses averaged before aiming (the object rests meanwhile).
    """

    def __init__(
        self,
        shape: Shape,
        arm: ArmGeometry,
        radius: float,
        force_noise: float,
        period: float,
        load_speed: float = 0.002,
        slide_speed: float = 0.008,
        slide_distance: float = 0.02,
        frames: int = 30,
    ) -> None:
        self._shape, self._arm, self._radius = shape, arm, radius
        self._threshold = 5.0 * force_noise
        self._period = period
        self._load_speed, self._slide_speed, self._slide_distance = load_speed, slide_speed, slide_distance
        self.phase = "wait"  # wait, approach, touch, load, slide, done
        self.record = ProbeRecord()
        self._pose: Pose2D | None = None
        self._tip: np.ndarray | None = None
        self._force = np.zeros(2)
        self._direction = np.zeros(2)
        self._target = np.zeros(2)
        self._contact = np.zeros(2)
        self._poses: list[tuple[float, float, float]] = []
        self._frames = frames

    @property
    def done(self) -> bool:
        """The probe has finished (or given up)."""
        return self.phase == "done"

    def on_camera(self, msg: Pose2D) -> None:
        """Collect the object's poses while waiting (their mean aims the push through the centre)."""
        self._pose = msg
        if self.phase == "wait":
            self._poses.append((msg.x, msg.y, msg.theta))

    def on_joints(self, msg: JointState) -> None:
        """Where the arm's tip is."""
        self._tip = fingertip(self._arm, msg.q)

    def on_fingertip(self, msg: Fingertip) -> None:
        """Record the force along the push and the advance since contact."""
        self._force = np.array([msg.fx, msg.fy])
        if self.phase not in ("load", "slide"):
            return
        along = float(self._force @ self._direction)
        advance = float((np.array([msg.x, msg.y]) - self._contact) @ self._direction)
        getattr(self.record, self.phase).append((msg.t / 1e9, along, advance))

    def _toward(self, target: np.ndarray, speed: float) -> tuple[float, float]:
        assert self._tip is not None
        d = target - self._tip
        distance = float(np.hypot(*d))
        v = d / distance * min(speed, distance / (2.0 * self._period)) if distance > 1e-9 else np.zeros(2)
        return float(v[0]), float(v[1])

    def command(self, t: int) -> FingerCommand:
        """The next fingertip velocity, by phase."""
        if self._tip is None or self.phase == "done":
            return FingerCommand(t, 0.0, 0.0)
        if self.phase == "wait":
            if len(self._poses) < self._frames:
                return FingerCommand(t, 0.0, 0.0)
            # Off-centre pushes break the object away early (it turns): average out camera noise.
            pose = np.mean(np.asarray(self._poses), axis=0)
            x_min = float(self._shape.vertices[:, 0].min())
            self._direction = rotate(pose[2], (1.0, 0.0))
            self._target = transform_points(pose, (x_min - self._radius - 0.02, 0.0))
            self.phase = "approach"
        if self.phase == "approach":
            if float(np.hypot(*(self._target - self._tip))) < 5e-4:
                self.phase = "touch"
            else:
                return FingerCommand(t, *self._toward(self._target, 0.05))
        if self.phase == "touch":
            if float(np.hypot(*self._force)) > self._threshold:
                self._contact = self._tip.copy()
                self.phase = "load"
            else:
                v = self._direction * 0.01
                return FingerCommand(t, float(v[0]), float(v[1]))
        if self.phase == "load":
            advance = self.record.load[-1][2] if self.record.load else 0.0
            if advance > 0.003:  # the fingertip advances: the object slides
                self.phase = "slide"
            else:
                v = self._direction * self._load_speed
                return FingerCommand(t, float(v[0]), float(v[1]))
        if self.phase == "slide":
            advance = self.record.slide[-1][2] if self.record.slide else 0.0
            if advance > 0.003 + self._slide_distance:
                self.phase = "done"
                return FingerCommand(t, 0.0, 0.0)
            v = self._direction * self._slide_speed
            return FingerCommand(t, float(v[0]), float(v[1]))
        return FingerCommand(t, 0.0, 0.0)
