"""How a run went, in one line for people (a figure's title): a run's summary in mm, deg and s.

The numbers are the summary's (:mod:`pushcli.analysis.metrics`); this only words them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from pushcli.analysis.metrics import PredictMetrics, PushMetrics, SimulateMetrics
from pushcli.model.params import Estimate
from pushcli.summaries import (
    ExploreSummary,
    FailedAction,
    PredictSummary,
    PushSummary,
    ReplaySummary,
    RunSummary,
    SimulateSummary,
)

#: An exploration's parameters as a title names them, in the order it does.
ESTIMATES: tuple[tuple[str, str], ...] = (
    ("mass", "mass {} kg"),
    ("table_static", "table mu {}"),
    ("table_kinetic", "/ {}"),
    ("finger_static", "finger mu {}"),
    ("finger_kinetic", "/ {}"),
)


def _mm(value: float | None) -> str:
    return "-" if value is None else f"{1000 * value:.1f} mm"


def _deg(value: float | None, digits: int = 1) -> str:
    return "-" if value is None else f"{math.degrees(value):.{digits}f} deg"


def push_outcome(metrics: PushMetrics | None, success: bool | None, sim_time_s: float | None = None) -> str:
    """``success: 2.1 mm, 0.6 deg from the goal at 26.2 s`` (or ``miss: ...``): the truth at the end;
    ``no verdict: ...`` for a run that did not finish (``success`` None), stopped at ``sim_time_s``."""
    if metrics is None or metrics.final_position_error_m is None:
        return "no outcome: no object pose recorded"
    verdict = "no verdict" if success is None else "success" if success else "miss"
    at = metrics.time_to_goal_s
    when = f" at {at:.1f} s" if at is not None else ""
    if at is None and sim_time_s is not None:
        when = f", stopped at {sim_time_s:.1f} s"
    where = f"{_mm(metrics.final_position_error_m)}, {_deg(metrics.final_angle_error_rad)} from the goal"
    return f"{verdict}: {where}{when}"


def prediction_outcome(metrics: PredictMetrics | None, warnings: Sequence[str] = ()) -> str:
    """``prediction's final error 3.2 mm, 0.2 deg (RMSE ...; camera RMSE ...)``, and its warnings."""
    m = metrics
    if m is None or m.final_position_error_m is None:
        text = "no prediction scored (no prediction or no truth recorded)"
    else:
        text = (
            f"prediction's final error {_mm(m.final_position_error_m)}, {_deg(m.final_angle_error_rad)} "
            f"(RMSE {_mm(m.position_rmse_m)}, {_deg(m.angle_rmse_rad)}; "
            f"camera RMSE {_mm(m.camera_position_rmse_m)}, {_deg(m.camera_angle_rmse_rad)})"
        )
    if any("never touched" in w for w in warnings):
        text += "; the finger never touched the object"
    return text


def travel_outcome(metrics: SimulateMetrics | None) -> str:
    """``object moved 111.6 mm, turned -69.0 deg; largest finger force 1.39 N``."""
    m = metrics
    travel, turn = (None, None) if m is None else (m.object_travel_m, m.object_rotation_rad)
    force = 0.0 if m is None else m.max_finger_force_n
    return f"object moved {_mm(travel)}, turned {_deg(turn)}; largest finger force {force:.2f} N"


def explore_outcome(estimates: Mapping[str, Estimate], failure: FailedAction | None = None) -> str:
    """``estimates: mass 0.403 kg, table mu 0.294 / 0.267, finger mu 0.690 / 0.576`` (static / kinetic)."""
    if not estimates:
        return f"no estimates: {failure.reason}" if failure else "no estimates in the log"
    parts = []
    for name, words in ESTIMATES:
        value = estimates.get(name)
        parts.append(words.format("-" if value is None else f"{value.value:.3f}"))
    text = "estimates: " + ", ".join(parts).replace(", /", " /") + " (static / kinetic)"
    return text + (f"; failed: {failure.reason}" if failure else "")


def outcome(summary: RunSummary) -> str:
    """A run's outcome in one line, by the command that made it (an imported push: how it moved, which
    its summary does not say: :func:`travel_outcome` of its streams). A run that stopped early has
    only its head: its outcome says that nothing was scored."""
    if isinstance(summary, PushSummary):
        return push_outcome(summary.metrics, summary.success, summary.sim_time_s)
    if isinstance(summary, PredictSummary | ReplaySummary):
        warnings = summary.warnings if isinstance(summary, PredictSummary) else ()
        return prediction_outcome(summary.metrics, warnings)
    if isinstance(summary, SimulateSummary):
        return travel_outcome(summary.metrics)
    if isinstance(summary, ExploreSummary):
        return explore_outcome(summary.estimates, summary.failure)
    if summary.command == "push":
        return push_outcome(None, None)
    if summary.command in ("predict", "replay"):
        return prediction_outcome(None)
    if summary.command in ("simulate", "import"):
        return travel_outcome(None)
    if summary.command == "explore":
        return explore_outcome({})
    return ""
