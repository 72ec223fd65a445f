"""`pushcli simulate` end to end: sensors, determinism, the log's contract, errors."""

from __future__ import annotations

from pathlib import Path

import jsonschema
import numpy as np
import pytest
from logtools import messages, schemas
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import load_trial, parse_override
from pushcli.runner.simulate import simulate
from pushcli.summaries import SimulateSummary

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
PREDICT = CONFIGS / "trials" / "predict-icetea.yaml"
runner = CliRunner()

# A quiet run: the finger creeps 10 cm in free space for 12.5 s; noisy, lossy, fast camera.
IDLE = [
    "finger_path=[{to: [0.449, -0.199], speed: 0.008}]",
    "robot.sensors.camera={rate: 120, position_noise: 0.003, angle_noise: 0.02, latency: 0.05, dropout: 0.2}",
    "robot.sensors.fingertip={rate: 120, force_noise: 0.05, position_noise: 0.001}",
]


def run(tmp_path: Path, sets: list[str], seed: int = 0, name: str = "run.mcap") -> tuple[SimulateSummary, Path]:
    trial = load_trial(PREDICT, [parse_override(s) for s in sets])
    path = tmp_path / name
    return simulate(trial, path, seed), path


@pytest.fixture(scope="module")
def idle(tmp_path_factory: pytest.TempPathFactory) -> tuple[SimulateSummary, Path]:  # type: ignore[type-arg]
    return run(tmp_path_factory.mktemp("idle"), IDLE)


def test_rates_are_exact(idle: tuple[SimulateSummary, Path]) -> None:  # type: ignore[type-arg]
    summary, path = idle
    logged = messages(path)
    duration = summary.sim_time_s
    for topic in ("/truth/object", "/truth/finger", "/sensors/fingertip", "/arm/joints"):
        times = np.array([t for t, _, _ in logged[topic]])
        assert len(times) == round(duration * 120) + 1
        np.testing.assert_allclose(np.diff(times), 1e9 / 120, atol=1)
    for topic in ("/tf", "/scene"):
        assert len(logged[topic]) == round(duration * 30) + 1


def test_message_times_equal_log_times(idle: tuple[SimulateSummary, Path]) -> None:  # type: ignore[type-arg]
    _, path = idle
    for topic, items in messages(path).items():
        for log_time, publish_time, body in items:
            assert log_time == publish_time
            if "t" in body:
                assert body["t"] == log_time, topic
            if "timestamp" in body:
                assert body["timestamp"]["sec"] * 10**9 + body["timestamp"]["nsec"] == log_time, topic


def truth_at(logged: dict, topic: str = "/truth/object") -> dict[int, dict]:  # type: ignore[type-arg]
    return {t: body for t, _, body in logged[topic]}


def test_noise_is_what_the_config_says(idle: tuple[SimulateSummary, Path]) -> None:  # type: ignore[type-arg]
    _, path = idle
    logged = messages(path)
    finger = truth_at(logged, "/truth/finger")
    tips = [(b, finger[t]) for t, _, b in logged["/sensors/fingertip"]]
    assert len(tips) >= 1000
    dx = np.array([b["x"] - f["x"] for b, f in tips])
    fx = np.array([b["fx"] for b, _ in tips])  # no contact: the force is pure noise
    assert np.std(dx) == pytest.approx(0.001, rel=0.1)
    assert np.std(fx) == pytest.approx(0.05, rel=0.1)
    obj = truth_at(logged)
    seen = [(b, obj[b["t"]]) for _, _, b in logged["/sensors/camera"]]
    assert len(seen) >= 1000
    assert np.std([b["x"] - o["x"] for b, o in seen]) == pytest.approx(0.003, rel=0.1)
    assert np.std([b["y"] - o["y"] for b, o in seen]) == pytest.approx(0.003, rel=0.1)
    assert np.std([b["theta"] - o["theta"] for b, o in seen]) == pytest.approx(0.02, rel=0.1)


def test_dropout_fraction(idle: tuple[SimulateSummary, Path]) -> None:  # type: ignore[type-arg]
    summary, path = idle
    captured = round(summary.sim_time_s * 120) + 1
    delivered = len(messages(path)["/sensors/camera"])
    late = round(0.05 * 120)  # frames captured in the last latency (0.05 s) have not arrived at the end
    assert (captured - delivered - late) / captured == pytest.approx(0.2, abs=0.03)


