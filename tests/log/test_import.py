"""``pushcli import mcube``: a push in the MIT push dataset format (NOTES §5), made by the test from a
simulated push, converts to a log whose streams are the file's; malformed or foreign files exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import load_trial
from pushcli.log.reader import read_log
from pushcli.runner.importer import import_mcube
from pushcli.runner.replay import replay
from pushcli.runner.simulate import simulate

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
OBJECT = CONFIGS / "objects" / "icetea.yaml"
UNIX = 1_460_000_000.25  # the dataset's times are Unix seconds


@pytest.fixture(scope="module")
def mcube_file(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:  # type: ignore[type-arg]
    """A simulated push written out in the MCube format (as the dataset would have recorded it)."""
    folder = tmp_path_factory.mktemp("mcube")
    simulate(load_trial(CONFIGS / "trials" / "predict-icetea.yaml"), folder / "sim.mcap", 0)
    data = read_log(folder / "sim.mcap")
    finger = data.column("/truth/finger", "t", "x", "y")
    force = data.column("/sensors/fingertip", "t", "fx", "fy")
    obj = data.column("/truth/object", "t", "x", "y", "theta")
    content = {
        "tip_pose": [[UNIX + t / 1e9, x, y, 0.0] for t, x, y in finger],
        "ft_wrench": [[UNIX + t / 1e9, fx, fy, 0.0] for t, fx, fy in force],
        "object_pose": [[UNIX + t / 1e9, x, y, th] for t, x, y, th in obj],
    }
    path = folder / "push.json"
    path.write_text(json.dumps(content))
    return path, content


def test_round_trip_of_an_mcube_file(tmp_path: Path, mcube_file: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    path, content = mcube_file
    summary = import_mcube(path, OBJECT, tmp_path / "push.mcap", probe_radius=0.008)
    log = read_log(tmp_path / "push.mcap")
    assert log.metadata["command"] == "import"
    truth = log.column("/truth/object", "t", "x", "y", "theta")
    original = np.asarray(content["object_pose"])
    assert truth[:, 0] / 1e9 == pytest.approx(original[:, 0] - UNIX, abs=1e-6)  # shifted to start at 0
    assert truth[:, 1:] == pytest.approx(original[:, 1:], abs=1e-12)
    tips = log.column("/sensors/fingertip", "t", "x", "y", "fx", "fy")
    wrench = np.asarray(content["ft_wrench"])
    assert len(tips) == len(wrench) == summary["fingertip_samples"]
    assert tips[:, 3:] == pytest.approx(wrench[:, 1:3], abs=1e-12)
    # The object poses thinned to the 15 Hz camera: 15.7 s of them.
    camera = log.column("/sensors/camera", "t")
    assert len(camera) == summary["camera_poses"] and 230 <= len(camera) <= 240
    # A predictor runs on it, and is scored against the file's object poses.
    again = replay(tmp_path / "push.mcap", tmp_path / "replay.mcap", predictor="fused")
    assert again["metrics"]["position_rmse_m"] < 2e-3


GOOD = [[0, 0, 0, 0], [1, 0, 0, 0]]


def push(tip: list) -> str:  # type: ignore[type-arg]
    """A file whose force and object streams are fine, with the given tip stream."""
    return json.dumps({"tip_pose": tip, "ft_wrench": GOOD, "object_pose": GOOD}, allow_nan=True)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("not json at all", "not a JSON file"),
        (json.dumps({"poses": []}), "not an MIT push dataset file"),
        (json.dumps([1, 2, 3]), "not an MIT push dataset file"),
        (push([[0, 0, 0, 0]]), "at least two"),
        (push([[0, 0, 0], [1, 0, 0]]), "tip_pose[0] must be four numbers"),
        (push([[1, 0, 0, 0], [0, 0, 0, 0]]), "goes back in time"),
        (push([[0, 0, 0, 0], [1, float("nan"), 0, 0]]), "not a finite number"),
    ],
)
def test_malformed_and_foreign_files_exit_2(tmp_path: Path, text: str, words: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(text)
    result = CliRunner().invoke(
        app, ["import", "mcube", str(path), "--object", str(OBJECT), "-o", str(tmp_path / "b.mcap")]
    )
    assert result.exit_code == 2, result.output
    assert words in result.output and "Traceback" not in result.output
