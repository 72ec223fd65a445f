"""Statistics of a sweep's results: success rates and error quantiles, overall and per varied value.

Rows are the results table's (text cells, as read back). A success rate comes with its Wilson score
interval (E. B. Wilson, J. Am. Stat. Assoc. 22, 1927); a quantile with the distribution-free
interval between two order statistics (W. J. Conover, *Practical Nonparametric Statistics*, 3rd
ed., 1999, §3.2), so neither assumes anything about how errors are distributed. Numbers drawn from
a range (``uniform``, ``relative``) are grouped into equal-width bins over that range; grid, choice
and cycle values are groups of their own.
"""

from __future__ import annotations

import json
import math
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

#: The error metrics a report shows by default, per command (named as in docs/summaries.md#json-summaries).
ERROR_METRICS: dict[str, tuple[str, ...]] = {
    "push": ("final_position_error_m", "final_angle_error_rad"),
    "predict": ("position_rmse_m", "angle_rmse_rad", "camera_position_rmse_m"),
    "explore": (),
}
CONFIDENCE = 0.95
QUANTILES = (0.5, 0.9)


def metric_scale(name: str) -> tuple[float, str]:
    """Factor and unit a metric is shown in (m as mm, rad as deg, others as they are)."""
    if name.endswith("_m"):
        return 1000.0, "mm"
    if name.endswith("_rad"):
        return math.degrees(1.0), "deg"
    if name.endswith("_s"):
        return 1.0, "s"
    return 1.0, ""


def metric_label(name: str) -> str:
    """``final_position_error_m`` -> ``final position error (mm)``; ``angle_rmse_rad`` -> ``angle RMSE (deg)``."""
    _, unit = metric_scale(name)
    stem = name.rsplit("_", 1)[0] if unit else name
    words = ["RMSE" if word == "rmse" else word for word in stem.split("_")]
    return " ".join(words) + (f" ({unit})" if unit else "")


