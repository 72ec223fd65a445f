"""``pushcli report``'s table: a sweep's groups in under 100 columns (two metrics), and how an interval is written.

A varied key heads its groups; each metric is a median with its 95 % interval and a 90th
percentile, in the unit people read it in (m as mm, rad as deg, for the metrics and the varied
angles alike). An interval is ``[lo, hi]`` everywhere (here and in ``pushcli sweep``'s lines).
"""

from __future__ import annotations

import math
import re
import textwrap
from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rich.table import Table

    from pushcli.analysis.sweeps import Group
    from pushcli.sweep.report import Report

#: Written for an interval end that too few trials cannot give, and for a value with no trials, in
#: every table and line (``pushcli sweep``, ``pushcli report``).
UNKNOWN_END, NO_VALUE = "?", "-"


def interval(lo: float | None, hi: float | None, text: Callable[[float], str]) -> str:
    """``[lo, hi]`` with each end by ``text``, :data:`UNKNOWN_END` for an end that is not a number."""

    def end(value: float | None) -> str:
        return UNKNOWN_END if value is None or not math.isfinite(value) else text(value)

    return f"[{end(lo)}, {end(hi)}]"


def _number_format(report: Report, name: str) -> Callable[[float], str]:
    """A metric's numbers in its reading unit (mm, deg), with the decimals that give its largest
    median or 90th percentile in the report three significant digits (0 to 3 decimals)."""
    from pushcli.analysis.sweeps import metric_scale

    scale = metric_scale(name)[0]
    groups = [report.overall, *(g for p in report.parameters for g in p.groups)]
    found = [g.metrics[name] for g in groups if name in g.metrics]
    values = [abs(scale * v) for q in found for v in (q.median, q.p90)]
    top = max((v for v in values if math.isfinite(v)), default=0.0)
    digits = 2 if top == 0 else max(0, min(3, 2 - math.floor(math.log10(top))))
    return lambda value: f"{scale * value + 0.0:.{digits}f}"


def _cells(report: Report, value: str, group: Group, numbers: dict[str, Callable[[float], str]]) -> list[str]:
    cells = [value, str(group.trials), *([str(group.failed)] if report.overall.failed else [])]
    if report.overall.rated:
        lo, hi = group.success_interval
        percent = interval(100 * lo, 100 * hi, lambda v: f"{v:.0f}")
        cells.append(f"{group.successes}/{group.rated} {percent} %" if group.rated else NO_VALUE)
    for name in report.metrics:
        q, text = group.metrics.get(name), numbers[name]
        if q is None:
            cells += [NO_VALUE, NO_VALUE]
        else:
            cells += [f"{text(q.median)} {interval(*q.median_interval, text)}", text(q.p90)]
    return cells


def _wrap(text: str, width: int) -> str:
    """``text`` in lines of at most ``width`` characters, broken at spaces and after the dots of a
    key's path (``robot.sensors.`` / ``camera.rate``); a longer part keeps its own line."""
    parts = [p for p in re.split(r"(?<=[. ])", text) if p]
    lines = [""]
    for part in parts:
        if lines[-1] and len((lines[-1] + part).rstrip()) > width:
            lines[-1] = lines[-1].rstrip()
            lines.append("")
        lines[-1] += part
    return "\n".join(line.rstrip() for line in lines)


def report_table(report: Report) -> Table:
    """``pushcli report``: the whole sweep, then each varied key's groups (m as mm, rad as deg), in
    about 110 columns for two metrics: a key heads its groups, each metric is a median with its
    interval and a 90th percentile."""
    from rich import box
    from rich.table import Table

    from pushcli.analysis.sweeps import metric_label, shown_label, shown_value

    numbers = {name: _number_format(report, name) for name in report.metrics}
    rows: list[list[str] | str] = [_cells(report, "all", report.overall, numbers)]
    values = ["  " + shown_value(p, g) for p in report.parameters for g in p.groups]
    width = max([20, *(len(v) for v in values)])
    for parameter in report.parameters:
        rows.append(_wrap(shown_label(parameter) + (f", {report.by} {parameter.series}" if report.by else ""), width))
        rows += [_cells(report, "  " + shown_value(parameter, g), g, numbers) for g in parameter.groups]
    headers = ["value", "trials", *(["failed"] if report.overall.failed else [])]
    headers += ["success [95 %]"] if report.overall.rated else []
    for name in report.metrics:
        at = len(headers)
        width = max([len("median [95 %]"), *(len(r[at]) for r in rows if isinstance(r, list))])
        headers += [textwrap.fill(metric_label(name), width) + "\nmedian [95 %]", "90th"]
    title = f"{report.info.get('name', '?')} sweep ({report.folder}): {report.overall.trials} trials"
    caption = f"[ ]: 95 % intervals (Wilson; order statistics); {UNKNOWN_END}: too few trials; {NO_VALUE}: none"
    table = Table(
        title=title,
        caption=caption,
        title_justify="left",
        caption_justify="left",
        box=box.SIMPLE_HEAD,  # a rule under the head, blank lines between keys: no column of borders
        show_edge=False,
        pad_edge=False,
        collapse_padding=True,
    )
    for i, header in enumerate(headers):
        table.add_column(header, justify="left" if i == 0 else "right", vertical="bottom")
    for row in rows:
        if isinstance(row, str):  # a varied key, heading its groups
            table.add_section()
            table.add_row(row, style="bold")
        else:
            table.add_row(*row)
    return table
