"""``pushcli model --spread`` (a straight push) and ``pushcli predict --spread`` (a simulated run)
draw final poses from a fit's variation, as ``replay --open-loop --spread`` does (docs/spread.md).

The beliefs are written here: the ice tea box with one finger friction and a variation about it
(a fit's file, as ``pushcli fit -o`` writes it), one whose variation is nil, one without.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import load_object
from pushcli.config.estimates import estimates_text
from pushcli.model.params import Estimate, Variation
from pushcli.runner.spread import TIP_RATE, straight_push

pytest.importorskip("scipy")

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
ICETEA = CONFIGS / "objects" / "icetea.yaml"
COFFEE = CONFIGS / "objects" / "coffee.yaml"
TRIAL = CONFIGS / "trials" / "predict-icetea.yaml"
MU = 0.3
VARIATION = Variation(MU, 0.8, 0.002, 0.03, 0.05, 20)
PUSH = ["--contact", "-0.045", "0.01", "--push", "0.02", "0"]
QUANTILES = ("q05", "q25", "q50", "q75", "q95")
runner = CliRunner()


def _belief(folder: Path, name: str, variation: Variation | None, mu: float = MU, obj: Path = ICETEA) -> Path:
    values = {"finger_static": Estimate(mu, 0.05, 20), "finger_kinetic": Estimate(mu, 0.05, 20)}
    path = folder / f"{name}.yaml"
    path.write_text(estimates_text(load_object(obj), values, {"command": "fit"}, by="fit", variation=variation))
    return path


@pytest.fixture(scope="module")
def beliefs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("beliefs")
    return {
        "fit": _belief(folder, "fit", VARIATION),
        "zero": _belief(folder, "zero", Variation(MU, 0.0, 0.0, 0.0, 0.05, 20)),
        "none": _belief(folder, "none", None),
        "slippery": _belief(folder, "slippery", None, mu=0.05),
        "coffee": _belief(folder, "coffee", VARIATION, obj=COFFEE),
    }


def _model(*args: str | Path) -> dict[str, Any]:
    result = runner.invoke(app, ["model", str(ICETEA), *map(str, args), "--json"])
    assert result.exit_code == 0, result.output
    return dict(json.loads(result.stdout))


def _ordered(spread: dict[str, Any]) -> None:
    for c in ("x", "y", "theta"):
        q = [spread[c][k] for k in QUANTILES]
        assert q == sorted(q), (c, q)


def test_a_straight_push_stream_runs_at_constant_velocity_from_the_contact() -> None:
    radius = 0.005
    tips = straight_push((0.1, 0.2, math.pi / 2), (-0.045, 0.01), (-1.0, 0.0), (0.02, 0.0), 0.05, radius)
    assert tips.shape == (626, 5)  # 2.5 s at 250 Hz, both ends
    assert tips[-1, 0] == pytest.approx(2.5) and np.diff(tips[:, 0]) == pytest.approx(1 / TIP_RATE)
    # The finger centre sits its radius outside the face; the object turned by 90 deg.
    assert tips[0, 1:3] == pytest.approx([0.1 - 0.01, 0.2 - 0.045 - radius])
    step = np.diff(tips[:, 1:3], axis=0)
    assert step == pytest.approx(np.tile([0.0, 0.02 / TIP_RATE], (625, 1)))
    assert np.hypot(*(tips[-1, 1:3] - tips[0, 1:3])) == pytest.approx(0.05)
    assert not tips[:, 3:].any()


def test_model_spread_gives_ordered_quantiles_about_the_point_and_repeats_with_its_seed(
    beliefs: dict[str, Path],
) -> None:
    first = _model(*PUSH, "--belief", beliefs["fit"], "--spread", "200")
    spread, final = first["predicted_final"], first["final"]
    assert spread["draws"] == 200 and len(spread["samples"]) == 200
    assert spread["recorded"] is None and spread["covered"] is None  # no truth for a model's push
    _ordered(spread)
    # The point prediction is the belief's own friction, the variation's median: inside the 90 %.
    assert spread["point"] == final["point"]
    for c in ("x", "y", "theta"):
        assert spread[c]["q05"] < spread["point"][c] < spread[c]["q95"]
    # The travel defaults to the fitted pushes' mean; the box moves forward by most of it.
    assert final["travel_m"] == VARIATION.travel and final["tip_rate_hz"] == TIP_RATE
    assert final["duration_s"] == pytest.approx(0.05 / 0.02)
    assert 0.03 < spread["x"]["q50"] < 0.05
    again = _model(*PUSH, "--belief", beliefs["fit"], "--spread", "200", "--seed", "0")
    other = _model(*PUSH, "--belief", beliefs["fit"], "--spread", "200", "--seed", "1")
    assert again["predicted_final"] == spread  # the default seed is 0
    assert other["predicted_final"]["samples"] != spread["samples"]
    assert other["predicted_final"]["point"] == spread["point"]
    shown = runner.invoke(app, ["model", str(ICETEA), *PUSH, "--belief", str(beliefs["fit"]), "--spread", "50"])
    assert shown.exit_code == 0 and "50 draws: median [50 %] [90 %]" in shown.stdout
    assert "pushed     50.0 mm in 2.50 s (250 Hz fingertip samples): final pose" in shown.stdout


def test_model_spread_of_a_nil_variation_is_the_point(beliefs: dict[str, Path]) -> None:
    found = _model(*PUSH, "--belief", beliefs["zero"], "--spread", "20", "--travel", "0.03")
    spread = found["predicted_final"]
    assert found["final"]["travel_m"] == 0.03
    assert all(s == [spread["point"][c] for c in ("x", "y", "theta")] for s in spread["samples"])
    for c in ("x", "y", "theta"):
        assert {spread[c][k] for k in QUANTILES} == {spread["point"][c]}


def test_model_belief_sets_the_point_parameters(beliefs: dict[str, Path]) -> None:
    slanted = ["--contact", "-0.045", "0.0", "--push", "0.02", "0.02"]
    nominal = _model(*slanted, "--travel", "0.04")
    slippery = _model(*slanted, "--travel", "0.04", "--belief", beliefs["slippery"])
    assert "belief" not in nominal and slippery["belief"] == str(beliefs["slippery"])
    assert nominal["contact_state"] == "stick" and slippery["contact_state"].startswith("slide")
    assert slippery["f_max_n"] == nominal["f_max_n"]  # the file holds no table friction: the config's
    # Sticking, the box turns with the finger's slant; slipping at mu 0.05 it mostly goes straight.
    assert abs(slippery["final"]["point"]["y"]) < abs(nominal["final"]["point"]["y"])
    assert "predicted_final" not in nominal


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--spread", "0", "--belief", "fit"], "at least 1 draw"),
        (["--spread", "5"], "give --belief"),
        (["--spread", "5", "--belief", "none"], "no variation"),
        (["--spread", "5", "--belief", "coffee"], "the estimates are for 'coffee'"),
        (["--travel", "0"], "--travel must be > 0 m"),
        (["--travel", "-0.01"], "--travel must be > 0 m"),
        (["--travel", "nan"], "--travel: expected finite numbers"),
        (["--seed", "3"], "give --spread N"),
        (["--push", "-0.02", "0", "--travel", "0.05"], "does not move into the face"),
        (["--push", "0", "0", "--travel", "0.05"], "does not move into the face"),
        (["--spread", "5", "--belief", "zero-travel"], "no travel to push over"),
    ],
)
def test_model_refuses_a_spread_it_cannot_draw(
    beliefs: dict[str, Path], tmp_path: Path, args: list[str], words: str
) -> None:
    files = {**beliefs, "zero-travel": _belief(tmp_path, "zt", Variation(MU, 0.5, 0.001, 0.01, 0.0, 20))}
    given = [str(files[a]) if a in files else a for a in args]
    result = runner.invoke(app, ["model", str(ICETEA), *PUSH, *given])
    assert result.exit_code == 2, result.output
    assert words in result.stderr and "Traceback" not in result.output
    assert len(result.stderr.strip().splitlines()) == 1


def _predict(*args: str | Path) -> tuple[int, str, str]:
    result = runner.invoke(app, ["predict", str(TRIAL), *map(str, args)])
    return result.exit_code, result.stdout, result.stderr


def test_predict_spread_draws_as_replay_of_its_log_does_and_scores_the_truth(
    beliefs: dict[str, Path], tmp_path: Path
) -> None:
    log = tmp_path / "p.mcap"
    code, out, err = _predict("--set", f"belief={beliefs['fit']}", "--spread", "40", "-o", log, "--json")
    assert code == 0, err
    summary = json.loads(out)
    spread = summary["predicted_final"]
    assert spread["draws"] == 40 and set(spread["covered"]) == {"x", "y", "theta"}
    _ordered(spread)
    assert "40 draws: median [50 %] [90 %]" in err and "recorded   final pose" in err
    # The truth's final pose is the recorded one.
    from pushcli.log.reader import read_log

    last = read_log(log).messages["/truth/object"][-1]
    assert spread["recorded"]["x"] == last["x"] and spread["recorded"]["y"] == last["y"]
    # The run is the run without --spread, to the last bit; only the summary gains the draws.
    code, plain, err = _predict("--set", f"belief={beliefs['fit']}", "-o", tmp_path / "plain.mcap", "--json")
    assert code == 0, err
    without = json.loads(plain)
    assert "predicted_final" not in without and without["metrics"] == summary["metrics"]
    # replay --open-loop --spread of the log (its own belief, its seed) draws the same poses.
    result = runner.invoke(
        app, ["replay", str(log), "--open-loop", "--spread", "40", "-o", str(tmp_path / "r.mcap"), "--json"]
    )
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["predicted_final"] == spread
    # The figure of the run draws the fan; analyze reprints the draws.
    from pushcli.runner.offline import figure_inputs

    scene, _, _ = figure_inputs(log)
    assert scene.fan is not None and scene.fan.shape == (40, 3)
    shown = runner.invoke(app, ["analyze", str(log)])
    assert shown.exit_code == 0 and "40 draws: median [50 %] [90 %]" in shown.stderr
    other = json.loads(
        _predict(
            "--set", f"belief={beliefs['fit']}", "--spread", "40", "--seed", "5", "-o", tmp_path / "s.mcap", "--json"
        )[1]
    )
    assert other["predicted_final"]["samples"] != spread["samples"]


def test_predict_spread_of_a_nil_variation_is_the_point(beliefs: dict[str, Path], tmp_path: Path) -> None:
    code, out, err = _predict(
        "--set", f"belief={beliefs['zero']}", "--spread", "5", "-o", tmp_path / "z.mcap", "--json"
    )
    assert code == 0, err
    spread = json.loads(out)["predicted_final"]
    point = [spread["point"][c] for c in ("x", "y", "theta")]
    assert all(s == point for s in spread["samples"])


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--spread", "5"], "no variation to draw from; give the trial a belief: file"),  # nominal
        (["--spread", "5", "--set", "belief=none"], "no variation"),
        (["--spread", "0", "--set", "belief=fit"], "at least 1 draw"),
    ],
)
def test_predict_refuses_a_spread_before_it_runs(
    beliefs: dict[str, Path], tmp_path: Path, args: list[str], words: str
) -> None:
    given = [a.replace("=none", f"={beliefs['none']}").replace("=fit", f"={beliefs['fit']}") for a in args]
    log = tmp_path / "refused.mcap"
    code, _, err = _predict(*given, "-o", log)
    assert code == 2, err
    assert words in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not log.exists() and not log.with_name(log.name + ".part").exists()  # nothing ran
