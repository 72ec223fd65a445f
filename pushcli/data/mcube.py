"""Pushes of the MIT push dataset ("MCube"; Yu et al., IROS 2016; docs/model.md#the-mit-push-dataset), read and checked.

A push file holds ``tip_pose`` (probe centre), ``ft_wrench`` (force) and ``object_pose`` (motion
capture), each rows ``[t, a, b, c]`` in Unix seconds, m, rad, N; JSON (a mapping of the three)
or HDF5 (three datasets). Its name carries the conditions
(``motion_surface=S_shape=K_a=ACC_v=SPEED_i=SIDE_s=POS_t=ANGLE``). :func:`read_push` checks
every convention it relies on against the data, repairs what is safe to repair, and says so:

- **Time order.** Exact duplicate timestamps are dropped (the first kept). Samples whose time
  steps back are dropped too: the fewest that leave the rest in time order (a longest increasing
  run). They are not sorted in: in the shared copies the poses advance steadily in file order
  while their timestamps jitter (arrival times, bunched after gaps of up to 80 ms), and sorted by
  time the object's path zig-zags (+9 % path length over the 32 plywood copies, where 1-14 poses
  per file step back; 1-3 in 17 of the 50 ABS files). A stream with more than a quarter of its
  samples out of order is refused. Counts are in :attr:`Push.repairs`.
- **Force.** Tared (:func:`pushcli.data.checks.tare`), then its sign decided per file: while the
  probe pushes, the force it applies to the object points along its motion. A file whose force
  points against it recorded the reaction on the probe and is negated (``reaction``); one whose
  force does neither, or is flat while pushing, is flagged ``contradicts`` and kept as recorded.
  Measured on the shared copies: the ABS ellipse and hexagon files record the reaction (35 of 37;
  share of pushing samples along the motion 0.00-0.10; the other 2: the object never moves); the
  13 ABS rect1 files carry one constant force with a few spikes (``contradicts``); the plywood
  JSON copies record the reaction too (29 of 32, share 0.00-0.14; 3 ``contradicts``: one flat,
  two at 0.26 and 0.33). Their sensor offset is often -1.6, -0.55 N, as large as the pushing
  force: untared, 10 of them would be ``contradicts``.
- **Outline.** :func:`check_outline` puts the probe centre in the object frame and refuses an
  object config whose outline (grown by the probe radius) the probe would enter.
- **Shape.** :func:`check_shape` refuses a file whose name names another shape than the object
  config's (a rect1 push read with the rect3 plate: where the two outlines agree on the pushed
  side, the outline check passes). An object config names its shape by its ``name``, less a
  leading ``mcube-``: ``mcube-rect1`` is ``rect1``, and ``mcube-rect1-plywood`` (anything after a
  further hyphen) a variant of it. A file name without ``shape=`` passes.

Times are left as recorded (Unix seconds); the importer shifts them to start at 0.
"""

from __future__ import annotations

import bisect
import math
import re
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from pushcli.data import checks, glitches
from pushcli.data.files import STREAMS, Source, find_pushes, label, load_streams, rows, stem
from pushcli.errors import InputError
from pushcli.model.shapes import Shape

__all__ = [
    "PROBE_RADIUS",
    "Force",
    "OutlineFit",
    "Push",
    "Source",
    "check_outline",
    "check_shape",
    "drop_inside",
    "find_pushes",
    "fingertip_samples",
    "outline_fit",
    "parse_name",
    "read_push",
]

Force = checks.Force
#: Name parts of the dataset's file names, and the key each goes to in :attr:`Push.meta`.
NAME_KEYS = ("surface", "shape", "a", "v", "i", "s", "t")
#: The dataset's probe radius (m; docs/model.md#the-mit-push-dataset, and what its pushes show: README, Real pushes).
PROBE_RADIUS = 0.00475
#: The largest share of a stream that may be out of time order before the file is refused.
OUT_OF_ORDER_LIMIT = 0.25


