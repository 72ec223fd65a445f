"""The finger's free flight: while the object rests and the finger is clear of it, the world steps the
finger itself instead of pymunk, and a run stays the same to the last bit."""

from __future__ import annotations

import numpy as np
import pytest
from simdrive import behind, trial

from pushcli.config.types import TrialSpec
from pushcli.sim.world import World

COMMAND_EVERY = 5  # steps between velocity commands

#: The finger's path, (direction in the object's start frame, speed m/s, seconds) after it reached a
#: point behind the object's -x face: it touches the resting object and leaves at once, pushes,
#: leaves, comes back and pushes again, leaves sideways and turns back at the corner, and passes
#: the object along its side.
SCRIPT = (
    ((1.0, 0.0), 0.02, 0.55),  # a light touch: the object stays at rest
    ((-1.0, 0.0), 0.7, 0.02),  # gone at once: clear of the object while pymunk still caches the contact
    ((1.0, 0.0), 0.3, 0.05),  # and back
    ((1.0, 0.0), 0.05, 0.6),  # touch and push: the object breaks away and slides
    ((-1.0, 0.0), 0.1, 0.4),  # leave: the object comes to rest, the finger flies
    ((1.0, 0.0), 0.1, 0.6),  # back: touch again and push
    ((-1.0, 0.0), 0.7, 0.02),  # leave quickly: clear of the object while pymunk still caches the contact
    ((0.0, 0.0), 0.0, 0.05),
    ((1.0, 0.0), 0.3, 0.3),  # and back
    ((-1.0, -1.0), 0.1, 0.5),  # away, down and round the corner
    ((1.0, 1.0), 0.1, 0.7),  # at the corner, diagonally
    ((-1.0, 0.0), 0.1, 0.3),
    ((0.0, 1.0), 0.15, 1.0),  # past the object's -x face, near it
)


def _run(world: World, spec_trial: TrialSpec, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Drive the world along SCRIPT (commands jittered by ``rng``); every step's state, the readings at
    every command, the steps the finger flew, and the contacts made."""
    horizon = COMMAND_EVERY * world.dt
    start = np.asarray(spec_trial.start)
    c, s = np.cos(start[2]), np.sin(start[2])
    rows: list[tuple[float, ...]] = []
    readings: list[tuple[float, ...]] = []  # the force sensed, the joints: at each command
    flown, contacts, touching = 0, 0, False

    def record() -> None:
        nonlocal flown, contacts, touching
        flown += world._flying is not None
        contacts += world.contact.touching and not touching
        touching = world.contact.touching
        rows.append(
            (
                *world.finger_position,
                *world.finger_velocity,
                *world.object_pose,
                *world.contact.force,
                world.contact.touching,
                world.contact.slipping,
                world.object_at_rest,
            )
        )

    # To the point behind the object, from the arm's home: far, then near.
    target = behind(spec_trial, 0.0, gap=0.01)
    for k in range(round(2.0 / world.dt)):
        if k % COMMAND_EVERY == 0:
            d = target - world.arm.tip
            world.arm.command(d / horizon / 8, horizon)
            if k % (4 * COMMAND_EVERY) == 0:
                world.sensed_force()
        world.step()
        record()
    for (dx, dy), speed, seconds in SCRIPT:
        direction = np.array([c * dx - s * dy, s * dx + c * dy])
        for k in range(round(seconds / world.dt)):
            if k % COMMAND_EVERY == 0:
                jitter = rng.normal(0.0, 0.002, 2)
                world.arm.command(direction * speed + jitter, horizon)
                readings.append((*world.sensed_force(), *world.arm.q, *world.arm.qd))
            world.step()
            record()
    return np.array(rows, dtype=float), np.array(readings), flown, contacts


@pytest.mark.parametrize("rate", [360.0, 600.0])
def test_free_flight_changes_nothing(rate: float) -> None:
    spec = trial(f"sim.rate={rate}")
    pymunk_only = World(spec)
    pymunk_only.free_flight = False
    flying = World(spec)
    rows, readings, never, contacts = _run(pymunk_only, spec, np.random.default_rng(3))
    flown_rows, flown_readings, flown, flown_contacts = _run(flying, spec, np.random.default_rng(3))
    assert never == 0
    assert contacts >= 3 and flown_contacts == contacts, "the path should touch the object several times"
    assert flown > 0.3 * len(rows), "the finger should fly most of the way to the object"
    assert rows.shape == flown_rows.shape
    same = (rows == flown_rows).all(axis=1)
    assert same.all(), f"the runs differ from step {np.argmin(same)} on"
    assert np.array_equal(readings, flown_readings)
