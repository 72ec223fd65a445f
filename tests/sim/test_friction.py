"""Table and finger friction of the simulator: break-away, sliding, slip at the cone edge, coasting."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from simdrive import approach, behind, drive, trial

from pushcli.model.limit_surface import GRAVITY
from pushcli.sim.world import World

ICETEA = trial("start=[0.6, 0.0, 0.0]")
MASS = ICETEA.object.mass
MU_S, MU_K = ICETEA.object.table.static, ICETEA.object.table.kinetic  # paper Table I, ice tea


def test_ramped_push_breaks_away_at_mu_s_and_slides_at_mu_k() -> None:
    world = World(ICETEA)
    approach(world, behind(ICETEA, 0.0, gap=0.001))
    # 2 mm/s into the spring: the force ramps at about K v = 0.8 N/s until the box breaks away.
    samples = drive(world, np.array([0.002, 0.0]), 4.0)
    force = np.hypot(samples[:, 6], samples[:, 7])
    moving = np.flatnonzero(samples[:, 10] == 0)
    assert len(moving) > 0, "the box never broke away"
    breakaway = force[moving[0] - 1 : moving[0] + 1].max()
    assert breakaway == pytest.approx(MU_S * MASS * GRAVITY, rel=0.02)
    # The finger keeps pushing slowly, at 5 mm/s: the box must keep sliding, not stick and slip,
    # at the kinetic force. (At 2 mm/s, below mu_k g dt = 4.4 mm/s per step, it also slides but
    # the force reads 2.5 % low: a time-step effect of the 600 Hz simulator.)
    sliding = drive(world, np.array([0.005, 0.0]), 4.0)[120:]  # skip the first second
    assert (sliding[:, 10] == 0).mean() > 0.95, "the box should slide, not stick"
    assert np.hypot(sliding[:, 6], sliding[:, 7]).mean() == pytest.approx(MU_K * MASS * GRAVITY, rel=0.02)


def test_finger_outside_the_cone_slides_with_the_force_on_the_kinetic_edge() -> None:
    world = World(ICETEA)
    finger_mu = ICETEA.object.finger.kinetic
    approach(world, behind(ICETEA, -0.02, gap=-0.0005))  # 0.5 mm into the face: a light press
    # Along the face, barely into it: far outside the friction cone; the box must stay put.
    samples = drive(world, np.array([0.0005, 0.01]), 2.0)[60:]
    touching = samples[samples[:, 8] > 0]
    assert len(touching) > 60 and touching[:, 9].all(), "the finger should slide on the face"
    assert (touching[:, 10] == 1).all(), "the light press must not move the box"
    normal, tangential = touching[:, 6], np.abs(touching[:, 7])  # the -x face: normal along +x
    angle = np.arctan2(tangential, normal)
    assert np.median(angle) == pytest.approx(math.atan(finger_mu), rel=0.05)


@pytest.mark.parametrize("coast_first", [False, True])
def test_untouched_object_does_not_drift(coast_first: bool) -> None:
    world = World(ICETEA)
    if coast_first:  # come to rest by friction, then nothing may creep
        world.apply_impulse((MASS * 0.1, MASS * 0.03), (0.01, 0.02))
        for _ in range(int(2.0 / world.dt)):
            world.step()
        assert world.table.stuck
    start = world.object_pose
    for _ in range(int(10.0 / world.dt)):
        world.step()
    assert np.hypot(world.object_pose[0] - start[0], world.object_pose[1] - start[1]) < 1e-6
    assert abs(world.object_pose[2] - start[2]) < 1e-6


def test_offset_centre_of_mass() -> None:
    """Frame O stays at the footprint centroid; impulses act about the centre of mass."""
    offset = (0.02, 0.01)
    spec = trial("start=[0.6, 0.05, 0.5]", f"object.com_offset=[{offset[0]}, {offset[1]}]")
    world = World(spec)
    assert world.object_pose == pytest.approx((0.6, 0.05, 0.5), abs=1e-12)
    # An impulse aimed through the centre of mass translates the box without turning it ...
    com_O = np.array(offset)
    world.apply_impulse((MASS * 0.2, 0.0), tuple(com_O))
    assert abs(world.object.angular_velocity) < 1e-9
    # ... and it coasts the friction distance of its speed.
    start = world.object_pose
    for _ in range(int(3.0 / world.dt)):
        world.step()
    assert world.object_pose[0] - start[0] == pytest.approx(0.2**2 / (2 * MU_K * GRAVITY), rel=0.03)
    assert world.object_pose[2] == pytest.approx(0.5, abs=1e-9)


@pytest.mark.parametrize("speed", [0.02, 0.05, 0.2, 0.5])
def test_struck_object_coasts_the_friction_distance(speed: float) -> None:
    world = World(ICETEA)
    world.apply_impulse((MASS * speed, 0.0), (0.0, 0.0))  # through the centre of mass: no turning
    start = world.object_pose
    for _ in range(int(3.0 / world.dt)):
        world.step()
    assert world.table.stuck
    distance = world.object_pose[0] - start[0]
    assert distance == pytest.approx(speed**2 / (2 * MU_K * GRAVITY), rel=0.03)
    assert abs(world.object_pose[1] - start[1]) < 1e-9


def test_a_weak_strike_does_not_move_a_resting_object() -> None:
    world = World(ICETEA)
    start = world.object_pose
    world.apply_impulse((MU_S * MASS * GRAVITY * world.dt * 0.9, 0.0), (0.0, 0.0))  # below the static limit
    for _ in range(60):
        world.step()
    assert world.object_pose == start and world.table.stuck


def test_friction_never_adds_energy() -> None:
    """A struck box that slides and spins loses kinetic energy at every step until it rests."""
    world = World(ICETEA)
    world.apply_impulse((MASS * 0.3, MASS * 0.1), (0.03, 0.04))  # off the centre: slides and turns
    inertia = world.object.moment
    energies = []
    for _ in range(int(1.0 / world.dt)):
        world.step()
        v, w = world.object.velocity, world.object.angular_velocity
        energies.append(0.5 * MASS * (v.x**2 + v.y**2) + 0.5 * inertia * w**2)
    assert energies[0] > 0 and energies[-1] == 0.0
    assert all(b <= a for a, b in itertools.pairwise(energies))


@pytest.mark.parametrize("direction", [(1.0, 0.0, 0.0), (0.3, 0.1, 4.0), (0.0, 1.0, -8.0), (0.2, -0.5, 1.5)])
def test_static_limit_is_exact_for_mixed_wrenches(direction: tuple[float, float, float]) -> None:
    """A wrench 0.2 % inside the support's limit surface holds, 0.2 % outside breaks away (6:1 box)."""
    from pushcli.model.shapes import Rectangle
    from pushcli.sim.friction import TableFriction
    from pushcli.sim.support import support_grid

    shape = Rectangle((0.30, 0.05))
    table = TableFriction(support_grid(shape, (8, 8)), 0.5, 0.004, ICETEA.object.table)
    d = np.array(direction)
    # The limit surface point whose normal is d: the gradient of the support function h at d.
    _, boundary, _ = table._support(d, table._limit_static)
    dt = 1 / 600
    mass = np.array([0.5, 0.5, 0.004])
    for factor, holds in ((0.998, True), (1.002, False)):
        table.stuck = True
        assert table.hold(factor * boundary * dt / mass, dt) is holds, (factor, direction)


