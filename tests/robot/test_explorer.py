"""Exploration end to end in the simulator: the robot measures what the object config holds as truth.

Bars (Exploration issue): relative error <= 2 % for mass and table friction, <= 3 % for finger
friction, at default sensor noise, 10 repetitions, within 60 s of simulated time. The runs are
seeded, so each assertion checks one fixed, reproducible run.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import load_estimates, load_trial, parse_override
from pushcli.model.shapes import Polygon, Rectangle
from pushcli.robot.programs.explore_record import faces_to_push
from pushcli.runner.explore import explore

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TRIAL = CONFIGS / "trials" / "explore-icetea.yaml"
BARS = {"mass": 0.02, "table_static": 0.02, "table_kinetic": 0.02, "finger_static": 0.03, "finger_kinetic": 0.03}


def trial_with(*overrides: str):  # type: ignore[no-untyped-def]
    return load_trial(TRIAL, [parse_override(o) for o in overrides])


def test_faces_through_the_centre_of_a_rectangle_and_a_pentagon() -> None:
    faces = faces_to_push(Rectangle((0.2, 0.1)), np.array([0.6, 0.0, np.pi / 2]), margin=0.01)
    assert len(faces) == 4
    for face in faces:
        # The touched point is the face's foot from the centre; pushing along inward goes through it.
        towards_centre = np.array([0.6, 0.0]) - face.point
        cross = face.inward[0] * towards_centre[1] - face.inward[1] * towards_centre[0]
        assert cross == pytest.approx(0.0, abs=1e-12)
        assert float(face.inward @ towards_centre) == pytest.approx(face.depth)
    assert sorted(round(f.depth, 6) for f in faces) == [0.05, 0.05, 0.1, 0.1]
    pentagon = Polygon(tuple((0.06 * np.cos(a), 0.06 * np.sin(a)) for a in 2 * np.pi * np.arange(5) / 5))
    faces = faces_to_push(pentagon, np.zeros(3), margin=0.01)
    assert len(faces) == 5  # every face of a regular polygon has its foot at its middle
    assert all(f.depth == pytest.approx(0.06 * np.cos(np.pi / 5)) for f in faces)
    # A corner margin wider than half a face leaves nothing to touch.
    assert faces_to_push(pentagon, np.zeros(3), margin=0.04) == []


@pytest.mark.parametrize("name", ["icetea", "coffee", "cereal", "mcube-hex"])
def test_exploration_measures_the_paper_objects_and_the_hexagon(tmp_path: Path, name: str) -> None:
    trial = trial_with(f"object={CONFIGS}/objects/{name}.yaml")
    summary = explore(trial, tmp_path / "explore.mcap", seed=0)
    assert summary.success is True, summary.failure
    assert summary.sim_time_s <= 60.0
    for key, bar in BARS.items():
        found = summary.estimates[key]
        assert found.n == 10
        assert found.value == pytest.approx(summary.truth[key], rel=bar), key
    # The estimates file is what a trial's belief: accepts, about this object. The summary names it as
    # a log records a path outside the working folder: by its name (pushcli/paths.py).
    path = tmp_path / "explore.estimates.yaml"
    assert summary.estimates_file == path.name
    estimates = load_estimates(path)
    assert estimates.object == trial.object.name
    assert estimates.mass.value == summary.estimates["mass"].value
    believed = load_trial(
        TRIAL,
        [
            parse_override(f"belief={path}"),
            parse_override(f"object={CONFIGS}/objects/{name}.yaml"),
        ],
    )
    assert believed.belief.model(believed.object).mass == estimates.mass.value


def test_too_heavy_an_object_fails_cleanly_without_numbers(tmp_path: Path) -> None:
    summary = explore(trial_with("object.mass=8.0"), tmp_path / "heavy.mcap", seed=0)
    assert summary.success is False
    assert summary.failure.action == "table friction"
    assert "too heavy" in summary.failure.reason
    assert summary.estimates == {}
    assert summary.estimates_file is None and not list(tmp_path.glob("*.yaml"))


def test_a_light_slippery_object_gets_no_finger_friction(tmp_path: Path) -> None:
    """0.1 kg at table friction 0.15 holds 0.15 N: no safe press stands out of 0.02 N of noise."""
    bench = Path(__file__).resolve().parents[2] / "bench" / "objects" / "light-slippery.yaml"
    action, words = "finger friction", "too weak against the force noise"
    for seed in (0, 1):
        summary = explore(trial_with(f"object={bench}"), tmp_path / f"light-{seed}.mcap", seed=seed)
        assert summary.success is False
        assert summary.failure.action == action and words in summary.failure.reason
        assert "finger_static" not in summary.estimates and "finger_kinetic" not in summary.estimates
        assert summary.estimates_file is None


def test_an_object_pushed_out_of_reach_fails_cleanly(tmp_path: Path) -> None:
    summary = explore(trial_with("start=[0.95, 0.0, 0.0]"), tmp_path / "far.mcap", seed=0)
    assert summary.success is False
    assert summary.failure.action == "reach"
    # What the finished repetitions measured is reported; nothing for the failed one.
    done = summary.failure.repetition - 1
    assert summary.estimates and all(e.n == done for e in summary.estimates.values())
    assert summary.estimates_file is None


def test_explore_command_json_and_exit_codes(tmp_path: Path) -> None:
    runner = CliRunner()
    out, estimates = tmp_path / "run.mcap", tmp_path / "icetea.estimates.yaml"
    ok = runner.invoke(
        app,
        ["explore", str(TRIAL), "-o", str(out), "--estimates-out", str(estimates), "--set", "repetitions=2", "--json"],
    )
    assert ok.exit_code == 0, ok.output
    summary = json.loads(ok.stdout[ok.stdout.index("{") :])
    assert summary["command"] == "explore" and summary["estimates_file"] == estimates.name
    assert set(summary["estimates"]) == set(BARS) and set(summary["truth"]) == set(BARS)
    assert estimates.exists() and out.exists()
    failed = runner.invoke(app, ["explore", str(TRIAL), "-o", str(tmp_path / "h.mcap"), "--set", "object.mass=8.0"])
    assert failed.exit_code == 1
    assert "table friction (repetition 1)" in failed.output and "too heavy" in failed.output
    assert "Traceback" not in failed.output


@pytest.mark.parametrize("mass", [None, 8.0], ids=["measured", "too-heavy"])
def test_analyze_recomputes_an_explorations_estimates_from_its_log(tmp_path: Path, mass: float | None) -> None:
    """The exploration program fed the log's recorded streams takes the same decisions and measures the
    same samples: its estimates equal the run's own, to the last bit (also for a run that failed)."""
    from pushcli.log.reader import read_log

    runner = CliRunner()
    out = tmp_path / "run.mcap"
    extra = [] if mass is None else ["--set", f"object.mass={mass}"]
    run = runner.invoke(app, ["explore", str(TRIAL), "-o", str(out), "--set", "repetitions=2", *extra])
    assert run.exit_code == (0 if mass is None else 1), run.output
    summary = read_log(out).summary()
    assert summary is not None
    analysed = runner.invoke(app, ["analyze", str(out), "--json"])
    assert analysed.exit_code == 0, analysed.output
    found = json.loads(analysed.stdout[analysed.stdout.index("{") :])
    assert found["run_command"] == "explore"
    assert found["metrics"] == summary["estimates"]
    assert set(found["metrics"]) == (set(BARS) if mass is None else set())  # the heavy box: nothing measured
