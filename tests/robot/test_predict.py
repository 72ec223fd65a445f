"""The paper's predictor (Sec. VI) in the simulator: believes the camera, integrates the model between.

Numbers: a perfect camera at the fingertip rate leaves only one sample's model error; with the camera
gone after the first (perfect) pose, the drift over a scripted push is the model's error (the
ellipsoid against the simulator's grid of support points): small through the centre, larger off it.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.analysis.metrics import run_metrics
from pushcli.cli import app
from pushcli.config import load_trial, parse_override
from pushcli.config.types import TrialSpec
from pushcli.log.reader import read_log
from pushcli.log.writer import LogWriter
from pushcli.robot.predict.paper import PaperPredictor
from pushcli.robot.programs.predict import Predicting
from pushcli.robot.programs.script import ScriptedPath
from pushcli.runner.predict import predict
from pushcli.runner.record import Recorder
from pushcli.runner.trial import TrialLoop
from pushcli.streams import NS, Pose2D

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TRIAL = CONFIGS / "trials" / "predict-icetea.yaml"
PERFECT_CAMERA = ("robot.sensors.camera.position_noise=0.0", "robot.sensors.camera.angle_noise=0.0")
# Through the centre: behind the -x face of a box at (0.55, 0), then 8 cm along +x.
CENTRE = ("start=[0.55, 0.0, 0.0]", "finger_path=[{to: [0.48, 0.0], speed: 0.05}, {to: [0.58, 0.0], speed: 0.02}]")


def trial_with(*overrides: str) -> TrialSpec:
    return load_trial(TRIAL, [parse_override(o) for o in overrides])


class FirstPoseOnly(Predicting):
    """The predictor gets the camera's first pose and no other."""

    seen = False

    def on_camera(self, msg: Pose2D) -> None:
        if not self.seen:
            self.seen = True
            super().on_camera(msg)


def run(trial: TrialSpec, tmp_path: Path, stack: type[Predicting] = Predicting) -> tuple[Predicting, dict]:  # type: ignore[type-arg]
    path = ScriptedPath([(w.to[0], w.to[1], w.speed) for w in trial.finger_path], trial.robot.arm.geometry, 1 / 120)
    with LogWriter(tmp_path / "run.mcap", "predict", 0, trial.resolved_yaml) as log:
        robot = stack(path, PaperPredictor(trial.belief.model(trial.object), trial.robot.finger.radius))
        loop = TrialLoop(trial, robot, Recorder(log), 0)
        stats = loop.run()
    return robot, run_metrics("predict", stats.recorded()).as_dict()


def test_a_perfect_fast_camera_leaves_one_sample_of_model_error(tmp_path: Path) -> None:
    trial = trial_with(*PERFECT_CAMERA, "robot.sensors.camera.rate=120", "robot.sensors.camera.latency=0.0")
    _, m = run(trial, tmp_path)
    # The fingertip's own noise (0.2 mm) bounds what one sample of integration adds.
    assert m["position_rmse_m"] < 2e-4 and m["position_max_m"] < 1e-3
    assert m["angle_rmse_rad"] < math.radians(0.1)


def test_drift_without_the_camera_is_the_model_error(tmp_path: Path) -> None:
    _, centre = run(trial_with(*PERFECT_CAMERA, *CENTRE), tmp_path, FirstPoseOnly)
    _, off = run(trial_with(*PERFECT_CAMERA), tmp_path, FirstPoseOnly)
    # Through the centre the model and the simulator agree: an 8 cm push drifts under 2 mm, 1 deg.
    assert centre["final_position_error_m"] < 2e-3 and centre["final_angle_error_rad"] < math.radians(1.0)
    # 1 cm off the centre line the box turns 69 deg over 11 cm. The model's ellipsoid turns it about
    # a fifth slower than the simulator's support grid (whose motion matches an exact quasi-static
    # solution, tests/sim/test_oracle.py): measured 54 deg, 15 deg and 9 mm off at the end. The
    # bounds leave a third for noise; a predictor that stopped integrating would be 69 deg off.
    assert off["final_position_error_m"] < 1.5e-2 and off["final_angle_error_rad"] < math.radians(20.0)
    assert off["final_angle_error_rad"] > 5 * centre["final_angle_error_rad"]


