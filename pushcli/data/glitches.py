"""Samples a recorded push cannot have measured, as array functions: absurd values, jumps that leave
the path and return, steps that do not return, frozen poses, forces beyond any push (docs/import-checks.md).

Every stream is an array of rows ``[t, ...]`` (s, sorted, as :func:`pushcli.data.mcube.repair`
leaves it). A *glitch* is a sample (or a run of at most :data:`RUN` samples) that leaves what its
neighbours say and comes back: it is dropped and counted by kind. A jump that does not come back
(a *step*) cannot be told from motion, and a stream with more than :data:`SHARE` of its samples
dropped is not one with lone glitches (held poses: :data:`FROZEN_SHARE`): both are refused.
:func:`screen` applies the checks to a file's three streams; :func:`inside` needs the object's
outline and is applied by :func:`pushcli.data.mcube.drop_inside`.

Each bound is the push's own statistics (the probe's median speed while it moves, the object's
median turn rate, the force's own level) times a margin, kept between a floor (what noise and
timing alone produce on clean data) and a hard ceiling (what no push of the dataset can reach):

- **Positions** (both streams; ``magnitude``): farther than :data:`POSITION_CEILING` from the
  stream's median position, or an angle beyond :data:`ANGLE_CEILING`: no push goes there.
- **Speed** (``speed``): a sample off its running median (:data:`RUN` either side) by ``d`` needs
  a speed of ``d / period`` to get there and back within one sample period. Bound:
  :data:`MARGIN` times the probe's median speed while moving, within [:data:`SPEED_FLOOR`,
  :data:`SPEED_CEILING`]. A lone acceleration spike is the same sample (its second difference is
  ``2 d / period**2``): one test covers both.
- **Angle** (``angle``): the same for the object's angle (unwrapped), with its median turn rate
  while turning, within [:data:`TURN_FLOOR`, :data:`TURN_CEILING`].
- **Steps**: after the glitches are dropped, consecutive samples farther apart than the same
  bounds allow over the time between them (at least one period): refused.
- **Frozen** (object poses only; ``frozen``): more than :data:`FROZEN_RUN` bit-identical poses
  in a row, right after the object moved, are a tracker repeating its last value; the repeats
  are dropped.
- **Force** (``range``): a force beyond :data:`FORCE_CEILING` as recorded; (``spike``) a force off
  its running median by more than :data:`MARGIN` times the stream's noise, twice its own 99th
  percentile magnitude and :data:`FORCE_SPIKE_FLOOR`.
- **Inside** (object poses; ``inside``): the probe centre deeper inside the outline (grown by
  its radius) than the outline check's tolerance plus :data:`BURST_LATE` of the probe's travel,
  at most :data:`INSIDE_CEILING`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from pushcli.data.checks import PUSH_SPEED, outline_depths, running_median
from pushcli.errors import InputError
from pushcli.model.shapes import Shape

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]

RUN = 3  # samples: the longest run that may leave its neighbours and come back (median of 2 RUN + 1)
SHARE = 0.05  # a stream with more than this share of its samples dropped as glitches is refused
MARGIN = 10.0  # bounds are this many times the push's own median speed, turn rate, force noise
#: m/s: 10 x the dataset's fastest push (150 mm/s by its file names); no probe or object reaches it.
SPEED_CEILING = 1.5
#: m/s: 2 mm per 4 ms sample, 20 x motion capture's noise (0.1 mm): what noise alone cannot make.
SPEED_FLOOR = 0.5
#: rad/s: 10 x the fastest turn: 150 mm/s at a lever of 30 mm (about the smallest plate's half width).
TURN_CEILING = 50.0
TURN_FLOOR = 5.0  # rad/s: 0.02 rad per 4 ms sample, 5 x the largest deviation in clean files (0.004 rad)
TURNING = 0.05  # rad/s: the object turns faster than this when its median turn rate is taken
#: m: 20 x a push's 5 cm of probe travel from the stream's median position: off any table.
POSITION_CEILING = 1.0
ANGLE_CEILING = 4.0 * np.pi  # rad: two turns; recorded angles keep within about +- pi
FROZEN_RUN = 10  # poses: bit-identical in a row (40 ms); motion capture's noise never repeats a pose
#: Held poses are repeats, not wrong values (the pose was right when held): like samples out of
#: time order (:data:`pushcli.data.mcube.OUT_OF_ORDER_LIMIT`) a stream may hold this share of them.
FROZEN_SHARE = 0.25
#: N: 8 x the weight of the dataset's heaviest plate (rect3, 1.25 kg: 12.3 N): pushing it would
#: take a friction coefficient of 8.
FORCE_CEILING = 100.0
FORCE_SPIKE_FLOOR = 1.0  # N: 10 x the force below which it has no direction (checks.FORCE_FLOOR)
#: s: motion capture poses arrive this late after a gap at most (bunched timestamps): a moving
#: probe seems that much of its travel inside the object for a pose or two.
BURST_LATE = 0.08
INSIDE_CEILING = 0.02  # m: the probe centre this deep inside a plate is no timing error at any push speed

#: The kinds counted, per stream, in :attr:`pushcli.data.Push.repairs` (``<stream>_<kind>``).
KINDS = {
    "tip_pose": ("magnitude", "speed"),
    "ft_wrench": ("range", "spike"),
    "object_pose": ("magnitude", "frozen", "speed", "angle", "inside"),
}


def period(t: Array) -> float:
    """A stream's sample period: the median time between its samples (s)."""
    return float(np.median(np.diff(t))) if len(t) > 1 else 1.0


