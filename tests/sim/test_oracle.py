"""The simulated object against an exact quasi-static solution (docs/model.md#the-exact-quasi-static-oracle).

The oracle is written here, independently of the simulator and of the paper's ellipsoid: with
the finger sticking at contact point c and moving at v_c, the object twist is
v_o = v_c - omega x c, and omega is the root of the moment of the support friction about c
(the finger applies no torque), integrated over a fine grid of uniform pressure.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from simdrive import CONFIGS, approach, behind, drive, trial

from pushcli.model.shapes import Shape
from pushcli.sim.world import World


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


HEX_FACE_TO_MINUS_X = np.pi / 6  # turns the hexagon so that a face, not a corner, faces -x


@pytest.mark.parametrize(
    ("obj", "offset", "theta"),
    [
        ("icetea", 0.0, 0.0),
        ("icetea", 0.02, 0.0),
        ("coffee", -0.015, 0.0),
        ("cereal", 0.0, 0.0),
        ("cereal", 0.01, 0.0),
        ("mcube-hex", 0.0, HEX_FACE_TO_MINUS_X),
        ("mcube-hex", 0.02, HEX_FACE_TO_MINUS_X),
    ],
)
def test_simulator_matches_the_quasi_static_oracle(obj: str, offset: float, theta: float) -> None:
    spec = trial(f"object={CONFIGS / 'objects' / obj}.yaml", f"start=[0.6, 0.0, {theta}]")
    world = World(spec)
    approach(world, behind(spec, offset))
    samples = drive(world, np.array([0.02, 0.0]), 2.5)  # 2 cm/s for 2.5 s: about 4.5 cm of pushing
    assert samples[:, 8].any(), "the finger never touched the object"
    assert not samples[samples[:, 8] > 0, 9].any(), "the oracle assumes a sticking finger"
    start, oracle = integrate_oracle(spec.object.shape, samples)
    sim = samples[-1, 1:4]
    travel = float(np.hypot(*(sim[:2] - start[:2])))
    rotation = abs(float(sim[2] - start[2]))
    # Bars of the Simulator issue: 2 mm + 3 % of travel; max(1 deg, 5 % of the rotation).
    assert np.hypot(*(sim[:2] - oracle[:2])) <= 0.002 + 0.03 * travel
    assert abs(sim[2] - oracle[2]) <= max(np.radians(1.0), 0.05 * rotation)
    assert travel > 0.03  # the push really moved the object


PENTAGON = [
    [round(float(0.05 * np.cos(a)), 6), round(float(0.05 * np.sin(a)), 6)] for a in np.radians([180, 252, 324, 36, 108])
]


@pytest.mark.parametrize(
    ("shape", "offset", "theta"),
    [
        (f"{{type: polygon, vertices: {PENTAGON}}}", 0.01, np.radians(36)),  # a face towards -x
        ("{type: rectangle, size: [0.03, 0.15]}", 0.003, 0.0),  # 5:1, pushed on a long side
        ("{type: rectangle, size: [0.15, 0.03]}", 0.005, 0.0),  # 5:1, pushed on a short side
    ],
)
def test_oracle_on_other_shapes_masses_and_friction(shape: str, offset: float, theta: float) -> None:
    friction = "{table: {static: 0.5, kinetic: 0.45}, finger: {static: 0.8, kinetic: 0.7}}"
    spec = trial(
        f"object.shape={shape}", f"start=[0.6, 0.0, {theta}]", "object.mass=0.7", f"object.friction={friction}"
    )
    world = World(spec)
    approach(world, behind(spec, offset))
    samples = drive(world, np.array([0.02, 0.0]), 2.5)
    assert not samples[samples[:, 8] > 0, 9].any(), "the oracle assumes a sticking finger"
    start, oracle = integrate_oracle(spec.object.shape, samples)
    sim = samples[-1, 1:4]
    travel = float(np.hypot(*(sim[:2] - start[:2])))
    assert travel > 0.03
    assert np.hypot(*(sim[:2] - oracle[:2])) <= 0.002 + 0.03 * travel
    assert abs(sim[2] - oracle[2]) <= max(np.radians(1.0), 0.05 * abs(float(sim[2] - start[2])))
