"""Typed summaries (pushcli/summaries.py): each command's ``--json`` line and its log's ``/summary``
are the record's ``to_json()``; ``from_json`` reads either back to an equal record that writes the
same bytes again (keys, order, values); optional keys appear only where the command writes them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import Printed
from typer.testing import CliRunner

from pushcli.analysis.metrics import PredictMetrics, PushMetrics, SimulateMetrics
from pushcli.cli import app
from pushcli.log.reader import read_log
from pushcli.summaries import (
    SUMMARIES,
    ExploreSummary,
    FitSummary,
    Head,
    ImportSummary,
    PredictSummary,
    PushSummary,
    Refused,
    ReplaySummary,
    SimulateSummary,
    StoppedSummary,
    SweepSummary,
    summary_from_json,
)

ROOT = Path(__file__).resolve().parents[1]
TRIALS = ROOT / "configs" / "trials"
runner = CliRunner()


@pytest.fixture(scope="module")
def printed(every_command: Printed) -> dict[str, tuple[str, Path | None]]:
    """Each command's ``--json`` line on short settings, and the log holding its ``/summary``
    (tests/conftest.py's ``every_command``)."""
    return {name: (lines[0], log) for name, (lines, log) in every_command.items() if name in KINDS}


KINDS = {
    "simulate": SimulateSummary,
    "predict": PredictSummary,
    "predict, warned": PredictSummary,
    "push": PushSummary,
    "explore": ExploreSummary,
    "explore, failed": ExploreSummary,
    "replay": ReplaySummary,
    "import mcube, one file": ImportSummary,
    "fit": FitSummary,
    "sweep": SweepSummary,
}


@pytest.mark.parametrize("name", list(KINDS))
def test_the_json_line_and_the_log_s_summary_read_back_to_the_same_bytes(
    printed: dict[str, tuple[str, Path | None]], name: str
) -> None:
    line, log = printed[name]
    data = json.loads(line)
    summary = summary_from_json(data)
    assert type(summary) is KINDS[name]
    assert json.dumps(summary.to_json(), separators=(",", ":")) == line  # keys, order and values
    assert summary_from_json(summary.to_json()) == summary
    if log is not None:
        recorded = read_log(log).summary()
        assert recorded == data and list(recorded) == list(data)  # type: ignore[arg-type]


def test_optional_keys_are_written_only_when_the_command_writes_them(
    printed: dict[str, tuple[str, Path | None]],
) -> None:
    def keys(name: str) -> list[str]:
        return list(json.loads(printed[name][0]))

    assert "warnings" not in keys("predict") and "warnings" in keys("predict, warned")
    assert "estimates_file" in keys("explore") and "failure" not in keys("explore")
    failed = keys("explore, failed")
    assert "estimates_file" not in failed
    assert failed[failed.index("wall_time_s") + 1 : failed.index("success")] == ["failure"]  # as the run wrote it
    assert "belief" in keys("fit") and "error" not in keys("push")
    assert keys("import mcube, one file")[4:11] == [
        "source",
        "meta",
        "repairs",
        "force",
        "force_check",
        "outline",
        "notes",
    ]


def test_the_typed_fields_are_the_summary_s_values(printed: dict[str, tuple[str, Path | None]]) -> None:
    push = summary_from_json(json.loads(printed["push"][0]))
    assert isinstance(push, PushSummary) and isinstance(push.metrics, PushMetrics)
    data = json.loads(printed["push"][0])
    assert push.metrics.final_position_error_m == data["metrics"]["final_position_error_m"]
    assert push.success is data["success"] and push.log == data["log"] and push.pushes == tuple(data["pushes"])
    explore = summary_from_json(json.loads(printed["explore, failed"][0]))
    assert isinstance(explore, ExploreSummary) and explore.failure is not None and explore.success is False
    assert explore.failure.action == "time"
    replay = summary_from_json(json.loads(printed["replay"][0]))
    assert isinstance(replay, ReplaySummary) and replay.camera_rate_hz == 5.0 and not replay.open_loop


def test_a_run_stopped_early_reads_back_with_its_header_and_error(tmp_path: Path) -> None:
    log = tmp_path / "off.mcap"
    sets = ["table={min: [0.0, -0.6], max: [1.2, 0.3]}", "perturbations=[{time: 0.5, impulse: [0.0, 3.0]}]"]
    args = ["predict", TRIALS / "predict-icetea.yaml", "-o", log, *(a for s in sets for a in ("--set", s))]
    assert runner.invoke(app, [*map(str, args), "--json"]).exit_code == 1
    data = read_log(log).summary()
    assert data is not None
    summary = summary_from_json(data)
    assert isinstance(summary, StoppedSummary) and summary.header == {"predictor": "paper"}
    assert summary.error is not None and "left the table" in summary.error and summary.success is None
    assert json.dumps(summary.to_json()) == json.dumps(data)


def test_each_command_s_class_is_found_by_its_name_and_refuses_what_is_not_its_summary() -> None:
    assert {name: kind.COMMAND for name, kind in SUMMARIES.items()} == {name: name for name in SUMMARIES}
    with pytest.raises(ValueError, match="command 'validate'"):
        summary_from_json({"command": "validate", "path": "x.yaml"})
    with pytest.raises(ValueError, match="not a push summary"):
        summary_from_json({"command": "push", "trial": "t", "seed": 0, "log": None, "sim_time_s": 1.0})


def test_metrics_give_the_summary_s_keys_in_the_documented_order() -> None:
    simulated = ["object_travel_m", "object_rotation_rad", "max_finger_force_n"]
    assert list(SimulateMetrics(0.1, 0.2, 0.3).as_dict()) == simulated
    assert list(PredictMetrics().as_dict())[4:6] == ["final_position_error_m", "final_angle_error_rad"]
    assert PushMetrics(contact_losses=2).as_dict()["contact_losses"] == 2
    assert set(PredictMetrics().as_dict().values()) == {None}


def test_a_refused_input_writes_bad_input_only_for_replay() -> None:
    assert Refused("import", "a.json", "bad").to_json() == {"command": "import", "source": "a.json", "error": "bad"}
    assert list(Refused("replay", "a.mcap", "bad", True).to_json()) == ["command", "source", "error", "bad_input"]


def test_the_head_s_properties_are_its_keys() -> None:
    head = Head("fit", "rect1", 0, None, 1.5, 0.25)
    summary = StoppedSummary(head=head, success=None, error="stopped")
    assert (summary.command, summary.trial, summary.seed, summary.log) == ("fit", "rect1", 0, None)
    assert (summary.sim_time_s, summary.wall_time_s) == (1.5, 0.25)