def moving_speed(xy: Array, dt: float) -> float:
    """Median speed (m/s) of a position stream over the samples where it moves faster than
    :data:`pushcli.data.checks.PUSH_SPEED`, per sample in file order (``step / dt``: timestamps
    jitter, file order does not); 0 when it never moves."""
    speed = np.hypot(*np.diff(xy, axis=0).T) / dt
    moving = speed[speed > PUSH_SPEED]
    return float(np.median(moving)) if moving.size else 0.0


def speed_bound(v_push: float) -> float:
    """How fast (m/s) a position may seem to move before it is a glitch: :data:`MARGIN` x the push's speed."""
    return float(np.clip(MARGIN * v_push, SPEED_FLOOR, SPEED_CEILING))


def turn_bound(theta: Array, dt: float) -> float:
    """How fast (rad/s) the object's angle may seem to turn: :data:`MARGIN` x its median turn rate while turning."""
    rate = np.abs(np.diff(theta)) / dt
    turning = rate[rate > TURNING]
    median = float(np.median(turning)) if turning.size else 0.0
    return float(np.clip(MARGIN * median, TURN_FLOOR, TURN_CEILING))


def deviation(values: Array) -> Array:
    """Distance (norm over the columns) of each row of ``values`` from its running median of 2 :data:`RUN` + 1."""
    smooth = np.stack([running_median(values[:, c], 2 * RUN + 1) for c in range(values.shape[1])], axis=-1)
    return np.asarray(np.sqrt(np.sum((values - smooth) ** 2, axis=1)))


def absurd_positions(xy: Array) -> Mask:
    """Positions farther than :data:`POSITION_CEILING` from the stream's median position (non-finite distances too)."""
    with np.errstate(over="ignore", invalid="ignore"):
        far = np.hypot(*(xy - np.median(xy, axis=0)).T)
    return np.asarray(~(far <= POSITION_CEILING))


def frozen(obj: Array, tip: Array) -> Mask:
    """The repeats in runs of more than :data:`FROZEN_RUN` bit-identical object poses that come right
    after the object moved and while the probe moves on (both faster than
    :data:`pushcli.data.checks.PUSH_SPEED`): a tracker holding its last value. A pose at rest may
    repeat in an exact recording (a simulated one), before a push or after it; each run's first
    pose is kept.

    Parameters
    ----------
    obj : ndarray, shape (n, 4)
        Object pose rows ``[t, x, y, theta]``.
    tip : ndarray, shape (m, >= 3)
        Probe centre rows ``[t, x, y, ...]``.
    """
    values = obj[:, 1:4]
    same = np.concatenate([[False], np.all(values[1:] == values[:-1], axis=1)])
    run_id = np.cumsum(~same) - 1  # rows of one run of identical values share an id
    lengths = np.bincount(run_id)
    starts = np.flatnonzero(~same)
    ends = np.append(starts[1:] - 1, len(obj) - 1)
    before = np.maximum(starts - RUN, 0)
    moved = np.hypot(*(values[starts, :2] - values[before, :2]).T) / (RUN * period(obj[:, 0])) > PUSH_SPEED
    t0, t1 = obj[starts, 0], obj[ends, 0]
    probe = np.hypot(*(np.interp(t1, tip[:, 0], tip[:, c]) - np.interp(t0, tip[:, 0], tip[:, c]) for c in (1, 2)))
    pushing = probe / np.maximum(t1 - t0, 1e-9) > PUSH_SPEED
    return np.asarray(same & (lengths[run_id] > FROZEN_RUN) & (moved & pushing)[run_id])


