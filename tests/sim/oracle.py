"""The exact quasi-static oracle (docs/model.md#the-exact-quasi-static-oracle) and its pushes.

The oracle is written here, independently of the simulator and of the paper's ellipsoid: with
the finger sticking at contact point c and moving at v_c, the object twist is
v_o = v_c - omega x c, and omega is the root of the moment of the support friction about c
(the finger applies no torque), integrated over a fine grid of uniform pressure.

``test_oracle.py`` asserts the simulator within the Simulator issue's bars on the cases below;
``bench/gym_rates.py`` measures the same cases at other physics rates (``sim.rate`` overrides).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from simdrive import CONFIGS, approach, behind, drive, trial

from pushcli.config.types import TrialSpec
from pushcli.model.shapes import Shape
from pushcli.sim.world import World

HEX_FACE_TO_MINUS_X = np.pi / 6  # turns the hexagon so that a face, not a corner, faces -x

#: The paper's boxes and the hexagon: object, contact offset (m), start angle (rad).
BOX_CASES = [
    ("icetea", 0.0, 0.0),
    ("icetea", 0.02, 0.0),
    ("coffee", -0.015, 0.0),
    ("cereal", 0.0, 0.0),
    ("cereal", 0.01, 0.0),
    ("mcube-hex", 0.0, HEX_FACE_TO_MINUS_X),
    ("mcube-hex", 0.02, HEX_FACE_TO_MINUS_X),
]

PENTAGON = [
    [round(float(0.05 * np.cos(a)), 6), round(float(0.05 * np.sin(a)), 6)] for a in np.radians([180, 252, 324, 36, 108])
]

#: Other shapes, with another mass and friction: shape, contact offset (m), start angle (rad).
SHAPE_CASES = [
    (f"{{type: polygon, vertices: {PENTAGON}}}", 0.01, np.radians(36)),  # a face towards -x
    ("{type: rectangle, size: [0.03, 0.15]}", 0.003, 0.0),  # 5:1, pushed on a long side
    ("{type: rectangle, size: [0.15, 0.03]}", 0.005, 0.0),  # 5:1, pushed on a short side
]
SHAPE_FRICTION = "{table: {static: 0.5, kinetic: 0.45}, finger: {static: 0.8, kinetic: 0.7}}"
SHAPE_MASS = 0.7  # kg


def box_trial(obj: str, theta: float, *sets: str) -> TrialSpec:
    """A case of BOX_CASES: the object config at the start angle (more overrides after)."""
    return trial(f"object={CONFIGS / 'objects' / obj}.yaml", f"start=[0.6, 0.0, {theta}]", *sets)


def shape_trial(shape: str, theta: float, *sets: str) -> TrialSpec:
    """A case of SHAPE_CASES: the shape, mass and friction at the start angle (more overrides after)."""
    return trial(
        f"object.shape={shape}",
        f"start=[0.6, 0.0, {theta}]",
        f"object.mass={SHAPE_MASS}",
        f"object.friction={SHAPE_FRICTION}",
        *sets,
    )


def fine_support(shape: Shape, n: int = 80) -> np.ndarray:
    v = shape.vertices
    lo, hi = v.min(axis=0), v.max(axis=0)
    xs = lo[0] + (np.arange(n) + 0.5) * (hi[0] - lo[0]) / n
    ys = lo[1] + (np.arange(n) + 0.5) * (hi[1] - lo[1]) / n
    points = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    inside = np.ones(len(points), dtype=bool)
    for a, b in zip(v, np.roll(v, -1, axis=0), strict=True):
        inside &= (b[0] - a[0]) * (points[:, 1] - a[1]) - (b[1] - a[1]) * (points[:, 0] - a[0]) >= 0
    return points[inside]


def moment_about_contact(points: np.ndarray, c: np.ndarray, v_c: np.ndarray, omega: float) -> float:
    d = points - c
    vx, vy = v_c[0] - omega * d[:, 1], v_c[1] + omega * d[:, 0]
    speed = np.hypot(vx, vy) + 1e-300
    return float(np.sum(d[:, 0] * (-vy / speed) - d[:, 1] * (-vx / speed)))


def oracle_omega(points: np.ndarray, c: np.ndarray, v_c: np.ndarray) -> float:
    bound = 200.0 * float(np.hypot(*v_c))  # rad/s: far beyond any turning rate of these pushes
    lo, hi = -bound, bound
    f_lo = moment_about_contact(points, c, v_c, lo)
    assert f_lo * moment_about_contact(points, c, v_c, hi) < 0
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        f_mid = moment_about_contact(points, c, v_c, mid)
        if f_mid * f_lo > 0:
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def integrate_oracle(shape: Shape, samples: np.ndarray, every: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Replay the recorded finger path on the oracle from the first contact; return (start, end) poses."""
    points = fine_support(shape)
    first = int(np.flatnonzero(samples[:, 8] > 0)[0])
    rows = samples[first::every]
    pose = rows[0, 1:4].copy()
    for now, nxt in itertools.pairwise(rows):
        dt = nxt[0] - now[0]
        c_, s_ = np.cos(pose[2]), np.sin(pose[2])
        to_object = np.array([[c_, s_], [-s_, c_]])
        finger_O = to_object @ (now[4:6] - pose[:2])
        c = shape.closest_boundary_point(finger_O).point
        v_c = to_object @ ((nxt[4:6] - now[4:6]) / dt)
        if np.hypot(*v_c) < 1e-9:
            continue  # the finger rests: so does the quasi-static object
        omega = oracle_omega(points, c, v_c)
        v_o = v_c - omega * np.array([-c[1], c[0]])
        mid = pose[2] + 0.5 * omega * dt
        pose[:2] += np.array([[np.cos(mid), -np.sin(mid)], [np.sin(mid), np.cos(mid)]]) @ v_o * dt
        pose[2] += omega * dt
    return rows[0, 1:4], pose


