"""A run's figure (`pushcli plot`): what its legends list, where they stand, its axes and its title."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from pushcli.analysis.metrics import PredictMetrics, PushMetrics, SimulateMetrics
from pushcli.analysis.outcome import explore_outcome, outcome, prediction_outcome, push_outcome, travel_outcome
from pushcli.analysis.plots import Scene, draw_run, outline_interval
from pushcli.analysis.recorded import Recorded
from pushcli.model.params import Estimate
from pushcli.summaries import FailedAction, Head, PushSummary, StoppedSummary

BOX = np.array([[-0.045, -0.045], [0.045, -0.045], [0.045, 0.045], [-0.045, 0.045]])  # icetea.yaml: 9 x 9 cm
TRAVEL = 0.02  # m: the object's push in the synthetic run, the brief's "2 cm motion"


def synthetic(table_max: tuple[float, float] = (1.2, 0.6), outcome_text: str = "how it went") -> Figure:
    """A 2 cm push along +x of a box at (0.55, 0) over 2 s: truth, 15 Hz camera, a prediction 1 mm off,
    the finger behind the -x face, a force with its contact spike at 0.5 s. The table, arm base
    (0, 0) and its 1 m reach are rosie's and the shipped trials' (configs/robots/rosie.yaml)."""
    t = np.arange(0.0, 2.0, 1 / 120)
    x = 0.55 + TRAVEL * np.clip((t - 0.5) / 1.0, 0.0, 1.0)
    truth = np.column_stack([t, x, np.zeros_like(t), np.zeros_like(t)])
    prediction = truth + np.array([0.0, 0.0, 0.001, 0.0])  # 1 mm off in y
    camera = truth[::8] + np.random.default_rng(0).normal(0.0, 0.002, (len(truth[::8]), 4)) * [0, 1, 1, 0]
    finger = np.column_stack([t, x - 0.045 - 0.008, np.zeros_like(t)])
    force = np.column_stack([t, np.where(t > 0.5, 1.0, 0.0) + 2.0 * np.exp(-(((t - 0.5) / 0.02) ** 2)), 0.0 * t])
    fingertip = np.column_stack([finger, force[:, 1:]])
    scene = Scene("a run", BOX, (0.0, -0.6), table_max, (0.0, 0.0), 1.0, (0.57, 0.0, 0.0), outcome_text)
    return draw_run(scene, Recorded.of(truth, finger, fingertip, camera, prediction, []))


def axes_of(fig: Figure) -> tuple[Axes, Axes, Axes, Axes]:
    top, force, position, angle = fig.axes
    return top, force, position, angle


def legend_labels(ax: Axes) -> list[str]:
    legend = ax.get_legend()
    return [] if legend is None else [text.get_text() for text in legend.get_texts()]


def shown_points(artist: Line2D | Patch) -> np.ndarray:
    """An artist's outline as points in data coordinates, a patch's curves and edges densified."""
    if isinstance(artist, Line2D):
        return np.asarray(artist.get_xydata(), dtype=float).reshape(-1, 2)
    path = artist.get_path().transformed(artist.get_patch_transform()).interpolated(200)
    return np.vstack([np.linspace(a, b, 50) for a, b in zip(path.vertices[:-1], path.vertices[1:], strict=True)])


def labelled(ax: Axes, label: str) -> Line2D | Patch:
    return next(a for a in [*ax.lines, *ax.patches] if a.get_label() == label)


def inside(ax: Axes, points: np.ndarray) -> bool:
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    x, y = points[:, 0], points[:, 1]
    return bool(np.any((x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)))


def test_the_top_down_legend_lists_only_what_the_view_shows() -> None:
    fig = synthetic()
    top = axes_of(fig)[0]
    names = legend_labels(top)
    assert names == ["object (truth)", "object (prediction)", "camera", "finger path", "goal"]
    for name in names:  # each drawn where the view shows it
        assert inside(top, shown_points(labelled(top, name))), name
    for name in ("table edge", "arm reach", "arm base"):  # drawn, but all of it outside the view
        assert not inside(top, shown_points(labelled(top, name))), name
    plt.close(fig)


def test_a_table_edge_in_view_is_in_the_legend() -> None:
    fig = synthetic(table_max=(0.6, 0.6))  # the table's +x edge at 0.6 m crosses the view (box at 0.55-0.62)
    top = axes_of(fig)[0]
    assert "table edge" in legend_labels(top)
    assert inside(top, shown_points(labelled(top, "table edge")))
    plt.close(fig)


def test_legends_stand_outside_their_axes() -> None:
    """No legend covers data: each one's box lies clear of its panel (the force spike at 0.5 s included)."""
    fig = synthetic()
    fig.canvas.draw()
    for ax in fig.axes:
        legend = ax.get_legend()
        assert legend is not None, ax.get_ylabel()
        assert not legend.get_window_extent().overlaps(ax.get_window_extent()), ax.get_ylabel()
    plt.close(fig)