def force_spikes(force: Array) -> tuple[Mask, float]:
    """Force samples off their running median by more than the bound; and the bound (N).

    The bound is the largest of :data:`MARGIN` x the stream's noise (1.4826 x the median
    deviation), twice its 99th percentile magnitude (a contact transient stays within what the
    push applies) and :data:`FORCE_SPIKE_FLOOR`; at most :data:`FORCE_CEILING`.
    """
    dev = deviation(force)
    level = float(np.percentile(np.hypot(*force.T), 99))
    bound = min(max(MARGIN * 1.4826 * float(np.median(dev)), 2.0 * level, FORCE_SPIKE_FLOOR), FORCE_CEILING)
    return np.asarray(dev > bound), bound


def first_step(t: Array, n: NDArray[np.int_], values: Array, dt: float, bound: float) -> tuple[int, float]:
    """The first consecutive pair of kept samples that moves faster than ``bound`` (per s).

    The time a pair spans is the larger of their time difference and their distance in the file
    times ``dt``: timestamps jitter and bunch (a pose after a gap can be stamped 4 ms after the one
    before), file order does not, and samples dropped between them took their time.

    Parameters
    ----------
    t : ndarray, shape (k,)
        The kept samples' times (s).
    n : ndarray of int, shape (k,)
        Their rows in the file.
    values : ndarray, shape (k, c)
        What must not jump (positions, an unwrapped angle).
    dt : float
        The stream's sample period (s).
    bound : float
        The largest rate (units of ``values`` per s).

    Returns
    -------
    index : int
        The kept sample that jumps (the second of the pair); -1 when none does.
    rate : float
        Its apparent rate (units of ``values`` per s).
    """
    step = np.sqrt(np.sum(np.diff(values, axis=0) ** 2, axis=1))
    rate = step / np.maximum(np.diff(t), np.diff(n) * dt)
    over = np.flatnonzero(rate > bound)
    return (int(over[0]) + 1, float(rate[over[0]])) if over.size else (-1, 0.0)


def _row(values: NDArray[np.float64]) -> str:
    """A row as the file has it: its time in full (Unix seconds), the rest to 6 digits."""
    return "[" + ", ".join([f"{values[0]:.4f}", *(f"{v:.6g}" for v in values[1:])]) + "]"


class Screen:
    """One stream's checks in turn: each drops what it flags, counts it by kind, and keeps the
    file's row numbers for the messages.

    Parameters
    ----------
    rows : ndarray, shape (n, c)
        The stream ``[t, ...]`` in time order.
    index : ndarray of int, shape (n,)
        Each row's index in the file.
    key, where : str
        The stream's name and the file, for messages.
    """

    def __init__(self, rows: Array, index: NDArray[np.int_], key: str, where: str) -> None:
        self.rows, self.index, self.key, self.where = rows, index, key, where
        self.size = len(rows)
        self.counts = dict.fromkeys(KINDS[key], 0)
        self.first: tuple[int, Array] | None = None  # the first glitch found: its file index and row

    def drop(self, kind: str, mask: Mask) -> None:
        """Drop the rows ``mask`` flags, counted as ``kind``."""
        if not mask.any():
            return
        k = int(np.flatnonzero(mask)[0])
        if self.first is None:
            self.first = (int(self.index[k]), self.rows[k])
        self.counts[kind] += int(mask.sum())
        self.rows, self.index = self.rows[~mask], self.index[~mask]

    def refuse_step(self, values: Array, bound: float, what: str, unit: str) -> None:
        """Refuse the stream when ``values`` (of its kept rows) step faster than ``bound``: a jump that
        does not come back."""
        t = self.rows[:, 0]
        k, rate = first_step(t, self.index, values, period(t), bound)
        if k >= 0:
            raise InputError(
                f"{self.where}: {self.key}[{int(self.index[k])}] = {_row(self.rows[k])} jumps {what} at "
                f"{rate:.3g} {unit} from the sample before, more than the {bound:.3g} {unit} this push allows, "
                f"and does not come back: a step that cannot be told from motion"
            )

    def refuse_share(self) -> None:
        """Refuse the stream when more than :data:`SHARE` of its samples were dropped as glitches, or
        more than :data:`FROZEN_SHARE` as repeats of a held pose."""
        held = self.counts.get("frozen", 0)
        if held > FROZEN_SHARE * self.size:
            raise InputError(
                f"{self.where}: {self.key} holds one pose for {held} of its {self.size} samples while it moves (more "
                f"than {FROZEN_SHARE:.0%}): the motion capture lost the object"
            )
        dropped = sum(n for kind, n in self.counts.items() if kind != "frozen")
        if dropped > SHARE * self.size and self.first is not None:
            i, row = self.first
            kinds = ", ".join(f"{kind} {n}" for kind, n in self.counts.items() if n)
            raise InputError(
                f"{self.where}: {self.key} has {dropped} of {self.size} samples that cannot be physical ({kinds}; "
                f"more than {SHARE:.0%}), the first {self.key}[{i}] = {_row(row)}: not a recording with lone glitches"
            )

    def result(self) -> tuple[Array, NDArray[np.int_], dict[str, int]]:
        """The kept rows, their file indices, and the counts as ``<stream>_<kind>``."""
        if len(self.rows) < 2:
            raise InputError(f"{self.where}: {self.key} has fewer than two plausible samples")
        return self.rows, self.index, {f"{self.key}_{kind}": n for kind, n in self.counts.items()}