@dataclass
class OraclePush:
    """A straight push in the simulator and the same finger path on the oracle."""

    samples: np.ndarray  # drive()'s columns
    start: np.ndarray  # the object's pose at the first contact
    oracle: np.ndarray  # the oracle's final pose
    sim: np.ndarray  # the simulator's final pose

    @property
    def touched(self) -> bool:
        return bool(self.samples[:, 8].any())

    @property
    def sticking(self) -> bool:
        """The finger stuck throughout the contact (the oracle assumes it)."""
        return not self.samples[self.samples[:, 8] > 0, 9].any()

    @property
    def travel(self) -> float:
        return float(np.hypot(*(self.sim[:2] - self.start[:2])))

    @property
    def rotation(self) -> float:
        return abs(float(self.sim[2] - self.start[2]))

    @property
    def position_error(self) -> float:
        return float(np.hypot(*(self.sim[:2] - self.oracle[:2])))

    @property
    def position_tolerance(self) -> float:
        """The Simulator issue's bar: 2 mm + 3 % of the travel."""
        return 0.002 + 0.03 * self.travel

    @property
    def angle_error(self) -> float:
        return abs(float(self.sim[2] - self.oracle[2]))

    @property
    def angle_tolerance(self) -> float:
        """The Simulator issue's bar: max(1 deg, 5 % of the rotation)."""
        return max(float(np.radians(1.0)), 0.05 * self.rotation)

    @property
    def passes(self) -> bool:
        """Every assertion of test_oracle.py holds."""
        return (
            self.touched
            and self.sticking
            and self.position_error <= self.position_tolerance
            and self.angle_error <= self.angle_tolerance
            and self.travel > 0.03
        )


def oracle_push(spec: TrialSpec, offset: float) -> OraclePush:
    """Push the trial's object straight along +x at 2 cm/s for 2.5 s (about 4.5 cm of pushing), the
    finger ``offset`` along y from its centre line; replay the finger path on the oracle."""
    world = World(spec)
    approach(world, behind(spec, offset))
    samples = drive(world, np.array([0.02, 0.0]), 2.5)
    sim = samples[-1, 1:4]
    if not samples[:, 8].any():
        return OraclePush(samples, sim, sim, sim)
    start, oracle = integrate_oracle(spec.object.shape, samples)
    return OraclePush(samples, start, oracle, sim)