def test_slip_is_detected_when_the_finger_leaves_the_cone(tmp_path: Path) -> None:
    # Push the -x face of the box at (0.55, 0) along (1, 1.5): 56 deg off the normal, outside the
    # ice tea finger cone (atan 0.693 = 35 deg): the finger slides along the face.
    trial = trial_with(
        "start=[0.55, 0.0, 0.0]",
        "finger_path=[{to: [0.48, -0.02], speed: 0.05}, {to: [0.52, 0.04], speed: 0.02}]",
    )
    robot, _ = run(trial, tmp_path)
    # The simulator's slip state over time, from its events.
    changes = [
        (m["timestamp"]["sec"] + m["timestamp"]["nsec"] / 1e9, m["message"] == "finger slips")
        for m in read_log(tmp_path / "run.mcap").messages["/events"]
        if m["message"] in ("finger slips", "finger sticks", "contact lost")
    ]
    assert any(slips for _, slips in changes)

    def truly_slipping(t: float) -> bool:
        state = False
        for when, slips in changes:
            if when > t:
                break
            state = slips
        return state

    pushing = [(truly_slipping(t), slips) for t, pushes, slips in robot.beliefs if pushes]
    truth, belief = np.array(pushing).T
    # Measured: the simulator slips 83 % of the push (it sticks for 0.3 s early on), the predictor
    # says so 74 % of the time and agrees with it 77 % of the time (velocity noise near the edge).
    assert len(pushing) > 100 and truth.mean() > 0.7
    assert (truth == belief).mean() > 0.7 and belief[truth].mean() > 0.75


def test_predict_command_summary_and_exit_codes(tmp_path: Path) -> None:
    runner = CliRunner()
    ok = runner.invoke(app, ["predict", str(TRIAL), "-o", str(tmp_path / "p.mcap"), "--json"])
    assert ok.exit_code == 0, ok.output
    summary = json.loads(ok.stdout[ok.stdout.index("{") :])
    assert summary["command"] == "predict" and summary["predictor"] == "paper"
    assert set(summary["metrics"]) == {
        "position_rmse_m", "angle_rmse_rad", "position_max_m", "angle_max_rad",
        "final_position_error_m", "final_angle_error_rad", "camera_position_rmse_m", "camera_angle_rmse_rad",
    }  # fmt: skip
    # The paper's predictor believes the noisy camera: about as good as the camera, no better.
    m = summary["metrics"]
    assert m["position_rmse_m"] == pytest.approx(m["camera_position_rmse_m"], rel=0.3)
    bad = runner.invoke(app, ["predict", str(TRIAL), "-o", str(tmp_path / "f.mcap"), "--set", "predictor.type=magic"])
    assert bad.exit_code == 2 and "predictor.type" in bad.output


def test_predict_needs_a_finger_path(tmp_path: Path) -> None:
    from pushcli.errors import InputError

    with pytest.raises(InputError, match="finger_path"):
        predict(load_trial(CONFIGS / "trials" / "explore-icetea.yaml"), tmp_path / "x.mcap", 0)


def test_analyze_recomputes_the_online_prediction_metrics_exactly(tmp_path: Path) -> None:
    from pushcli.runner.offline import analyze_log

    summary = predict(trial_with(), tmp_path / "p.mcap", 0)
    assert analyze_log(tmp_path / "p.mcap").metrics == summary.metrics
    assert "warnings" not in summary.to_json()  # the shipped path pushes the box: nothing to warn of
    # analyze prints it as predict does: mm and deg, the prediction beside the raw camera.
    result = CliRunner().invoke(app, ["analyze", str(tmp_path / "p.mcap")])
    assert result.exit_code == 0, result.output
    m = summary.to_json()["metrics"]
    assert f"prediction position RMSE {1000 * m['position_rmse_m']:.2f} mm" in result.output
    ratios = m["position_rmse_m"] / m["camera_position_rmse_m"], m["angle_rmse_rad"] / m["camera_angle_rmse_rad"]
    assert f"the prediction's are {ratios[0]:.2f}x and {ratios[1]:.2f}x these" in result.output
    assert "warning" not in result.output and "_m " not in result.output


