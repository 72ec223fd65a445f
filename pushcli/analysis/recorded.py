"""A run's recorded streams in memory: what its metrics and its figure read.

One form online and offline: :class:`~pushcli.runner.record.Recorder` keeps it as a run goes, and
:func:`pushcli.runner.offline.recorded` reads it from a log, with times computed the same way (the
integer nanoseconds of the log divided by 10^9), so that a log's metrics recomputed are the run's
to the last bit.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

Array = np.ndarray

#: The ``/events`` texts between which the finger slips along the object (docs/log.md#events).
SLIPS, STICKS = "finger slips", "finger sticks"


def _rows(values: ArrayLike, width: int) -> Array:
    return np.asarray(values, dtype=float).reshape(-1, width)


@dataclass(frozen=True)
class Recorded:
    """A run's streams as rows in time order, each with its time (s) first.

    ``force`` and ``finger_path`` are views of these; :meth:`of` builds one from rows of any
    array-like kind (an empty stream has no rows).
    """

    truth: Array  # /truth/object: t, x, y, theta
    finger: Array  # /truth/finger: t, x, y
    fingertip: Array  # /sensors/fingertip: t, x, y, fx, fy
    camera: Array  # /sensors/camera: capture time, x, y, theta
    prediction: Array  # /predict/object: t, x, y, theta
    phases: list[tuple[float, str]]  # /control/command: t, the program's phase
    slips: tuple[tuple[float, float], ...] = field(default=())  # (start, end) s of the finger slipping

    @classmethod
    def of(
        cls,
        truth: ArrayLike,
        finger: ArrayLike,
        fingertip: ArrayLike,
        camera: ArrayLike,
        prediction: ArrayLike,
        phases: list[tuple[float, str]],
        events: Iterable[tuple[float, str]] = (),
    ) -> Recorded:
        """From rows, and the run's events as (t s, text) in time order (for the slips: a slip
        still going at the end ends at the last truth sample; without truth it is left out)."""
        truth_rows = _rows(truth, 4)
        end = float(truth_rows[-1, 0]) if len(truth_rows) else None
        return cls(
            truth_rows,
            _rows(finger, 3),
            _rows(fingertip, 5),
            _rows(camera, 4),
            _rows(prediction, 4),
            phases,
            slip_intervals(events, end),
        )

    @property
    def force(self) -> Array:
        """The measured fingertip force: t, fx, fy (N), shape (n, 3)."""
        return self.fingertip[:, [0, 3, 4]]

    @property
    def finger_measured(self) -> bool:
        """The run has no finger truth (imported real data): its finger is the fingertip sensor's."""
        return not len(self.finger) and bool(len(self.fingertip))

    @property
    def finger_path(self) -> Array:
        """The finger's centre (t, x, y): its truth, or where there is none the sensor's position."""
        return self.fingertip[:, :3] if self.finger_measured else self.finger


def slip_intervals(events: Iterable[tuple[float, str]], end: float | None) -> tuple[tuple[float, float], ...]:
    """Intervals (s) from each :data:`SLIPS` event to the next :data:`STICKS` (or to ``end``)."""
    spans, began = [], None
    for when, text in events:
        if text == SLIPS:
            began = when
        elif text == STICKS and began is not None:
            spans.append((began, when))
            began = None
    if began is not None and end is not None:
        spans.append((began, end))
    return tuple(spans)