def wilson_interval(successes: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The Wilson score interval of a success rate: the rates ``p`` with ``(k/n - p)^2 <= z^2 p (1 - p) / n``.

    Returns (0, 1) for ``n = 0``.
    """
    if n == 0:
        return 0.0, 1.0
    z = statistics.NormalDist().inv_cdf(0.5 + confidence / 2.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # At k = 0 (k = n) the lower (upper) end is exactly 0 (1); computed, it is off by a rounding.
    return (0.0 if successes == 0 else centre - half), (1.0 if successes == n else centre + half)


def _binomial_cdf(n: int, q: float) -> np.ndarray:
    """``P(B <= k)`` for k = 0..n, B ~ Binomial(n, q) (log-space terms, so any n works)."""
    k = np.arange(n + 1)
    log_pmf = np.array([math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1) for i in k])
    log_pmf += k * math.log(q) + (n - k) * math.log1p(-q)
    return np.cumsum(np.exp(log_pmf))


def quantile_interval(values: Sequence[float], q: float, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """An interval that holds the ``q``-quantile with at least ``confidence``: ``[x_(l), x_(u)]``.

    ``l`` is the largest rank with ``P(B < l) <= alpha / 2`` and ``u`` the smallest with
    ``P(B < u) >= 1 - alpha / 2``, B ~ Binomial(n, q) (Conover §3.2); an end that no rank reaches
    (too few values) is infinite.
    """
    x = np.sort(np.asarray(values, dtype=float))
    n = len(x)
    if n == 0:
        return -math.inf, math.inf
    alpha = 1.0 - confidence
    cdf = _binomial_cdf(n, q)  # cdf[r - 1] = P(B < r)
    ranks = np.arange(1, n + 1)
    lower = ranks[cdf[:n] <= alpha / 2 + 1e-12]
    upper = ranks[cdf[:n] >= 1 - alpha / 2 - 1e-12]
    lo = float(x[lower[-1] - 1]) if len(lower) else -math.inf
    hi = float(x[upper[0] - 1]) if len(upper) else math.inf
    return lo, hi


@dataclass(frozen=True)
class Quantiles:
    """A metric's median and 90th percentile over a group, each with its interval."""

    n: int
    median: float
    median_interval: tuple[float, float]
    p90: float
    p90_interval: tuple[float, float]


@dataclass(frozen=True)
class Group:
    """One value (or bin) of a varied key, and how its trials went."""

    label: str
    x: float | None  # where it sits on a numeric axis (the value, or the bin's centre)
    trials: int  # rows in the group
    failed: int  # rows whose trial did not finish (status failed)
    rated: int  # finished rows with a success verdict
    successes: int
    success_interval: tuple[float, float]
    metrics: dict[str, Quantiles]
    edges: tuple[float, float] | None = None  # a bin's ends, in its key's unit (SI)

    @property
    def success_rate(self) -> float | None:
        """Successes over rated trials (None when none is rated)."""
        return self.successes / self.rated if self.rated else None


@dataclass(frozen=True)
class Parameter:
    """A varied key (or one part of it) and its groups; ``series`` the value of the ``by`` key."""

    name: str  # column (with [i] for a vector's component)
    label: str  # for people
    numeric: bool  # groups sit on a number line
    groups: tuple[Group, ...]
    series: str | None = None
    binned: bool = False  # groups are bins of a range (else values of their own)
    unit: str = ""  # the values' SI unit where the sweep tells it (m, rad)


def shown_label(parameter: Parameter) -> str:
    """A varied key's label as people read it: an angle in degrees (``goal turn (deg)``)."""
    return parameter.label.replace("(rad)", "(deg)") if parameter.unit == "rad" else parameter.label


def shown_x(parameter: Parameter, group: Group) -> float | None:
    """Where a group sits on its key's axis as people read it (an angle in degrees)."""
    if group.x is None or parameter.unit != "rad":
        return group.x
    return math.degrees(group.x)


def shown_value(parameter: Parameter, group: Group) -> str:
    """A group's value as people read it: a bin of angles with its ends in degrees (``[-45, -27)``)."""
    if parameter.unit != "rad" or group.edges is None:
        return group.label
    lo, hi = (math.degrees(v) for v in group.edges)
    return f"[{lo + 0.0:.4g}, {hi + 0.0:.4g}{group.label[-1]}"


def number(text: str) -> float | None:
    """A table cell as a number, None when empty or not a number."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def group_stats(
    label: str,
    x: float | None,
    rows: Sequence[dict[str, str]],
    metrics: Sequence[str],
    edges: tuple[float, float] | None = None,
) -> Group:
    """Success rate and error quantiles over some rows (a bin's with its ``edges``)."""
    finished = [r for r in rows if r.get("status") == "ok"]
    rated = [r for r in finished if r.get("success") in ("true", "false")]
    successes = sum(1 for r in rated if r["success"] == "true")
    found: dict[str, Quantiles] = {}
    for name in metrics:
        values = [v for v in (number(r.get(name, "")) for r in finished) if v is not None]
        if values:
            median, p90 = (float(np.quantile(values, q)) for q in QUANTILES)
            found[name] = Quantiles(
                len(values), median, quantile_interval(values, 0.5), p90, quantile_interval(values, 0.9)
            )
    return Group(
        label,
        x,
        len(rows),
        len(rows) - len(finished),
        len(rated),
        successes,
        wilson_interval(successes, len(rated)),
        found,
        edges,
    )


def _compact(value: Any) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{key} {_compact(item)}" for key, item in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_compact(item) for item in value) + "]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def value_label(text: str) -> str:
    """A varied value as people read it: a config file by its name, a mapping as ``key value``."""
    if text.endswith((".yaml", ".yml")):
        return Path(text).stem
    try:
        data = json.loads(text)
    except ValueError:
        data = None
    if isinstance(data, dict | list):
        text = _compact(data)[1:-1] if isinstance(data, dict) else _compact(data)
    return text if len(text) <= 48 else text[:47] + "…"


def _component_names(length: int) -> tuple[tuple[str, str], ...]:
    """A pose's parts, a point's, or a vector's indices, each with its unit."""
    if length in (2, 3):
        return (("x (m)", "m"), ("y (m)", "m"), ("theta (rad)", "rad"))[:length]
    return tuple((f"[{i}]", "") for i in range(length))


def _cell_component(text: str, index: int | None) -> float | None:
    if index is None:
        return number(text)
    try:
        values = json.loads(text)
    except ValueError:
        return None
    return float(values[index]) if isinstance(values, list) and index < len(values) else None


def _binned(
    name: str,
    label: str,
    rows: Sequence[dict[str, str]],
    column: str,
    index: int | None,
    span: tuple[float, float],
    bins: int,
    metrics: Sequence[str],
    unit: str = "",
) -> Parameter:
    low, high = span
    edges = np.linspace(low, high, bins + 1)
    groups = []
    for i in range(bins):
        inside = []
        for row in rows:
            value = _cell_component(row.get(column, ""), index)
            if value is not None and (edges[i] <= value < edges[i + 1] or (i == bins - 1 and value == edges[-1])):
                inside.append(row)
        text = f"[{edges[i]:.4g}, {edges[i + 1]:.4g}" + ("]" if i == bins - 1 else ")")
        ends = (float(edges[i]), float(edges[i + 1]))
        groups.append(group_stats(text, 0.5 * (ends[0] + ends[1]), inside, metrics, ends))
    return Parameter(name, label, True, tuple(groups), binned=True, unit=unit)


def parameters(
    vary: Sequence[dict[str, Any]], rows: Sequence[dict[str, str]], metrics: Sequence[str], bins: int = 5
) -> list[Parameter]:
    """The groups of every varied key (as described in ``sweep.json``'s ``vary``) over some rows."""
    found: list[Parameter] = []
    for v in vary:
        key, kind = v["key"], v["kind"]
        if kind in ("grid", "choice", "cycle"):
            texts = list(dict.fromkeys(v["cells"]))
            if len(texts) < 2:
                continue  # a single value does not vary
            numeric = all(number(t) is not None for t in texts)
            groups = tuple(
                group_stats(
                    value_label(t), number(t) if numeric else None, [r for r in rows if r.get(key) == t], metrics
                )
                for t in texts
            )
            found.append(Parameter(key, key, numeric, groups))
        elif kind == "uniform" and isinstance(v["low"], list):
            names = _component_names(len(v["low"]))
            for i, (lo, hi) in enumerate(zip(v["low"], v["high"], strict=True)):
                if hi > lo:
                    part_name, unit = names[i]
                    label = f"{key} {part_name}"
                    found.append(_binned(f"{key}[{i}]", label, rows, key, i, (lo, hi), bins, metrics, unit))
        elif kind == "uniform":
            if v["high"] > v["low"]:
                found.append(_binned(key, key, rows, key, None, (v["low"], v["high"]), bins, metrics))
        elif kind == "relative":
            for part, unit in (("distance", "m"), ("heading", "rad"), ("turn", "rad")):
                lo, hi = v[part]
                column = f"{key}.{part}"
                if hi > lo:
                    label = f"{key} {part} ({unit})"
                    found.append(_binned(column, label, rows, column, None, (lo, hi), bins, metrics, unit))
    return found


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def group_data(group: Group) -> dict[str, Any]:
    """A group as plain JSON data (an unbounded interval end as null)."""
    return {
        "label": group.label,
        "x": group.x,
        "trials": group.trials,
        "failed": group.failed,
        "rated": group.rated,
        "successes": group.successes,
        "success_rate": group.success_rate,
        "success_interval": list(group.success_interval) if group.rated else None,
        "metrics": {
            name: {
                "n": q.n,
                "median": q.median,
                "median_interval": [_finite(v) for v in q.median_interval],
                "p90": q.p90,
                "p90_interval": [_finite(v) for v in q.p90_interval],
            }
            for name, q in group.metrics.items()
        },
    }


def group_from_data(data: dict[str, Any], label: str = "all", x: float | None = None) -> Group:
    """A group read back from :func:`group_data`'s JSON (given its ``label`` and ``x`` where the JSON
    leaves them out): a null interval end is an open one (infinite), a null success interval that
    of no rated trial, (0, 1)."""

    def ends(pair: list[float | None]) -> tuple[float, float]:
        lo, hi = pair
        return (-math.inf if lo is None else lo), (math.inf if hi is None else hi)

    metrics = {
        name: Quantiles(q["n"], q["median"], ends(q["median_interval"]), q["p90"], ends(q["p90_interval"]))
        for name, q in data["metrics"].items()
    }
    rate = data["success_interval"]
    interval = (0.0, 1.0) if rate is None else (rate[0], rate[1])
    return Group(label, x, data["trials"], data["failed"], data["rated"], data["successes"], interval, metrics)


def aggregates(rows: Sequence[dict[str, str]], metrics: Sequence[str]) -> Group:
    """A sweep's aggregates for its summary: the success rate and each metric's quantiles over every
    recorded row (the results table's text cells, by column), one group."""
    return group_stats("all", None, rows, metrics)


def aggregates_data(group: Group) -> dict[str, Any]:
    """A sweep's aggregates as its JSON summary writes them: :func:`group_data` without ``label`` and ``x``."""
    return {key: value for key, value in group_data(group).items() if key not in ("label", "x")}