def test_a_finger_path_that_misses_the_object_is_warned_of(tmp_path: Path) -> None:
    """From the home fingertip (0.449, -0.299) 10 cm towards +y: the box at (0.55, 0.05), 9 cm wide
    (configs/objects/icetea.yaml), stays 20 cm away; predict and analyze say the finger never touched it."""
    log = tmp_path / "miss.mcap"
    path = "finger_path=[{to: [0.45, -0.2], speed: 0.05}]"
    result = CliRunner().invoke(app, ["predict", str(TRIAL), "--set", path, "-o", str(log), "--json"])
    assert result.exit_code == 0, result.output
    (warning,) = json.loads(result.stdout)["warnings"]
    # closest gap: to the box's corner (0.505, 0.005) from (0.45, -0.2), less the 8 mm finger (rosie.yaml);
    # the finger ends within a millimetre of its waypoint (it follows the script through its impedance).
    gap = 1000 * (math.hypot(0.505 - 0.45, 0.005 + 0.2) - 0.008)
    found = re.fullmatch(
        r"the finger never touched the object \(it passed ([\d.]+) mm from it at the closest\): .*", warning
    )
    assert found is not None, warning
    assert float(found.group(1)) == pytest.approx(gap, abs=1.0)
    assert f"warning    {warning}" in result.output
    assert read_log(log).summary()["warnings"] == [warning]  # type: ignore[index]
    analysed = CliRunner().invoke(app, ["analyze", str(log)])
    assert analysed.exit_code == 0 and f"warning    {warning}" in analysed.output


# The fused filter ----------------------------------------------------------------------------------

COFFEE_OFF = (
    f"object={CONFIGS}/objects/coffee.yaml",
    "start=[0.58, -0.05, 0.3]",
    "finger_path=[{to: [0.50, -0.10], speed: 0.05}, {to: [0.64, -0.04], speed: 0.02}]",
)


@pytest.mark.parametrize("overrides", [(), COFFEE_OFF], ids=["icetea", "coffee-off"])
def test_fused_halves_the_camera_error(tmp_path: Path, overrides: tuple[str, ...]) -> None:
    """Prediction issue bar: position and angle RMSE each <= 0.5 x the raw camera's (default noise).

    Measured 0.28 / 0.44 (ice tea, 1 cm off centre, turns 69 deg) and 0.27 / 0.48 (coffee, turns 74 deg).
    """
    m = predict(trial_with(*overrides, "predictor.type=fused"), tmp_path / "f.mcap", 0).to_json()["metrics"]
    assert m["position_rmse_m"] <= 0.5 * m["camera_position_rmse_m"]
    assert m["angle_rmse_rad"] <= 0.5 * m["camera_angle_rmse_rad"]


def test_fused_with_a_1_hz_camera_stays_within_a_centimetre(tmp_path: Path) -> None:
    m = predict(trial_with(*COFFEE_OFF, "predictor.type=fused", "robot.sensors.camera.rate=1"), tmp_path / "f.mcap", 0)
    assert m.metrics.position_max_m is not None and m.metrics.position_max_m < 0.01


def _lag_along_motion(log: Path) -> float:
    """Mean prediction error (m) along the object's direction of motion, while it moves (> 5 mm/s)."""
    data = read_log(log)
    truth = data.column("/truth/object", "t", "x", "y")
    pred = data.column("/predict/object", "t", "x", "y")
    t = truth[:, 0] / NS
    v = np.gradient(truth[:, 1:3], t, axis=0)
    speed = np.hypot(v[:, 0], v[:, 1])
    moving = speed > 0.005
    at = np.searchsorted(pred[:, 0], truth[moving, 0])
    ok = at < len(pred)
    error = pred[at[ok], 1:3] - truth[moving][ok, 1:3]
    direction = v[moving][ok] / speed[moving][ok, None]
    return float(np.mean(np.sum(error * direction, axis=1)))


