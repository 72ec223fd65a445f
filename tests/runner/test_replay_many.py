"""``pushcli replay LOG...``: many logs, a new log each, one table (a row per log, then each metric's
median and 90th percentile), JSON Lines; a bad log among good ones is reported, the others replayed.

The logs are imported synthetic pushes (tests/data/mcube_files.py: the rect1 plate pushed 5 cm along
its x axis), each with the plate drifting sideways by its own amount while pushed, so that the open
loop prediction (straight ahead) misses each by a different distance.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from mcube_files import TRAVEL, UNIX, streams, travel, write_json
from typer.testing import CliRunner

from pushcli.analysis.metrics import PredictMetrics
from pushcli.cli import app
from pushcli.paths import portable
from pushcli.runner.import_mcube import import_mcube
from pushcli.runner.replay import aggregate, find_logs, targets
from pushcli.summaries import Head, Refused, ReplaySummary

RECT1 = Path(__file__).resolve().parents[2] / "configs" / "objects" / "mcube-rect1.yaml"
DRIFTS = (0.0, 0.002, 0.005, 0.009)  # m sideways over the push, one log each
runner = CliRunner()


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    folder = tmp_path_factory.mktemp("replay-many")
    made = []
    for i, drift in enumerate(DRIFTS):
        data = streams()
        obj = data["object_pose"]
        obj[:, 2] += drift * travel(obj[:, 0] - UNIX) / TRAVEL  # the plate's y, along with the push
        source = write_json(folder / f"push-{i}.json", data)
        (summary,) = import_mcube([source], RECT1, folder / "logs" / f"push-{i}.mcap")
        assert summary.log == portable(folder / "logs" / f"push-{i}.mcap")
        made.append(folder / "logs" / f"push-{i}.mcap")
    return made


def replay(*args: str | Path) -> tuple[int, str, str]:
    result = runner.invoke(app, ["replay", *map(str, args)])
    return result.exit_code, result.stdout, result.stderr


def test_two_logs_give_two_json_lines_and_the_aggregate(logs: list[Path], tmp_path: Path) -> None:
    code, out, err = replay(logs[0], logs[1], "--open-loop", "--json", "-o", tmp_path / "out")
    assert code == 0, err
    lines = [json.loads(line) for line in out.splitlines()]
    assert len(lines) == 3  # a line per log, then the aggregate
    # Paths as a log records them (pushcli/paths.py): no absolute path of this machine.
    assert [line["source"] for line in lines[:2]] == [portable(logs[0]), portable(logs[1])]
    assert [line["log"] for line in lines[:2]] == [portable(tmp_path / "out" / f"push-{i}.replay.mcap") for i in (0, 1)]
    assert all((tmp_path / "out" / f"push-{i}.replay.mcap").is_file() for i in (0, 1))
    assert lines[2]["command"] == "replay" and set(lines[2]) == {"command", "aggregate"}
    assert (lines[2]["aggregate"]["logs"], lines[2]["aggregate"]["replayed"]) == (2, 2)
    assert "[1/2] replayed " in err and "[2/2] replayed " in err  # progress on stderr


def test_one_log_keeps_one_summary(logs: list[Path], tmp_path: Path) -> None:
    code, out, _ = replay(logs[0], "--open-loop", "--json", "-o", tmp_path / "one.mcap")
    assert code == 0
    (line,) = out.splitlines()
    assert json.loads(line)["log"] == portable(tmp_path / "one.mcap") and "aggregate" not in json.loads(line)


def table_row(err: str, label: str) -> list[str]:
    (row,) = [line for line in err.splitlines() if line.startswith(f"│ {label} ")]
    return [cell.strip() for cell in row.strip("│").split("│")][1:]


def test_the_table_gives_each_logs_metrics_then_their_median_and_p90(logs: list[Path]) -> None:
    code, out, err = replay(logs[0].parent, "--open-loop", "--json")  # a folder: replays beside each log
    assert code == 0, err
    lines = [json.loads(line) for line in out.splitlines()]
    per_log, totals = lines[:-1], lines[-1]["aggregate"]
    assert [Path(r["source"]).name for r in per_log] == [f"push-{i}.mcap" for i in range(len(DRIFTS))]
    names = list(per_log[0]["metrics"])
    final = [r["metrics"]["final_position_error_m"] for r in per_log]
    assert len(set(np.round(final, 6))) == len(DRIFTS)  # four different pushes, four different errors
    for name in names:
        values = np.array([r["metrics"][name] for r in per_log])
        scale = 1000.0 if name.endswith("_m") else np.degrees(1.0)  # the table's mm and deg
        expected = {"median": np.median(values), "90th percentile": np.percentile(values, 90)}
        assert totals["metrics"][name]["median"] == pytest.approx(expected["median"], abs=1e-15)
        assert totals["metrics"][name]["p90"] == pytest.approx(expected["90th percentile"], abs=1e-15)
        for label, value in expected.items():
            assert table_row(err, label)[names.index(name)] == f"{scale * value:.2f}", (name, label)
    for i, r in enumerate(per_log):
        cells = table_row(err, f"push-{i}")
        assert cells == [f"{(1000.0 if n.endswith('_m') else np.degrees(1.0)) * r['metrics'][n]:.2f}" for n in names]
    assert all(log.with_name(log.name.replace(".mcap", ".replay.mcap")).is_file() for log in logs)
    # Replayed again, the folder's replays are left out: the same four logs.
    assert find_logs([logs[0].parent]) == logs


def test_a_bad_log_among_good_ones_is_reported_and_the_others_run(logs: list[Path], tmp_path: Path) -> None:
    bad = tmp_path / "bad.mcap"
    bad.write_text("not a log")
    code, out, err = replay(logs[0], bad, logs[1], "--open-loop", "--json", "-o", tmp_path / "out")
    assert code == 2
    assert f"[2/3] refused  {bad}: not an MCAP file" in err
    lines = [json.loads(line) for line in out.splitlines()]
    assert len(lines) == 4 and lines[1] == {
        "command": "replay",
        "source": str(bad),
        "error": f"{bad}: not an MCAP file; pushcli logs are MCAP files (.mcap)",
        "bad_input": True,
    }
    assert lines[3]["aggregate"]["replayed"] == 2 and lines[3]["aggregate"]["refused"] == 1
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["push-0.replay.mcap", "push-1.replay.mcap"]
    assert "replayed   2 of 3 logs, 1 refused" in err


def test_settings_are_checked_once_before_any_log(logs: list[Path], tmp_path: Path) -> None:
    code, out, err = replay(logs[0], logs[1], "--camera-rate", "0", "-o", tmp_path / "out")
    assert code == 2 and err.strip() == "--camera-rate must be > 0 Hz, got 0" and not out
    assert not (tmp_path / "out").exists()
    code, _, err = replay(logs[0], logs[1], "-o", tmp_path / "x.mcap")
    assert code == 2 and "with several logs -o is a folder" in err
    assert replay(tmp_path / "nowhere", logs[0])[0] == 2


def test_names_met_again_in_the_output_folder_are_numbered(tmp_path: Path) -> None:
    logs = [tmp_path / "a" / "push.mcap", tmp_path / "b" / "push.mcap"]
    out = targets(logs, tmp_path / "out")
    assert [p.name for p in out] == ["push.replay.mcap", "push-2.replay.mcap"]
    assert targets(logs, None) == [tmp_path / "a" / "push.replay.mcap", tmp_path / "b" / "push.replay.mcap"]


def test_the_aggregate_leaves_out_refused_logs_and_missing_values() -> None:
    def replayed(**metrics: float | None) -> ReplaySummary:
        head = Head("replay", "t", 0, "x.replay.mcap")
        return ReplaySummary(
            head=head,
            success=None,
            source="x.mcap",
            predictor="paper",
            camera_rate_hz=None,
            open_loop=False,
            contact="force",
            metrics=PredictMetrics(**metrics),
            camera_poses=1,
        )

    results = [
        replayed(position_rmse_m=1.0, angle_rmse_rad=None),
        replayed(position_rmse_m=3.0, angle_rmse_rad=2.0),
        Refused("replay", "x", "x: bad", True),
    ]
    totals = aggregate(results)
    assert (totals.logs, totals.replayed, totals.refused) == (3, 2, 1)
    assert totals.metrics["position_rmse_m"] == {"median": 2.0, "p90": pytest.approx(2.8)}  # 1 + 0.9 (3 - 1)
    assert totals.metrics["angle_rmse_rad"] == {"median": 2.0, "p90": 2.0}
    assert totals.metrics["camera_angle_rmse_rad"] == {"median": None, "p90": None}