def test_camera_latency_is_honoured(tmp_path: Path) -> None:
    """The robot receives a camera pose `latency` after its capture (at the next simulator step)."""
    from pushcli.log.writer import LogWriter
    from pushcli.robot.programs.script import ScriptedPath
    from pushcli.runner.record import Recorder
    from pushcli.runner.trial import TrialLoop
    from pushcli.streams import Pose2D

    trial = load_trial(PREDICT, [parse_override(s) for s in IDLE] + [parse_override("time_limit=1.0")])
    delays: list[float] = []

    class Watch(ScriptedPath):
        def on_camera(self, msg: Pose2D) -> None:
            delays.append((loop.now - msg.t) / 1e9)

    robot = Watch([(0.449, -0.199, 0.01)], trial.robot.arm.geometry, 1 / 120)
    with LogWriter(tmp_path / "l.mcap", "test", 0, "") as log:
        loop = TrialLoop(trial, robot, Recorder(log), 0)
        loop.run()
    assert len(delays) > 50
    assert min(delays) >= 0.05 and max(delays) < 0.05 + 1 / 600  # latency 0.05 s, steps of 1/600 s


def test_same_seed_same_log_other_seed_other_noise(tmp_path: Path) -> None:
    sets = ["time_limit=3.0"]
    _, a = run(tmp_path, sets, seed=1, name="a.mcap")
    _, b = run(tmp_path, sets, seed=1, name="b.mcap")
    _, c = run(tmp_path, sets, seed=2, name="c.mcap")
    la, lb, lc = messages(a), messages(b), messages(c)
    # Everything but the summary's wall-clock time and the log's own file name is identical.
    for summary in (la["/summary"][0][2], lb["/summary"][0][2]):
        summary.pop("wall_time_s")
        summary.pop("log")
    assert la == lb
    assert la["/truth/object"] == lc["/truth/object"]  # a scripted run: noise does not touch the truth
    assert la["/sensors/fingertip"] != lc["/sensors/fingertip"]
    assert la["/sensors/camera"] != lc["/sensors/camera"]


def test_changing_one_sensor_leaves_the_other_alone(tmp_path: Path) -> None:
    _, a = run(tmp_path, ["time_limit=2.0"], name="a.mcap")
    _, b = run(tmp_path, ["time_limit=2.0", "robot.sensors.fingertip.force_noise=0.5"], name="b.mcap")
    assert messages(a)["/sensors/camera"] == messages(b)["/sensors/camera"]


def test_foxglove_and_pushcli_messages_validate_against_their_schemas(idle: tuple[SimulateSummary, Path]) -> None:  # type: ignore[type-arg]
    _, path = idle
    found = schemas(path)
    logged = messages(path)
    for topic, (_, encoding, schema) in found.items():
        assert encoding == "jsonschema"
        for _, _, body in logged.get(topic, [])[:50]:
            jsonschema.validate(body, schema)
    assert found["/tf"][0] == "foxglove.FrameTransforms"
    assert found["/scene"][0] == "foxglove.SceneUpdate"
    assert found["/events"][0] == "foxglove.Log"


def test_scene_entities_keep_their_ids(idle: tuple[SimulateSummary, Path]) -> None:  # type: ignore[type-arg]
    _, path = idle
    ids = {tuple(e["id"] for e in body["entities"]) for _, _, body in messages(path)["/scene"]}
    assert ids == {("object", "finger", "force", "arm")}


def test_cli_simulate_and_info(tmp_path: Path) -> None:
    log = tmp_path / "cli.mcap"
    result = runner.invoke(app, ["simulate", str(PREDICT), "--set", "time_limit=2.0", "-o", str(log), "--json"])
    assert result.exit_code == 0, result.output
    assert log.exists() and not (tmp_path / "cli.mcap.part").exists()
    info = runner.invoke(app, ["info", str(log)])
    assert info.exit_code == 0
    assert "/sensors/fingertip" in info.output and "120.0 Hz" in info.output and "name: predict-icetea" in info.output


def test_cli_simulate_rejects_unreachable_points(tmp_path: Path) -> None:
    result = runner.invoke(app, ["simulate", str(PREDICT), "--set", "finger_path=[{to: [1.1, 0.5], speed: 0.02}]"])
    assert result.exit_code == 2
    assert "finger_path.0.to: (1.1, 0.5) m is out of the arm's reach" in result.output