@pytest.mark.parametrize("com_offset", [(0.0, 0.0), (0.04, -0.01)])
def test_quick_static_answer_agrees_with_the_exact_limit(com_offset: tuple[float, float]) -> None:
    """The quick inner bound of TableFriction.hold never holds a wrench the exact test lets go."""
    from pushcli.model.shapes import Rectangle
    from pushcli.sim.friction import TableFriction
    from pushcli.sim.support import support_grid

    shape = Rectangle((0.30, 0.05))
    mass = np.array([0.5, 0.5, 0.004])
    table = TableFriction(support_grid(shape, (8, 8), com_offset), 0.5, 0.004, ICETEA.object.table, com_offset)
    force, moment, _ = table._pure[False]
    rng = np.random.default_rng(0)
    dt = 1 / 600
    quick = 0
    for _ in range(400):
        W = rng.normal(size=3) * np.array([force, force, moment]) * rng.uniform(0.2, 1.2)
        twist = W * dt / mass
        table.stuck = True
        held = table.hold(twist, dt)
        exact = table._margin(W, twist, table._limit_static) >= 0.0
        assert held == exact, W
        quick += np.hypot(W[0], W[1]) / force + abs(W[2]) / moment < 1.0
    assert quick > 50  # the quick answer was tried


def test_sensed_force_is_the_mean_over_the_sampling_interval() -> None:
    """The fingertip sensor reads the contact impulse over its interval, not one step's force.

    While the finger accelerates the sliding box with 120 Hz velocity commands, every command
    kicks the finger's damper: the per-step force is a sawtooth, and a reading at one step sees one
    phase of it. The interval's mean is what moves the box: m dv = (mean force - mu_k m g) dt.
    """
    world = World(ICETEA)
    approach(world, behind(ICETEA, 0.0, gap=0.001))
    drive(world, np.array([0.01, 0.0]), 1.5)  # break away and slide
    world.sensed_force()  # start a fresh interval
    horizon = 5 * world.dt
    readings, steps, speeds = [], [], []
    for k in range(24):
        world.arm.command(np.array([0.01 + 0.0125 * k, 0.0]), horizon)  # 1.5 m/s^2 for 0.2 s
        before = world.object.velocity.x
        per_step = []
        for _ in range(5):
            world.step()
            per_step.append(world.contact.force[0])
        readings.append(world.sensed_force()[0])
        steps.append(per_step)
        speeds.append(world.object.velocity.x - before)
    steps_ = np.array(steps)
    assert np.array(readings) == pytest.approx(steps_.mean(axis=1), rel=1e-9)
    assert np.ptp(steps_[-1]) > 0.05  # the sawtooth within an interval is real
    # Newton over each interval, with the sensed mean force (the box slides throughout).
    dt = 5 * world.dt
    predicted = (np.array(readings) - MU_K * MASS * GRAVITY) * dt / MASS
    assert np.array(speeds)[4:] == pytest.approx(predicted[4:], rel=1e-3, abs=1e-6)