def test_a_two_centimetre_push_reads_in_millimetres_from_the_start() -> None:
    fig = synthetic()
    position = axes_of(fig)[2]
    x_truth = labelled(position, "x, truth")
    assert isinstance(x_truth, Line2D)
    moved = np.asarray(x_truth.get_ydata(), dtype=float)
    assert moved[0] == 0.0 and moved[-1] == pytest.approx(1000 * TRAVEL)
    low, high = position.get_ylim()
    assert high - low < 2 * 1000 * TRAVEL  # the push spans over half the axis (0-0.7 m made it a flat line)
    assert "mm" in position.get_ylabel()
    plt.close(fig)


def test_the_title_carries_the_outcome_and_the_prediction_its_outlines() -> None:
    fig = synthetic(outcome_text="success: 2.1 mm, 0.6 deg from the goal at 26.2 s")
    assert fig.get_suptitle() == "a run\nsuccess: 2.1 mm, 0.6 deg from the goal at 26.2 s"
    top = axes_of(fig)[0]
    predicted = [p for p in top.patches if p.get_edgecolor()[:3] == pytest.approx((0.839, 0.153, 0.157), abs=0.01)]
    assert len(predicted) == 1 + round(2.0 / outline_interval(2.0))  # tab:red outlines: every 0.2 s and the last
    plt.close(fig)


def test_outline_intervals_are_round_and_about_ten_per_run() -> None:
    assert [outline_interval(d) for d in (1.06, 15.7, 26.2, 50.5)] == [0.2, 2.0, 5.0, 10.0]


@pytest.mark.parametrize(
    ("words", "text"),
    [
        (
            push_outcome(PushMetrics(0.0021, 0.01, 26.175), True),
            "success: 2.1 mm, 0.6 deg from the goal at 26.2 s",
        ),
        (
            push_outcome(PushMetrics(0.0153, 0.1, None), False, 60.0),
            "miss: 15.3 mm, 5.7 deg from the goal, stopped at 60.0 s",
        ),
        (  # a log cut short: no summary, metrics recomputed, no verdict
            push_outcome(PushMetrics(0.031, 0.0244, None), None, 16.0),
            "no verdict: 31.0 mm, 1.4 deg from the goal, stopped at 16.0 s",
        ),
        (push_outcome(None, None), "no outcome: no object pose recorded"),
        (
            travel_outcome(SimulateMetrics(0.1116, -1.2042, 1.392)),
            "object moved 111.6 mm, turned -69.0 deg; largest finger force 1.39 N",
        ),
        (
            explore_outcome({k: Estimate(v, 0.0, 2) for k, v in (("mass", 0.4031), ("table_static", 0.2937),
             ("table_kinetic", 0.2674), ("finger_static", 0.6898), ("finger_kinetic", 0.5761))}),
            "estimates: mass 0.403 kg, table mu 0.294 / 0.267, finger mu 0.690 / 0.576 (static / kinetic)",
        ),
        (explore_outcome({}, FailedAction("touch", 1, "no contact")), "no estimates: no contact"),
    ],
)  # fmt: skip
def test_outcomes_in_mm_deg_and_s(words: str, text: str) -> None:
    assert words == text


def test_a_summary_s_outcome_is_its_command_s() -> None:
    head = Head("push", "t", 0, "p.mcap", 60.0, 1.0)
    summary = PushSummary(
        head=head, success=False, metrics=PushMetrics(0.0153, 0.1, None), stop_reason="", approaches=1, pushes=()
    )
    assert outcome(summary) == "miss: 15.3 mm, 5.7 deg from the goal, stopped at 60.0 s"
    stopped = StoppedSummary(head=head, success=None, error="the object left the table")
    assert outcome(stopped) == "no outcome: no object pose recorded"


def test_a_prediction_outcome_gives_the_final_error_and_a_missed_contact() -> None:
    rmse, angle = 0.0028, math.radians(0.6)
    m = PredictMetrics(rmse, angle, None, None, 0.0032, math.radians(0.2), rmse, angle)
    text = prediction_outcome(m, ["the finger never touched the object (...)"])
    assert text == (
        "prediction's final error 3.2 mm, 0.2 deg (RMSE 2.8 mm, 0.6 deg; camera RMSE 2.8 mm, 0.6 deg); "
        "the finger never touched the object"
    )
