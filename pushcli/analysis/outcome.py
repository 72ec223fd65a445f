"""How a run went, in one line for people (a figure's title): a run's summary in mm, deg and s.

The numbers are the summary's (:mod:`pushcli.analysis.metrics`); this only words them.
"""

from __future__ import annotations

import math
from typing import Any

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


def push_outcome(summary: dict[str, Any]) -> str:
    """``success: 2.1 mm, 0.6 deg from the goal at 26.2 s`` (or ``miss: ...``): the truth at the end;
    ``no verdict: ...`` for a run that did not finish (``success`` None)."""
    m = summary.get("metrics") or {}
    if m.get("final_position_error_m") is None:
        return "no outcome: no object pose recorded"
    success = summary.get("success")
    verdict = "no verdict" if success is None else "success" if success else "miss"
    at = m.get("time_to_goal_s")
    when = f" at {at:.1f} s" if at is not None else ""
    if at is None and summary.get("sim_time_s") is not None:
        when = f", stopped at {summary['sim_time_s']:.1f} s"
    where = f"{_mm(m['final_position_error_m'])}, {_deg(m['final_angle_error_rad'])} from the goal"
    return f"{verdict}: {where}{when}"


def prediction_outcome(summary: dict[str, Any]) -> str:
    """``prediction's final error 3.2 mm, 0.2 deg (RMSE ...; camera RMSE ...)``, and its warnings."""
    m = summary.get("metrics") or {}
    if m.get("final_position_error_m") is None:
        text = "no prediction scored (no prediction or no truth recorded)"
    else:
        text = (
            f"prediction's final error {_mm(m['final_position_error_m'])}, {_deg(m['final_angle_error_rad'])} "
            f"(RMSE {_mm(m['position_rmse_m'])}, {_deg(m['angle_rmse_rad'])}; "
            f"camera RMSE {_mm(m['camera_position_rmse_m'])}, {_deg(m['camera_angle_rmse_rad'])})"
        )
    if any("never touched" in w for w in summary.get("warnings", [])):
        text += "; the finger never touched the object"
    return text


def travel_outcome(summary: dict[str, Any]) -> str:
    """``object moved 111.6 mm, turned -69.0 deg; largest finger force 1.39 N``."""
    m = summary.get("metrics") or {}
    return (
        f"object moved {_mm(m.get('object_travel_m'))}, turned {_deg(m.get('object_rotation_rad'))}; "
        f"largest finger force {m.get('max_finger_force_n', 0.0):.2f} N"
    )


def explore_outcome(summary: dict[str, Any]) -> str:
    """``estimates: mass 0.403 kg, table mu 0.294 / 0.267, finger mu 0.690 / 0.576`` (static / kinetic)."""
    found = summary.get("estimates") or {}
    if not found:
        failure = summary.get("failure")
        return f"no estimates: {failure['reason']}" if failure else "no estimates in the log"
    parts = []
    for name, words in ESTIMATES:
        value = found.get(name)
        parts.append(words.format("-" if value is None else f"{value['value']:.3f}"))
    text = "estimates: " + ", ".join(parts).replace(", /", " /") + " (static / kinetic)"
    failure = summary.get("failure")
    return text + (f"; failed: {failure['reason']}" if failure else "")


def outcome(command: str, summary: dict[str, Any]) -> str:
    """A run's outcome in one line, by the command that made it (an imported push: how it moved)."""
    if command == "push":
        return push_outcome(summary)
    if command in ("predict", "replay"):
        return prediction_outcome(summary)
    if command in ("simulate", "import"):
        return travel_outcome(summary)
    if command == "explore":
        return explore_outcome(summary)
    return ""
