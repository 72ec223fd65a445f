"""Drive the simulated world directly with simple fingertip velocity scripts."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pushcli.config import load_trial, parse_override
from pushcli.config.types import TrialSpec
from pushcli.model.se2 import rotate
from pushcli.sim.world import World
from pushcli.streams import Schedule

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
COMMAND_RATE = 120.0  # Hz: a command every 5 steps at the default 600 Hz


def commands(world: World) -> Schedule:
    """When the velocity commands fall, in the world's steps: 120 Hz as the trial loop schedules its
    fingertip samples (evenly at a rate that is a multiple of it: every 5 steps at 600 Hz)."""
    return Schedule(COMMAND_RATE, round(1.0 / world.dt, 6))


def trial(*sets: str) -> TrialSpec:
    """The shipped predict trial with overrides (object, start, ...)."""
    return load_trial(CONFIGS / "trials" / "predict-icetea.yaml", [parse_override(s) for s in sets])


def approach(world: World, target: np.ndarray, speed: float = 0.05, settle: float = 0.3) -> None:
    """Move the fingertip to a point (table frame) and let it settle there."""
    due = commands(world)
    k = 0
    while True:
        if due.due(k):
            horizon = (due.next - k) * world.dt  # until the next command
            d = target - world.arm.tip
            dist = float(np.hypot(*d))
            if dist < 1e-5:
                break
            world.arm.command(d / dist * min(speed, dist / (4 * horizon)), horizon)
        world.step()
        k += 1
        assert k < 60 * 600, "the fingertip did not reach its target"
    world.arm.command([0.0, 0.0], horizon)
    for _ in range(int(settle / world.dt)):
        world.step()


def behind(spec: TrialSpec, offset: float, gap: float = 0.005) -> np.ndarray:
    """A fingertip point a gap behind the object's -x side (in its start frame), offset along y."""
    shape, start = spec.object.shape, np.asarray(spec.start)
    x_min = rotate(start[2], shape.vertices)[:, 0].min()
    return start[:2] + np.array([x_min - spec.robot.finger.radius - gap, offset])


def drive(world: World, velocity: np.ndarray, seconds: float) -> np.ndarray:
    """Command a constant fingertip velocity; return samples at 120 Hz (at each command).

    Columns: t, object x, y, theta, finger x, y, force x, y, touching, slipping, stuck.
    """
    due = commands(world)
    rows = []
    for k in range(round(seconds / world.dt)):
        if due.due(k):
            world.arm.command(velocity, (due.next - k) * world.dt)
            c = world.contact
            rows.append(
                (
                    k * world.dt,
                    *world.object_pose,
                    *world.finger_position,
                    *c.force,
                    c.touching,
                    c.slipping,
                    world.table.stuck,
                )
            )
        world.step()
    return np.array(rows, dtype=float)
