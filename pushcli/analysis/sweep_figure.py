"""The figure of a sweep's report: each metric against each varied key, with confidence intervals.

One row of panels per varied key (or part of one: a pose's x, y, theta; a relative pose's
distance, heading, turn), one column per quantity: the success rate with its Wilson interval, then
each error metric's median with the order-statistic interval of the median (bars) and its 90th
percentile (open markers, dashed). With a ``by`` key each of its values is a line of its own.
Metres are drawn as millimetres, radians as degrees (metrics and varied angles alike).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from pushcli.analysis.sweeps import Group, Parameter, metric_label, metric_scale, shown_label, shown_x


def _positions(parameter: Parameter) -> tuple[np.ndarray, list[str] | None]:
    """Where the groups sit (an angle in degrees), and the tick labels of groups that are no numbers."""
    if parameter.numeric:
        return np.array([shown_x(parameter, g) for g in parameter.groups], dtype=float), None
    labels = [g.label if len(g.label) <= 20 else g.label[:19] + "…" for g in parameter.groups]
    return np.arange(len(parameter.groups), dtype=float), labels


def _finite(values: Sequence[float], fallback: Sequence[float]) -> np.ndarray:
    out = np.asarray(values, dtype=float)
    return np.where(np.isfinite(out), out, np.asarray(fallback, dtype=float))


def _success(ax: Axes, x: np.ndarray, groups: Sequence[Group], label: str | None) -> None:
    keep = [i for i, g in enumerate(groups) if g.rated]
    if not keep:
        return
    rate = np.array([groups[i].successes / groups[i].rated for i in keep])
    lo = np.array([groups[i].success_interval[0] for i in keep])
    hi = np.array([groups[i].success_interval[1] for i in keep])
    ax.errorbar(x[keep], 100 * rate, yerr=100 * np.vstack([rate - lo, hi - rate]), capsize=3, marker="o", label=label)


def _metric(ax: Axes, x: np.ndarray, groups: Sequence[Group], name: str, label: str | None) -> None:
    keep = [i for i, g in enumerate(groups) if name in g.metrics]
    if not keep:
        return
    scale, _ = metric_scale(name)
    q = [groups[i].metrics[name] for i in keep]
    median = scale * np.array([v.median for v in q])
    # An interval end that too few trials cannot give is drawn at the median (no bar that side).
    lo = scale * _finite([v.median_interval[0] for v in q], [v.median for v in q])
    hi = scale * _finite([v.median_interval[1] for v in q], [v.median for v in q])
    line = ax.errorbar(x[keep], median, yerr=np.vstack([median - lo, hi - median]), capsize=3, marker="o", label=label)
    color = line.lines[0].get_color()
    ax.plot(x[keep], scale * np.array([v.p90 for v in q]), linestyle="--", marker="o", fillstyle="none", color=color)


def plot_report(
    parameters: Sequence[Parameter], metrics: Sequence[str], title: str, out: Path, by: str | None = None
) -> Path:
    """Draw a sweep's report (:func:`draw_report`) and write a PNG to ``out``."""
    fig = draw_report(parameters, metrics, title, by)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def draw_report(parameters: Sequence[Parameter], metrics: Sequence[str], title: str, by: str | None = None) -> Figure:
    """Draw a sweep's report: a row of panels per varied key, a column per quantity.

    Parameters
    ----------
    parameters : sequence of Parameter
        The varied keys' groups (several with the same name: one per value of ``by``).
    metrics : sequence of str
        Error metrics (table columns) to draw beside the success rate.
    title : str
        The figure's title.
    by : str, optional
        The key whose values are the lines (for the legend).
    """
    names = list(dict.fromkeys(p.name for p in parameters))
    rated = any(g.rated for p in parameters for g in p.groups)
    columns = (["success"] if rated else []) + list(metrics)
    rows, cols = max(len(names), 1), max(len(columns), 1)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False, layout="constrained")
    for r, name in enumerate(names):
        mine = [p for p in parameters if p.name == name]
        for c, column in enumerate(columns):
            ax = axes[r][c]
            for k, parameter in enumerate(mine):
                x, labels = _positions(parameter)
                offset = 0.08 * (k - (len(mine) - 1) / 2) if labels is not None else 0.0
                if column == "success":
                    _success(ax, x + offset, parameter.groups, parameter.series)
                else:
                    _metric(ax, x + offset, parameter.groups, column, parameter.series)
                if labels is not None:
                    slanted = sum(len(t) + 2 for t in labels) > 36  # wider than a panel: slant them
                    ax.set_xticks(x, labels, rotation=30 if slanted else 0, ha="right" if slanted else "center")
            numeric = [p for p in mine if p.numeric]
            xs = [at for p in numeric for g in p.groups if (at := shown_x(p, g)) is not None and at > 0]
            if numeric and len(xs) == sum(len(p.groups) for p in numeric) and max(xs) / min(xs) >= 8:
                ax.set_xscale("log")
                if not numeric[0].binned:  # a few values of their own: label them, not the decades
                    ticks = [shown_x(numeric[0], g) for g in numeric[0].groups]
                    ax.set_xticks(ticks, [g.label for g in numeric[0].groups])
                    ax.minorticks_off()
            ax.set_xlabel(shown_label(mine[0]))
            ax.set_ylabel("success (%)" if column == "success" else metric_label(column))
            if column == "success":
                ax.set_ylim(-2, 102)
            ax.grid(alpha=0.3)
            if by is not None and r == 0 and c == 0 and ax.get_legend_handles_labels()[0]:
                ax.legend(title=by, fontsize=8)
    fig.suptitle(f"{title}\nmedian with its 95 % interval (bars), 90th percentile (dashed); success: Wilson 95 %")
    return fig
