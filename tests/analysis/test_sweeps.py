"""A sweep's statistics (Wilson and order-statistic intervals, groups, bins) and `pushcli report`."""

from __future__ import annotations

import csv
import json
import math
import statistics
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.analysis.sweep_figure import draw_report
from pushcli.analysis.sweeps import group_stats, parameters, quantile_interval, value_label, wilson_interval
from pushcli.cli import app
from pushcli.sweep.report import make_report

runner = CliRunner()


@pytest.mark.parametrize(("k", "n"), [(0, 10), (3, 10), (10, 10), (81, 263), (199, 200)])
def test_wilson_interval_ends_solve_the_score_equation(k: int, n: int) -> None:
    """Wilson (1927): the interval's ends are the rates p with (k/n - p)^2 = z^2 p (1 - p) / n."""
    z = statistics.NormalDist().inv_cdf(0.975)
    lo, hi = wilson_interval(k, n)
    assert 0.0 <= lo <= k / n <= hi <= 1.0
    for p in (lo, hi):
        if 0.0 < p < 1.0:
            assert (k / n - p) ** 2 == pytest.approx(z * z * p * (1 - p) / n, rel=1e-9)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_newcombes_worked_example() -> None:
    # R. G. Newcombe, Stat. Med. 17 (1998) 857, Table II, method 3: 81/263 -> 0.2553-0.3662
    lo, hi = wilson_interval(81, 263)
    assert (round(lo, 4), round(hi, 4)) == (0.2553, 0.3662)


def test_median_interval_of_ten_values_is_the_2nd_to_the_9th() -> None:
    # Conover (1999) §3.2: for n = 10 the 95 % interval of the median is (x_(2), x_(9)), 97.9 %
    values = [5.0, 1.0, 9.0, 3.0, 7.0, 2.0, 8.0, 4.0, 10.0, 6.0]
    assert quantile_interval(values, 0.5) == (2.0, 9.0)
    assert quantile_interval(values[:5], 0.5) == (-math.inf, math.inf)  # 5 values cannot give 95 %


@pytest.mark.parametrize(("n", "q"), [(20, 0.5), (57, 0.9), (200, 0.5), (200, 0.9)])
def test_quantile_interval_covers_with_its_confidence(n: int, q: float) -> None:
    """Coverage counted on uniform samples (the q-quantile of U(0, 1) is q), against the claimed 95 %."""
    rng = np.random.default_rng(5)
    hits = 0
    for _ in range(2000):
        lo, hi = quantile_interval(rng.uniform(size=n), q)
        hits += lo <= q <= hi
    assert hits / 2000 >= 0.95 - 3 * math.sqrt(0.95 * 0.05 / 2000)


def rows_of(specs: list[tuple[str, str, float, str]]) -> list[dict[str, str]]:
    return [
        {"id": str(i), "object": obj, "status": status, "success": success, "final_position_error_m": str(error)}
        for i, (obj, status, error, success) in enumerate(specs)
    ]


def test_groups_count_successes_and_failures() -> None:
    rows = rows_of(
        [
            ("a.yaml", "ok", 0.002, "true"),
            ("a.yaml", "ok", 0.004, "false"),
            ("a.yaml", "failed", math.nan, ""),
            ("b.yaml", "ok", 0.001, "true"),
        ]
    )
    a = group_stats("a", None, [r for r in rows if r["object"] == "a.yaml"], ["final_position_error_m"])
    assert (a.trials, a.failed, a.rated, a.successes, a.success_rate) == (3, 1, 2, 1, 0.5)
    assert a.metrics["final_position_error_m"].median == pytest.approx(0.003)
    vary = [{"key": "object", "kind": "cycle", "cells": ["a.yaml", "b.yaml"]}]
    (found,) = parameters(vary, rows, ["final_position_error_m"])
    assert [g.label for g in found.groups] == ["a", "b"] and not found.numeric


def test_drawn_values_are_binned_over_their_range() -> None:
    distances = [0.05, 0.11, 0.17, 0.3]
    rows = [{"id": str(i), "status": "ok", "success": "true", "goal.distance": str(d)} for i, d in enumerate(distances)]
    vary = [{"key": "goal", "kind": "relative", "distance": [0.05, 0.30], "heading": [0.0, 0.0], "turn": [0.0, 0.0]}]
    (found,) = parameters(vary, rows, [], bins=5)  # heading and turn are fixed: not reported
    assert found.label == "goal distance (m)" and found.numeric
    assert [g.trials for g in found.groups] == [1, 1, 1, 0, 1]  # the top edge belongs to the last bin
    assert [g.x for g in found.groups] == pytest.approx([0.075, 0.125, 0.175, 0.225, 0.275])