@dataclass(frozen=True)
class Push:
    """One recorded push, checked and repaired (see the module docstring).

    Attributes
    ----------
    source : Path
        The file; for a member of a zip archive ``archive.zip:member``.
    meta : dict
        From the file name: ``surface``, ``shape`` (text), ``a``, ``v`` (mm/s), ``i`` (side),
        ``s`` (position), ``t`` (angle, rad) (numbers); parts the name lacks are absent.
    tip : ndarray, shape (n, 3)
        ``[t, x, y]``: probe centre (s Unix, m, m), table frame, in time order.
    wrench : ndarray, shape (m, 3)
        ``[t, fx, fy]``: the force the probe applies to the object (N), table frame, tared;
        for ``force == "contradicts"`` tared but signed as recorded.
    obj : ndarray, shape (k, 4)
        ``[t, x, y, theta]``: the object frame's pose ``X_TO`` (s, m, m, rad), in time order.
    repairs : dict
        Samples dropped, per stream and kind: ``<stream>_out_of_order`` and ``<stream>_duplicates``;
        ``<stream>_<kind>`` for each kind of :data:`pushcli.data.glitches.KINDS` (samples that cannot
        be physical; ``object_pose_inside`` is counted by :func:`drop_inside`, 0 until then).
    force : str
        ``applied``, ``reaction`` (recorded on the probe: negated here) or ``contradicts``.
    force_check : dict
        The numbers the force decision used (:func:`pushcli.data.checks.tare`,
        :func:`pushcli.data.checks.force_convention`).
    """

    source: Path
    meta: dict[str, str | float]
    tip: np.ndarray
    wrench: np.ndarray
    obj: np.ndarray
    repairs: dict[str, int]
    force: Force
    force_check: dict[str, float]

    @property
    def start(self) -> float:
        """Time of the push's first sample, any stream (s, Unix): the importer's time 0."""
        return float(min(self.tip[0, 0], self.wrench[0, 0], self.obj[0, 0]))


@dataclass(frozen=True)
class OutlineFit:
    """How the probe centre keeps to an object's outline during a push (:func:`check_outline`).

    Attributes
    ----------
    deepest_depth : float
        The most the probe centre comes inside the outline grown by the probe radius (m; < 0:
        it always stayed outside), after the running median of
        :data:`pushcli.data.checks.DEPTH_MEDIAN` poses.
    deepest_time : float
        When (s since :attr:`Push.start`).
    median_distance : float
        Median distance of the probe centre from the outline while the probe pushes (m; about
        the probe radius when the outline fits); nan when the object never moves.
    poses : int
        Object poses checked (those inside the probe's time span).
    pushing_poses : int
        Of those, the poses while the probe pushes.
    closest_gap : float
        While the probe pushes, the least distance (m) of its centre outside the outline grown by
        its radius (smoothed like the depth): about 0 when the probe touches; nan when the object
        never moves.
    distance_std : float
        The standard deviation (m) of the probe centre's distance from the outline while pushing;
        nan with fewer than two such poses.
    """

    deepest_depth: float
    deepest_time: float
    median_distance: float
    poses: int
    pushing_poses: int
    closest_gap: float = math.nan  # m: the least the probe centre keeps outside the grown outline while pushing
    distance_std: float = math.nan  # m: the spread of that distance while pushing


def parse_name(name: str) -> dict[str, str | float]:
    """The conditions in a dataset file name (``motion_surface=abs_shape=rect1_a=0_v=75_...``).

    Numbers become floats, the rest (surface, shape) text; parts not found are left out.
    """
    meta: dict[str, str | float] = {}
    for key, value in re.findall(r"(?:^|_)(" + "|".join(NAME_KEYS) + r")=([^_]+)", name):
        try:
            meta[key] = float(value)
        except ValueError:
            meta[key] = value
    return meta


def check_shape(source: Source, object_name: str, object_file: object) -> None:
    """Refuse a push whose file name says ``shape=K`` when the object config is of another shape.

    Parameters
    ----------
    source : Path or (Path, str)
        The push file (its name is read, not its content).
    object_name : str
        The object config's ``name``: its shape, less a leading ``mcube-`` and any ``-<variant>``
        after the shape (``mcube-rect1``, ``mcube-rect1-plywood``: rect1).
    object_file : object
        The object config's file, for the message.

    Raises
    ------
    InputError
        Naming the file, its shape and the object config's.
    """
    found = re.search(r"(?:^|_)shape=([^_]+)", stem(source))
    own = object_name.removeprefix("mcube-")
    if found is None or own == found.group(1) or own.startswith(f"{found.group(1)}-"):
        return
    named = found.group(1)
    raise InputError(
        f"{label(source)}: a push of shape {named} (its name says shape={named}), but the object config "
        f"{object_file} is {object_name!r}, of shape {own.split('-', 1)[0]}: give the {named} object (an object "
        f"config named mcube-{named}, or mcube-{named}-<variant>)"
    )


