"""``pushcli report``: a sweep's success rates and error quantiles per varied value, and their figure.

The numbers are :mod:`pushcli.analysis.sweeps`, the figure :mod:`pushcli.analysis.sweep_figure`; this
module reads the sweep's folder and puts them together.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from pushcli.analysis.sweeps import (
    ERROR_METRICS,
    Group,
    Parameter,
    group_data,
    group_stats,
    parameters,
    value_label,
)
from pushcli.errors import InputError
from pushcli.sweep.results import RESULTS, read_rows, read_sweep_info


@dataclass(frozen=True)
class Report:
    """What a sweep's folder says: the whole sweep, and each varied key's groups."""

    folder: Path
    info: dict[str, Any]  # sweep.json
    metrics: tuple[str, ...]
    overall: Group
    parameters: tuple[Parameter, ...]
    by: str | None


def _check_metrics(asked: Sequence[str], columns: Sequence[str]) -> None:
    unknown = [m for m in asked if m not in columns]
    if unknown:
        numeric = ", ".join(c for c in columns if c.endswith(("_m", "_rad", "_s", "_n")))
        raise InputError(f"--metric {unknown[0]}: not a column of the results table (it has {numeric})")


def make_report(folder: Path, metrics: Sequence[str] = (), by: str | None = None, bins: int = 5) -> Report:
    """Read a sweep's folder and summarize it per varied value (split by the values of ``by``).

    Raises
    ------
    InputError
        When the folder holds no sweep, ``by`` is not a grid, choice or cycle key, or a metric is
        not in the table.
    """
    info = read_sweep_info(folder)
    if not info:
        raise InputError(f"{folder}: not a sweep's folder (no sweep.json; pushcli sweep -o DIR makes one)")
    header, rows = read_rows(folder / RESULTS)
    chosen = tuple(metrics) or tuple(m for m in ERROR_METRICS.get(info.get("task", ""), ()) if m in header)
    _check_metrics(chosen, header)
    vary = list(info.get("vary", []))
    found: list[Parameter] = []
    if by is None:
        found = parameters(vary, rows, chosen, bins)
    else:
        split = next((v for v in vary if v["key"] == by), None)
        if split is None or split["kind"] not in ("grid", "choice", "cycle"):
            keys = ", ".join(v["key"] for v in vary if v["kind"] in ("grid", "choice", "cycle")) or "none"
            raise InputError(f"--by {by}: not a grid, choice or cycle key of this sweep (those are: {keys})")
        others = [v for v in vary if v["key"] != by]
        for text in dict.fromkeys(split["cells"]):
            mine = [r for r in rows if r.get(by) == text]
            for p in parameters(others, mine, chosen, bins):
                found.append(replace(p, series=value_label(text)))
    overall = group_stats("all", None, rows, chosen)
    return Report(folder, info, chosen, overall, tuple(found), by)


def plot_report_file(report: Report, out: Path | None = None) -> Path:
    """Draw a report (see :func:`pushcli.analysis.sweep_figure.plot_report`); default ``DIR/report.png``."""
    from pushcli.analysis.sweep_figure import plot_report  # matplotlib only when drawing

    title = f"{report.info.get('name', '?')} sweep: {report.overall.trials} of {report.info.get('trials', '?')} trials"
    return plot_report(report.parameters, report.metrics, title, out or report.folder / "report.png", report.by)


def report_json(report: Report, png: Path | None) -> dict[str, Any]:
    """The report as the ``--json`` object."""
    return {
        "command": "report",
        "folder": str(report.folder),
        "png": None if png is None else str(png),
        "metrics": list(report.metrics),
        "by": report.by,
        "overall": group_data(report.overall),
        "parameters": [
            {"name": p.name, "label": p.label, "series": p.series, "groups": [group_data(g) for g in p.groups]}
            for p in report.parameters
        ],
    }