def test_value_labels() -> None:
    assert value_label("../objects/coffee.yaml") == "coffee"
    assert value_label('{"m_max_scale": 0.5}') == "m_max_scale 0.5"
    assert value_label("15") == "15"


# --- pushcli report ------------------------------------------------------------------------------


def make_folder(tmp_path: Path) -> Path:
    folder = tmp_path / "sweep"
    folder.mkdir()
    vary = [
        {"key": "object", "kind": "cycle", "values": ["a.yaml", "b.yaml"], "cells": ["a.yaml", "b.yaml"]},
        {"key": "robot.sensors.camera.rate", "kind": "grid", "values": [1, 15], "cells": ["1", "15"]},
        {"key": "goal", "kind": "relative", "to": "start", "distance": [0.1, 0.3], "heading": [0, 0], "turn": [0, 0]},
    ]
    info = {"fingerprint": "x", "name": "push-icetea", "task": "push", "trials": 8, "vary": vary}
    (folder / "sweep.json").write_text(json.dumps(info), encoding="utf-8")
    header = ["id", "object", "robot.sensors.camera.rate", "goal", "goal.distance", "seed", "status", "error"]
    header += ["final_position_error_m", "final_angle_error_rad", "success", "log"]
    with open(folder / "results.csv", "w", encoding="utf-8", newline="") as file:
        writer = csv.writer(file, lineterminator="\n")
        writer.writerow(header)
        for i in range(8):
            obj, rate, distance = ("a.yaml", "b.yaml")[i % 2], ("1", "15")[i // 4], 0.1 + 0.025 * i
            ok = i != 5
            row = [i, obj, rate, "[0.7, 0.0, 0.0]", distance, i, "ok" if ok else "failed", "" if ok else "died"]
            row += [0.001 * (i + 1), 0.01, "true" if i != 2 else "false", ""] if ok else ["", "", "", ""]
            writer.writerow(row)
    return folder


def test_report_prints_a_table_and_writes_a_figure(tmp_path: Path) -> None:
    folder = make_folder(tmp_path)
    result = runner.invoke(app, ["report", str(folder), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["metrics"] == ["final_position_error_m", "final_angle_error_rad"]
    overall = data["overall"]
    assert (overall["trials"], overall["failed"], overall["rated"], overall["successes"]) == (8, 1, 7, 6)
    assert overall["metrics"]["final_position_error_m"]["median"] == pytest.approx(0.004)
    names = [p["name"] for p in data["parameters"]]
    assert names == ["object", "robot.sensors.camera.rate", "goal.distance"]
    rate = data["parameters"][1]
    assert [(g["label"], g["x"], g["trials"]) for g in rate["groups"]] == [("1", 1.0, 4), ("15", 15.0, 4)]
    assert Path(data["png"]).stat().st_size > 10_000 and data["png"] == str(folder / "report.png")
    assert "push-icetea sweep" in result.output and "6/7" in result.output


def test_report_by_a_key_and_its_errors(tmp_path: Path) -> None:
    folder = make_folder(tmp_path)
    result = runner.invoke(app, ["report", str(folder), "--by", "object", "-o", str(tmp_path / "r.png"), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert [(p["name"], p["series"]) for p in data["parameters"]] == [
        ("robot.sensors.camera.rate", "a"),
        ("goal.distance", "a"),
        ("robot.sensors.camera.rate", "b"),
        ("goal.distance", "b"),
    ]
    assert (tmp_path / "r.png").exists()
    for args, words in (
        (["--by", "goal"], "--by goal: not a grid, choice or cycle key of this sweep"),
        (["--metric", "speed"], "--metric speed: not a column of the results table"),
    ):
        result = runner.invoke(app, ["report", str(folder), *args])
        assert result.exit_code == 2 and words in result.output, result.output
    result = runner.invoke(app, ["report", str(tmp_path)])
    assert result.exit_code == 2 and "not a sweep's folder (no sweep.json" in result.output


def table_lines(output: str) -> list[str]:
    """The report's table as printed (title to caption), without the line that names the PNG."""
    return [line.rstrip() for line in output.splitlines() if not line.startswith("wrote")]


@pytest.mark.parametrize("args", [[], ["--by", "object"]])
def test_the_report_table_fits_120_columns(tmp_path: Path, args: list[str]) -> None:
    """Three varied keys, success and two metrics: within a 100-120 column terminal (it took ~190)."""
    folder = make_folder(tmp_path)
    result = runner.invoke(app, ["report", str(folder), *args, "-o", str(tmp_path / "r.png")])
    assert result.exit_code == 0, result.output
    lines = table_lines(result.output)
    assert max(len(line) for line in lines) <= 120, "\n".join(lines)
    assert any("final position" in line for line in lines) and any("6/7" in line for line in lines)


def test_intervals_are_written_one_way_with_unknown_ends_as_a_question_mark(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from pushcli.analysis.sweeps import group_from_data
    from pushcli.cli.render import show_sweep
    from pushcli.summaries import Head, SweepSummary

    folder = make_folder(tmp_path)
    output = runner.invoke(app, ["report", str(folder), "-o", str(tmp_path / "r.png")]).output
    # 4 trials per camera rate: no order statistic holds the median with 95 % (Conover §3.2): both ends unknown.
    assert "[?, ?]" in output and "(? to ?)" not in output and "(- to -)" not in output
    metric = {"n": 3, "median": 0.002, "median_interval": [None, None], "p90": 0.003, "p90_interval": [None, None]}
    numbers = {"trials": 3, "failed": 0, "rated": 0, "successes": 0, "success_interval": None}
    aggregates = group_from_data({**numbers, "metrics": {"final_position_error_m": metric}})
    head = Head("sweep", "t", 0, "f/logs", 2.0, 1.0)
    counts = {"trials": 3, "completed": 3, "failed": 0, "pending": 0}
    files = {"results": "f/results.csv", "folder": "f"}
    show_sweep(SweepSummary(head=head, success=None, **counts, **files, aggregates=aggregates))
    line = next(line for line in capsys.readouterr().err.splitlines() if line.startswith("final_position_error_m"))
    assert line == "final_position_error_m  median 2.00 mm (95 % interval [?, ?] mm), 90th percentile 3.00 mm"


def test_angles_read_in_degrees_and_stay_radians_in_json(tmp_path: Path) -> None:
    """A goal's heading drawn from [-pi, pi] rad: the table and the figure's axis say deg; --json keeps SI."""
    folder = tmp_path / "sweep"
    folder.mkdir()
    vary = [{"key": "goal", "kind": "relative", "to": "start", "distance": [0.1, 0.1], "heading": [-math.pi, math.pi],
             "turn": [0.0, 0.0]}]  # fmt: skip
    info = {"fingerprint": "x", "name": "s", "task": "push", "trials": 10, "vary": vary}
    (folder / "sweep.json").write_text(json.dumps(info))
    with open(folder / "results.csv", "w", encoding="utf-8", newline="") as file:
        writer = csv.writer(file, lineterminator="\n")
        writer.writerow(["id", "goal.heading", "status", "final_position_error_m", "final_angle_error_rad", "success"])
        for i in range(10):
            writer.writerow([i, -math.pi + 0.2 * math.pi * (i + 0.5), "ok", 0.001 * (i + 1), 0.01, "true"])
    result = runner.invoke(app, ["report", str(folder), "--json", "-o", str(tmp_path / "r.png")])
    assert result.exit_code == 0, result.output
    lines = table_lines(result.output[: result.output.index("{")])
    assert "goal heading (deg)" in lines and "  [-180, -108)" in [line[:14] for line in lines]
    assert not any("(rad)" in line for line in lines)
    (heading,) = json.loads(result.stdout)["parameters"]
    assert heading["label"] == "goal heading (rad)"  # the contract's SI units
    assert heading["groups"][0]["x"] == pytest.approx(-math.pi + 0.2 * math.pi)  # the first fifth's centre, rad
    fig = draw_report(make_report(folder).parameters, ["final_position_error_m"], "s")
    success = fig.axes[0]
    assert success.get_xlabel() == "goal heading (deg)"
    assert success.lines[0].get_xdata()[0] == pytest.approx(-144.0)  # the same centre: -180 + 36 deg
    plt.close(fig)