def screen(streams: dict[str, Array], indices: dict[str, NDArray[np.int_]], where: str) -> dict[str, int]:
    """Drop the glitches of a file's three streams, in place in ``streams`` and ``indices``; return the counts.

    Parameters
    ----------
    streams : dict
        ``tip_pose``, ``ft_wrench``, ``object_pose``: rows ``[t, a, b, c]`` in time order.
    indices : dict
        Each stream's rows' indices in the file (for messages).
    where : str
        The file.

    Returns
    -------
    dict
        ``<stream>_<kind>``: samples dropped, for every kind of :data:`KINDS`.

    Raises
    ------
    InputError
        Naming the file, the stream, the sample's index in the file and its value: a step that
        does not come back, more than :data:`SHARE` of a stream dropped, fewer than two samples left.
    """
    counts: dict[str, int] = {}
    tip = Screen(streams["tip_pose"], indices["tip_pose"], "tip_pose", where)
    tip.drop("magnitude", absurd_positions(tip.rows[:, 1:3]))
    # The push's speed: a median over hundreds of samples, which a few glitches do not move.
    v_push = moving_speed(tip.rows[:, 1:3], period(tip.rows[:, 0]))
    bound = speed_bound(v_push)
    tip.drop("speed", deviation(tip.rows[:, 1:3]) / period(tip.rows[:, 0]) > bound)
    tip.refuse_share()
    tip.refuse_step(tip.rows[:, 1:3], bound, "to a position", "m/s")

    obj = Screen(streams["object_pose"], indices["object_pose"], "object_pose", where)
    obj.drop("magnitude", absurd_positions(obj.rows[:, 1:3]) | ~(np.abs(obj.rows[:, 3]) <= ANGLE_CEILING))
    obj.drop("frozen", frozen(obj.rows, tip.rows))
    obj.drop("speed", deviation(obj.rows[:, 1:3]) / period(obj.rows[:, 0]) > bound)
    theta = np.unwrap(obj.rows[:, 3])  # for the checks only: angles are kept as recorded
    turn = turn_bound(theta, period(obj.rows[:, 0]))
    obj.drop("angle", deviation(theta[:, None]) / period(obj.rows[:, 0]) > turn)
    obj.refuse_share()
    obj.refuse_step(obj.rows[:, 1:3], bound, "to a position", "m/s")
    obj.refuse_step(np.unwrap(obj.rows[:, 3])[:, None], turn, "in angle", "rad/s")

    force = Screen(streams["ft_wrench"], indices["ft_wrench"], "ft_wrench", where)
    with np.errstate(over="ignore"):
        force.drop("range", ~(np.hypot(force.rows[:, 1], force.rows[:, 2]) <= FORCE_CEILING))
    force.drop("spike", force_spikes(force.rows[:, 1:3])[0])
    force.refuse_share()

    for s in (tip, force, obj):
        streams[s.key], indices[s.key], found = s.result()
        counts.update(found)
    return counts


def inside(tip: Array, obj: Array, shape: Shape, radius: float, tolerance: float) -> tuple[Mask, float]:
    """Object poses at which the probe centre is deeper inside the outline than any timing explains.

    Parameters
    ----------
    tip : ndarray, shape (n, >= 3)
        Probe centre rows ``[t, x, y, ...]`` (s, m, m).
    obj : ndarray, shape (k, 4)
        Object pose rows ``[t, x, y, theta]``.
    shape : Shape
        The object's outline in its frame.
    radius : float
        The probe's radius (m).
    tolerance : float
        How deep (m) the outline check lets the smoothed probe centre come.

    Returns
    -------
    mask : ndarray of bool, shape (k,)
        Poses deeper than the bound (unsmoothed depth).
    bound : float
        ``tolerance`` + :data:`BURST_LATE` x the probe's median speed, at most :data:`INSIDE_CEILING` (m).
    """
    v_push = moving_speed(tip[:, 1:3], period(tip[:, 0]))
    bound = min(tolerance + BURST_LATE * v_push, INSIDE_CEILING)
    span = (obj[:, 0] >= tip[0, 0]) & (obj[:, 0] <= tip[-1, 0])
    mask = np.zeros(len(obj), bool)
    if span.any():
        _, _, distance, _ = outline_depths(tip[:, :3], obj, shape, radius)
        mask[span] = radius - distance > bound
    return mask, bound
