"""Synthetic MIT push dataset files from a motion known exactly, for the reader's tests.

The push: the dataset's rect1 plate (90 x 90 mm) at rest at ``START``; a probe of radius
``RADIUS`` touching the centre of its -x face pushes it straight along its x axis at ``SPEED`` for
``TRAVEL``, from ``MOVES`` s; before and after, probe and plate rest. The probe applies ``FORCE`` N
along the motion while pushing and nothing at rest; the sensor adds ``OFFSET``. Every stream runs
at 250 Hz on its own clock (the dataset's layout, docs/model.md#the-mit-push-dataset); times are Unix seconds.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Literal

import numpy as np

UNIX = 1_460_000_000.0  # the dataset's times are Unix seconds
START = (0.40, -0.05, 0.5)  # the plate's first pose X_TO (m, m, rad)
HALF = 0.045  # m: rect1's half side (docs/model.md#the-mit-push-dataset)
RADIUS = 0.00475  # m: the probe (docs/model.md#the-mit-push-dataset)
SPEED, TRAVEL, MOVES, DURATION = 0.05, 0.05, 0.3, 1.6  # m/s, m, s, s
FORCE, OFFSET = 2.0, (0.3, -0.2)  # N along the motion; N the sensor adds
RATE = 250.0  # Hz
NAME = "motion_surface=abs_shape=rect1_a=0_v=50_i=0.000_s=0.500_t=0.000"

Convention = Literal["applied", "reaction", "alternating", "flat"]


def travel(t: np.ndarray) -> np.ndarray:
    """How far (m) the probe (and the plate with it) has moved at ``t`` (s since the first sample)."""
    return np.clip((t - MOVES) * SPEED, 0.0, TRAVEL)


def direction() -> np.ndarray:
    """The push's direction in the table frame: the plate's x axis."""
    return np.array([math.cos(START[2]), math.sin(START[2])])


def streams(convention: Convention = "applied", seed: int = 0) -> dict[str, np.ndarray]:
    """The three streams, rows ``[t, a, b, c]``; the force recorded as ``convention`` says."""
    rng = np.random.default_rng(seed)
    u = direction()
    n = int(DURATION * RATE)
    t_tip, t_ft, t_obj = (np.arange(n) / RATE + lag for lag in (0.0004, 0.0012, 0.0021))
    probe0 = np.array(START[:2]) - (HALF + RADIUS) * u  # touching the -x face's centre
    tip = probe0 + travel(t_tip)[:, None] * u
    obj = np.array(START[:2]) + travel(t_obj)[:, None] * u
    moving = (t_ft > MOVES) & (t_ft < MOVES + TRAVEL / SPEED)
    applied = np.where(moving[:, None], FORCE * u, 0.0)
    sign = {"applied": 1.0, "reaction": -1.0, "alternating": 1.0, "flat": 0.0}[convention]
    recorded = sign * applied
    if convention == "alternating":
        recorded *= np.where(np.arange(n) % 2 == 0, 1.0, -1.0)[:, None]
    recorded = recorded + np.asarray(OFFSET) + (rng.normal(0.0, 0.01, (n, 2)) if convention != "flat" else 0.0)
    return {
        "tip_pose": np.column_stack([UNIX + t_tip, tip, np.zeros(n)]),
        "ft_wrench": np.column_stack([UNIX + t_ft, recorded, np.zeros(n)]),
        "object_pose": np.column_stack([UNIX + t_obj, obj, np.full(n, START[2])]),
    }


def write_json(path: Path, data: dict[str, np.ndarray] | dict[str, object]) -> Path:
    """Write streams as the dataset's JSON files hold them (a mapping of lists of rows)."""
    plain = {key: value.tolist() if isinstance(value, np.ndarray) else value for key, value in data.items()}
    path.write_text(json.dumps(plain, allow_nan=True))
    return path


def write_h5(path: Path, data: dict[str, np.ndarray]) -> Path:
    """Write streams as the dataset's HDF5 files hold them (one dataset per stream)."""
    import h5py

    with h5py.File(path, "w") as h5:
        for key, value in data.items():
            h5.create_dataset(key, data=value)
    return path