def test_a_late_camera_does_not_drag_the_fused_estimate_behind(tmp_path: Path) -> None:
    """100 ms camera latency: believing a pose on arrival lags v L behind; the filter applies it at
    its capture time and re-runs the model since, and is not biased along the motion."""
    late = ("robot.sensors.camera.latency=0.1",)
    predict(trial_with(*late, "predictor.type=paper"), tmp_path / "p.mcap", 0)
    predict(trial_with(*late, "predictor.type=fused"), tmp_path / "f.mcap", 0)
    paper, fused = _lag_along_motion(tmp_path / "p.mcap"), _lag_along_motion(tmp_path / "f.mcap")
    assert paper < -1e-3  # about 15 mm/s x 0.1 s behind
    assert abs(fused) < 0.3e-3


def test_fused_rejects_a_camera_jump_and_logs_its_covariance(tmp_path: Path) -> None:
    from pushcli.robot.predict.fused import RESET_AFTER, FusedPredictor
    from pushcli.streams import Fingertip

    trial = trial_with()
    f = FusedPredictor(trial.object.nominal_model(), 0.008, (0.002, 0.01))
    for k in range(12):  # a finger far from the object
        f.on_fingertip(Fingertip(k * NS // 120, 0.3, -0.3, 0.0, 0.0))
    f.on_camera(Pose2D(10 * NS // 120, 0.55, 0.05, 0.0))
    assert f.estimate == pytest.approx((0.55, 0.05, 0.0))
    f.on_camera(Pose2D(11 * NS // 120, 0.60, 0.05, 0.0))  # 5 cm away: an outlier
    assert f.rejected == 1 and f.estimate == pytest.approx((0.55, 0.05, 0.0))
    for _ in range(RESET_AFTER - 1):  # it keeps saying so: the object was moved; believe it
        f.on_camera(Pose2D(11 * NS // 120, 0.60, 0.05, 0.0))
    assert f.estimate == pytest.approx((0.60, 0.05, 0.0))
    predict(trial_with("predictor.type=fused"), tmp_path / "f.mcap", 0)
    covariances = read_log(tmp_path / "f.mcap").messages["/predict/covariance"]
    assert len(covariances) > 100
    last = np.array(covariances[-1]["covariance"]).reshape(3, 3)
    assert np.allclose(last, last.T) and np.all(np.linalg.eigvalsh(last) > 0)


@pytest.mark.parametrize("kind", ["paper", "fused"])
def test_replay_reproduces_the_online_prediction_exactly(tmp_path: Path, kind: str) -> None:
    from pushcli.runner.offline import analyze_log
    from pushcli.runner.replay import replay

    # A late camera makes the order of arrivals matter: it must be the run's.
    online = predict(trial_with(f"predictor.type={kind}", "robot.sensors.camera.latency=0.05"), tmp_path / "on.mcap", 0)
    again = replay(tmp_path / "on.mcap", tmp_path / "again.mcap")
    assert again.metrics == online.metrics
    assert analyze_log(tmp_path / "again.mcap").metrics == again.metrics
    on = read_log(tmp_path / "on.mcap").messages["/predict/object"]
    re = read_log(tmp_path / "again.mcap").messages["/predict/object"]
    assert on == re


def test_replay_with_a_slower_camera_and_another_predictor(tmp_path: Path) -> None:
    from pushcli.runner.replay import replay

    predict(trial_with(), tmp_path / "on.mcap", 0)
    slow = replay(tmp_path / "on.mcap", tmp_path / "slow.mcap", predictor="fused", camera_rate=1.0)
    # 15.7 s of a 15 Hz camera thinned to 1 Hz: one pose a second.
    assert slow.predictor == "fused" and 15 <= slow.camera_poses <= 17
    assert slow.metrics.position_max_m is not None and slow.metrics.position_max_m < 0.01
    runner = CliRunner()
    bad = runner.invoke(
        app, ["replay", str(tmp_path / "on.mcap"), "--camera-rate", "0", "-o", str(tmp_path / "x.mcap")]
    )
    assert bad.exit_code == 2 and "camera-rate" in bad.output
    missing = runner.invoke(app, ["replay", str(tmp_path / "nothing.mcap")])
    assert missing.exit_code == 2 and "Traceback" not in missing.output