def test_a_diverging_run_exits_1_and_finishes_its_log(tmp_path: Path) -> None:
    log = tmp_path / "off.mcap"
    # A hard poke sends the box off the table edge 0.25 m away.
    sets = ["table={min: [0.0, -0.6], max: [1.2, 0.3]}", "perturbations=[{time: 0.5, impulse: [0.0, 3.0]}]"]
    args = ["simulate", str(PREDICT), "-o", str(log)] + [a for s in sets for a in ("--set", s)]
    result = runner.invoke(app, args)
    assert result.exit_code == 1, result.output
    assert "the object left the table" in result.output
    assert log.exists()
    events = [body["message"] for _, _, body in messages(log)["/events"]]
    assert any("the object left the table" in e for e in events)


def test_info_refuses_what_is_not_a_log(tmp_path: Path) -> None:
    text = tmp_path / "notes.txt"
    text.write_text("hello")
    for path, words in (
        (text, "not an MCAP file"),
        (tmp_path / "none.mcap", "no such file"),
        (PREDICT, "not an MCAP file"),
    ):
        result = runner.invoke(app, ["info", str(path)])
        assert result.exit_code == 2 and words in result.output


@pytest.mark.parametrize(("sig", "code"), [("SIGINT", 130), ("SIGTERM", 143)])
def test_a_killed_run_finishes_its_log(tmp_path: Path, sig: str, code: int) -> None:
    import signal
    import subprocess
    import sys
    import time

    from pushcli.log.reader import read_info

    log = tmp_path / "long.mcap"
    cmd = [sys.executable, "-m", "pushcli", "simulate", str(PREDICT), "--set", "time_limit=600", "-o", str(log)]
    cmd += ["--set", "finger_path=[{to: [0.449, -0.199], speed: 0.0002}]"]  # 500 s of creeping
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    part = tmp_path / "long.mcap.part"
    deadline = time.monotonic() + 30
    while not part.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(1.0)  # let it run and write for a while
    proc.send_signal(getattr(signal, sig))
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == code, err
    assert "Traceback" not in err
    assert log.exists() and not part.exists()
    found = read_info(log)
    assert found.finished and found.counts["/truth/object"] > 100
    assert found.counts["/summary"] == 1  # the summary records how the run ended


def test_camera_bias_shifts_every_pose(tmp_path: Path) -> None:
    bias = "robot.sensors.camera={rate: 15, position_noise: 0.0, angle_noise: 0.0, bias: [0.01, -0.02, 0.05]}"
    _, path = run(tmp_path, ["time_limit=1.0", bias])
    logged = messages(path)
    obj = truth_at(logged)
    for _, _, seen in logged["/sensors/camera"]:
        truth = obj[seen["t"]]
        assert (seen["x"] - truth["x"], seen["y"] - truth["y"], seen["theta"] - truth["theta"]) == pytest.approx(
            (0.01, -0.02, 0.05), abs=1e-12
        )


def test_a_poke_after_the_path_still_happens(tmp_path: Path) -> None:
    summary, path = run(tmp_path, ["perturbations=[{time: 20.0, impulse: [0.0, 0.05]}]"])
    assert summary.sim_time_s > 20.0
    assert any("perturbation" in body["message"] for _, _, body in messages(path)["/events"])


def test_an_unreachable_centre_of_pressure_is_bad_input(tmp_path: Path) -> None:
    coffee = CONFIGS / "objects" / "coffee.yaml"
    args = ["simulate", str(PREDICT), "--set", f"object={coffee}", "--set", "object.com_offset=[0.03, 0.0]"]
    result = runner.invoke(app, [*args, "-o", str(tmp_path / "x.mcap")])
    assert result.exit_code == 2 and "beyond the support points" in result.output


def test_writing_in_process_gives_the_same_log(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The background writer process and the in-process writer (daemonic workers) agree exactly."""
    import pushcli.runner.job as task_module
    from pushcli.log.writer import LogWriter

    _, background = run(tmp_path, ["time_limit=2.0"], name="bg.mcap")

    def in_process(*args, **kwargs):  # type: ignore[no-untyped-def]
        return LogWriter(*args, **kwargs, background=False)

    monkeypatch.setattr(task_module, "LogWriter", in_process)
    _, direct = run(tmp_path, ["time_limit=2.0"], name="direct.mcap")
    a, b = messages(background), messages(direct)
    for logged in (a, b):
        logged["/summary"][0][2].pop("wall_time_s")
        logged["/summary"][0][2].pop("log")
    assert a == b


def test_a_command_the_arm_cannot_follow_raises_an_event(tmp_path: Path) -> None:
    _, path = run(tmp_path, ["finger_path=[{to: [0.6, -0.2], speed: 3.0}]"])  # far beyond the joint speeds
    events = [body["message"] for _, _, body in messages(path)["/events"]]
    assert any("cannot follow the commanded fingertip velocity" in e for e in events)
