"""Run metrics computed from recorded streams (DESIGN §6).

The same functions make the summary a run writes when it ends and the numbers ``pushcli
analyze`` recomputes from its log, so the two can never disagree.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike


def simulate_metrics(truth_object: ArrayLike, fingertip_force: ArrayLike) -> dict[str, Any]:
    """The metrics of ``pushcli simulate``.

    Parameters
    ----------
    truth_object : array_like, shape (n, 3)
        The object's true pose samples in time order (``/truth/object``).
    fingertip_force : array_like, shape (m, 2)
        The measured fingertip force samples (``/sensors/fingertip``), N.

    Returns
    -------
    dict
        ``object_travel_m`` (straight distance from the first to the last pose),
        ``object_rotation_rad`` (last minus first orientation) and ``max_finger_force_n`` (the
        largest measured force magnitude).
    """
    poses = np.asarray(truth_object, dtype=float).reshape(-1, 3)
    forces = np.asarray(fingertip_force, dtype=float).reshape(-1, 2)
    if len(poses) == 0:
        travel = rotation = 0.0
    else:
        first, last = poses[0], poses[-1]
        travel = math.hypot(float(last[0] - first[0]), float(last[1] - first[1]))
        rotation = float(last[2] - first[2])
    peak = float(np.max(np.hypot(forces[:, 0], forces[:, 1]))) if len(forces) else 0.0
    return {"object_travel_m": travel, "object_rotation_rad": rotation, "max_finger_force_n": peak}