def _in_order(t: np.ndarray) -> np.ndarray:
    """Indices of a longest strictly increasing run of ``t`` in file order (patience sorting)."""
    tails: list[float] = []  # the smallest last time of an increasing run of each length
    ends: list[int] = []  # the index that run ends at
    before = np.full(len(t), -1)
    for i, value in enumerate(t):
        k = bisect.bisect_left(tails, value)
        if k == len(tails):
            tails.append(value)
            ends.append(i)
        else:
            tails[k], ends[k] = value, i
        before[i] = ends[k - 1] if k else -1
    keep, i = [], ends[-1]
    while i >= 0:
        keep.append(i)
        i = int(before[i])
    return np.asarray(keep[::-1], dtype=int)


def repair(values: np.ndarray, key: str, where: str) -> tuple[np.ndarray, dict[str, int]]:
    """Drop exact duplicate timestamps (the first kept), then the samples out of time order.

    Parameters
    ----------
    values : ndarray, shape (n, c)
        Rows ``[t, ...]`` in file order.
    key : str
        The stream's name (for the counts and messages).
    where : str
        The file (for messages).

    Raises
    ------
    InputError
        When more than :data:`OUT_OF_ORDER_LIMIT` of the samples are out of order, or fewer than
        two remain.
    """
    _, first = np.unique(values[:, 0], return_index=True)
    unique = values[np.sort(first)]
    kept = unique[_in_order(unique[:, 0])]
    out_of_order = len(unique) - len(kept)
    if out_of_order > OUT_OF_ORDER_LIMIT * len(values):
        raise InputError(
            f"{where}: {key} has {out_of_order} of {len(values)} samples out of time order "
            f"(more than {OUT_OF_ORDER_LIMIT:.0%}): not a stream recorded in time order"
        )
    if len(kept) < 2:
        raise InputError(f"{where}: {key} has fewer than two samples at distinct times")
    return kept, {f"{key}_out_of_order": out_of_order, f"{key}_duplicates": len(values) - len(unique)}


def _as_source(source: Source | str) -> Source:
    if isinstance(source, tuple):
        return (Path(source[0]), source[1])
    return Path(source)


def read_push(source: Source | str, glitch_checks: bool = True) -> Push:
    """Read one push file (JSON or HDF5, or a member of a zip archive), checked and repaired.

    Parameters
    ----------
    source : Path, str or (Path, str)
        A file, or ``(archive, member)`` as :func:`find_pushes` gives for zip archives.
    glitch_checks : bool
        Whether samples that cannot be physical are dropped (:func:`pushcli.data.glitches.screen`);
        off only to compare with the checks' effect.

    Raises
    ------
    InputError
        Naming the file and what is wrong: missing, neither JSON nor HDF5, not this dataset's
        format (a stream missing), a row that is not four finite numbers, fewer than two rows,
        too many samples out of time order, a step or too many glitches
        (:func:`pushcli.data.glitches.screen`); HDF5 without h5py installed.
    """
    src = _as_source(source)
    where = label(src)
    raw = load_streams(src)
    streams: dict[str, np.ndarray] = {}
    indices: dict[str, np.ndarray] = {}
    repairs: dict[str, int] = {}
    for key in STREAMS:
        found = rows(raw[key], key, where)
        numbered = np.column_stack([found, np.arange(len(found))])  # each row's index in the file, for messages
        kept, counts = repair(numbered, key, where)
        streams[key], indices[key] = kept[:, :4], kept[:, 4].astype(int)
        repairs.update(counts)
    if glitch_checks:
        repairs.update(glitches.screen(streams, indices, where))
    tip, obj = streams["tip_pose"][:, :3], streams["object_pose"]
    wrench = streams["ft_wrench"][:, :3].copy()
    offset, tare_check = checks.tare(wrench, tip, obj)
    wrench[:, 1:] -= offset
    force, force_check = checks.force_convention(wrench, tip, obj)
    if force == "reaction":
        wrench[:, 1:] *= -1.0
    return Push(Path(where), parse_name(stem(src)), tip, wrench, obj, repairs, force, {**force_check, **tare_check})


