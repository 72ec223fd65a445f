"""Figures of a run (the only place that imports matplotlib, with its file-only Agg backend).

The top-down view follows the paper's Figs. 6 and 11: object outlines at regular intervals,
camera poses, the prediction when there is one, the goal, the finger's path, the table and the
arm's reach; beside it, time series of the fingertip force and the object's pose.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Circle, Polygon, Rectangle
from numpy.typing import NDArray

from pushcli.model.se2 import transform_points

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Scene:
    """What a figure needs besides the streams: the world's fixed parts (from the run's config)."""

    title: str
    corners: Array  # (n, 2) object footprint in its frame (m)
    table_min: tuple[float, float]
    table_max: tuple[float, float]
    arm_base: tuple[float, float]
    arm_reach: float  # m
    goal: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class Streams:
    """Recorded streams, each with its times (s) first: t, x, y, theta (or t, fx, fy)."""

    truth: Array  # (n, 4)
    camera: Array  # (m, 4)
    finger: Array  # (k, 3): t, x, y
    force: Array  # (k, 3): t, fx, fy
    prediction: Array | None = None  # (p, 4)
    slips: tuple[tuple[float, float], ...] = ()  # (start, end) s of the finger slipping on the object


def _outline(ax: Axes, corners: Array, pose: Array, **style: Any) -> None:
    ax.add_patch(Polygon(transform_points(pose, corners), closed=True, fill=False, **style))


def plot_run(scene: Scene, streams: Streams, out: Path, outlines_every: float = 1.0) -> Path:
    """Draw the run and write a PNG.

    Parameters
    ----------
    scene : Scene
        The fixed world.
    streams : Streams
        The recorded streams (times in seconds).
    out : Path
        PNG to write.
    outlines_every : float
        Seconds between object outlines in the top-down view.
    """
    fig = plt.figure(figsize=(13, 7), layout="constrained")
    grid = fig.add_gridspec(3, 2, width_ratios=(1.35, 1))
    _top_down(fig.add_subplot(grid[:, 0]), scene, streams, outlines_every)
    force = fig.add_subplot(grid[0, 1])
    _force(force, streams)
    _pose(fig.add_subplot(grid[1, 1], sharex=force), fig.add_subplot(grid[2, 1], sharex=force), streams)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def _top_down(top: Axes, scene: Scene, streams: Streams, outlines_every: float) -> None:
    """The table from above: reach, the object's outlines along its path, camera, prediction, finger, goal."""
    lo, hi = np.asarray(scene.table_min), np.asarray(scene.table_max)
    top.add_patch(Rectangle(tuple(lo), *(hi - lo), facecolor="0.96", edgecolor="0.6", label="table"))
    top.add_patch(
        Circle(scene.arm_base, scene.arm_reach, fill=False, linestyle=":", edgecolor="0.5", label="arm reach")
    )
    top.plot(*scene.arm_base, marker="s", color="0.3", linestyle="none", label="arm base")
    truth = streams.truth
    if len(truth):
        times = truth[:, 0]
        marks = np.arange(times[0], times[-1] + 1e-9, outlines_every)
        picks = np.unique(np.searchsorted(times, marks).clip(0, len(times) - 1))
        for k, i in enumerate(picks):
            _outline(
                top, scene.corners, truth[i, 1:], edgecolor="tab:blue", alpha=0.25 + 0.75 * k / max(len(picks) - 1, 1)
            )
        _outline(top, scene.corners, truth[-1, 1:], edgecolor="tab:blue", linewidth=2.0, label="object (truth)")
        top.plot(truth[:, 1], truth[:, 2], color="tab:blue", linewidth=1.0)
    if len(streams.camera):
        top.plot(streams.camera[:, 1], streams.camera[:, 2], ".", color="tab:green", markersize=3, label="camera")
    if streams.prediction is not None and len(streams.prediction):
        top.plot(streams.prediction[:, 1], streams.prediction[:, 2], color="tab:red", linewidth=1.2, label="prediction")
    if len(streams.finger):
        top.plot(streams.finger[:, 1], streams.finger[:, 2], color="tab:orange", linewidth=1.0, label="finger path")
    if scene.goal is not None:
        goal = np.asarray(scene.goal)
        _outline(top, scene.corners, goal, edgecolor="tab:green", linestyle="--", linewidth=1.5, label="goal")
    points = [truth[:, 1:3]] if len(truth) else []
    points += [streams.finger[:, 1:3]] if len(streams.finger) else []
    if points:
        stacked = np.vstack(points)
        low, high = stacked.min(axis=0), stacked.max(axis=0)
        centre, half = (low + high) / 2, max((high - low).max() / 2 + 0.06, 0.12)
        top.set_xlim(centre[0] - half, centre[0] + half)
        top.set_ylim(centre[1] - half, centre[1] + half)
    top.set_aspect("equal")
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.set_title(scene.title)
    top.legend(loc="upper left", fontsize=8, framealpha=0.9)


def _force(force: Axes, streams: Streams) -> None:
    """The fingertip force over time, with the spans where the finger slips."""
    if len(streams.force):
        t, fx, fy = streams.force.T
        force.plot(t, np.hypot(fx, fy), color="k", linewidth=1.0, label="|F|")
        force.plot(t, fx, color="tab:red", linewidth=0.7, label="Fx")
        force.plot(t, fy, color="tab:blue", linewidth=0.7, label="Fy")
        force.legend(loc="upper left", fontsize=8)
    for k, (begin, end) in enumerate(streams.slips):
        force.axvspan(begin, end, color="tab:purple", alpha=0.15, label="finger slips" if k == 0 else None)
    if streams.slips:
        force.legend(loc="upper left", fontsize=8)
    force.set_ylabel("fingertip force (N)")


def _pose(position: Axes, angle: Axes, streams: Streams) -> None:
    """The object's position and angle over time: truth, camera, prediction."""
    truth = streams.truth
    if len(truth):
        position.plot(truth[:, 0], truth[:, 1], color="tab:red", label="x")
        position.plot(truth[:, 0], truth[:, 2], color="tab:blue", label="y")
        angle.plot(truth[:, 0], np.degrees(truth[:, 3]), color="k", label="truth")
    if len(streams.camera):
        position.plot(streams.camera[:, 0], streams.camera[:, 1], ".", color="tab:red", markersize=2)
        position.plot(streams.camera[:, 0], streams.camera[:, 2], ".", color="tab:blue", markersize=2)
        angle.plot(
            streams.camera[:, 0], np.degrees(streams.camera[:, 3]), ".", color="tab:green", markersize=2, label="camera"
        )
    if streams.prediction is not None and len(streams.prediction):
        angle.plot(streams.prediction[:, 0], np.degrees(streams.prediction[:, 3]), color="tab:red", label="prediction")
    position.set_ylabel("object position (m)")
    angle.set_ylabel("object angle (deg)")
    angle.set_xlabel("time (s)")
    for ax in (position, angle):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper left", fontsize=8)