def drop_inside(push: Push, shape: Shape, probe_radius: float, tolerance: float = 0.003) -> Push:
    """The push without the object poses at which the probe centre is deeper inside the outline than
    timing explains (:func:`pushcli.data.glitches.inside`), counted as ``object_pose_inside``.

    Raises
    ------
    InputError
        When more than :data:`pushcli.data.glitches.SHARE` of the poses are so deep (the outline,
        not the poses, is wrong: :func:`check_outline` says how), naming the first.
    """
    mask, bound = glitches.inside(push.tip, push.obj, shape, probe_radius, tolerance)
    if not mask.any():
        return push
    if mask.sum() > glitches.SHARE * len(mask):
        check_outline(push, shape, probe_radius, tolerance)  # a wrong outline: refused with its depth
        k = int(np.flatnonzero(mask)[0])
        row = ", ".join(f"{v:.6g}" for v in push.obj[k])
        raise InputError(
            f"{push.source}: object_pose has {int(mask.sum())} of {len(mask)} poses with the probe centre more than "
            f"{1000 * bound:.1f} mm inside the object's outline (more than {glitches.SHARE:.0%}), the first at "
            f"t = {push.obj[k, 0] - push.start:.3f} s, [{row}]: not a recording with lone glitches"
        )
    repairs = {**push.repairs, "object_pose_inside": push.repairs.get("object_pose_inside", 0) + int(mask.sum())}
    return replace(push, obj=push.obj[~mask], repairs=repairs)


def check_outline(push: Push, shape: Shape, probe_radius: float, tolerance: float = 0.003) -> OutlineFit:
    """Check that the probe centre stays outside the object's outline grown by the probe radius.

    Parameters
    ----------
    push : Push
        The push (object poses ``X_TO`` in the dataset's object frame O).
    shape : Shape
        The object's outline in O (an object config's ``shape``).
    probe_radius : float
        m.
    tolerance : float
        How far (m) the probe centre may come inside before the outline is refused.

    Raises
    ------
    InputError
        When the probe centre goes deeper than ``tolerance``, naming the file, the depth (mm)
        and when; when, while the object moves, it never comes within ``tolerance`` of the grown
        outline (the object cannot be pushed by a probe that does not touch it); or when the
        probe's and the object's streams do not overlap in time.
    """
    return outline_fit(push.source, push.start, push.tip, push.obj, shape, probe_radius, tolerance)


def outline_fit(
    source: object,
    start: float,
    tip: np.ndarray,
    obj: np.ndarray,
    shape: Shape,
    probe_radius: float,
    tolerance: float = 0.003,
) -> OutlineFit:
    """:func:`check_outline` on streams: ``tip`` rows ``[t, x, y, ...]``, ``obj`` rows ``[t, x, y,
    theta]`` (s, sorted), ``start`` the time the reported times count from, ``source`` what the
    messages name (a file, a log)."""
    t, depth, distance, push_mask = checks.outline_depths(tip[:, :3], obj, shape, probe_radius)
    if not len(t):
        raise InputError(f"{source}: no object pose falls in the probe's time span: nothing to check")
    k = int(np.argmax(depth))
    closest = float(np.min(-depth[push_mask])) if push_mask.any() else math.nan
    fit = OutlineFit(
        deepest_depth=float(depth[k]),
        deepest_time=float(t[k] - start),
        median_distance=float(np.median(distance[push_mask])) if push_mask.any() else math.nan,
        poses=len(t),
        pushing_poses=int(push_mask.sum()),
        closest_gap=closest,
        distance_std=float(np.std(distance[push_mask], ddof=1)) if push_mask.sum() > 1 else math.nan,
    )
    if fit.deepest_depth > tolerance:
        raise InputError(
            f"{source}: the probe centre goes {1000 * fit.deepest_depth:.1f} mm inside the object's outline "
            f"grown by the probe radius ({1000 * probe_radius:.2f} mm) at t = {fit.deepest_time:.3f} s, more than "
            f"the {1000 * tolerance:.1f} mm allowed: the object config's shape does not fit this push "
            f"(another object, or its outline in another frame)"
        )
    if fit.closest_gap > tolerance:
        raise InputError(
            f"{source}: while the object moves, the probe centre never comes within "
            f"{1000 * fit.closest_gap:.1f} mm of the object's outline grown by the probe radius "
            f"({1000 * probe_radius:.2f} mm), more than the {1000 * tolerance:.1f} mm allowed: the object config's "
            f"shape does not fit this push (too small, another object, or its outline in another frame)"
        )
    return fit


def fingertip_samples(push: Push) -> np.ndarray:
    """The push as a fingertip sensor sees it: the force samples inside the probe's time span, with
    the probe centre interpolated at their times.

    Returns
    -------
    ndarray, shape (m, 5)
        ``[t, x, y, fx, fy]`` (s Unix, m, m, N, N), table frame; a new array.
    """
    tip, w = push.tip, push.wrench
    w = w[(w[:, 0] >= tip[0, 0]) & (w[:, 0] <= tip[-1, 0])]
    x, y = (np.interp(w[:, 0], tip[:, 0], tip[:, c]) for c in (1, 2))
    return np.stack([w[:, 0], x, y, w[:, 1], w[:, 2]], axis=-1)
