"""Offline commands on logs: analyze equals the run's summary, recover finishes cut logs, bad input."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.analysis.metrics import SimulateMetrics
from pushcli.cli import app
from pushcli.log.reader import read_info, read_log

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
PREDICT = CONFIGS / "trials" / "predict-icetea.yaml"
runner = CliRunner()


@pytest.fixture(scope="module")
def run_log(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:  # type: ignore[type-arg]
    log = tmp_path_factory.mktemp("run") / "run.mcap"
    result = runner.invoke(app, ["simulate", str(PREDICT), "--set", "time_limit=4.0", "-o", str(log), "--json"])
    assert result.exit_code == 0, result.output
    return log, json.loads(result.stdout[result.stdout.index("{") :])


def test_analyze_equals_the_summary_exactly(run_log: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    log, summary = run_log
    result = runner.invoke(app, ["analyze", str(log), "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout[result.stdout.index("{") :])["metrics"] == summary["metrics"]
    assert read_log(log).summary()["metrics"] == summary["metrics"]  # type: ignore[index]


def test_analyze_prints_the_motion_in_mm_and_deg(run_log: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    log, summary = run_log
    result = runner.invoke(app, ["analyze", str(log)])
    assert result.exit_code == 0, result.output
    m = summary["metrics"]
    travel, turn = 1000 * m["object_travel_m"], np.degrees(m["object_rotation_rad"])
    assert f"object     moved {travel:.1f} mm, turned {turn:.1f} deg" in result.output
    assert "object_travel_m" not in result.output  # no raw SI names and numbers


def test_reader_gives_sorted_arrays(run_log: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    data = read_log(run_log[0])
    assert data.complete
    camera = data.messages["/sensors/camera"]
    assert [m["t"] for m in camera] == sorted(m["t"] for m in camera)
    assert data.column("/truth/object", "x", "y", "theta").shape == (len(data.messages["/truth/object"]), 3)


def truncated(log: Path, fraction: float, folder: Path) -> Path:
    data = log.read_bytes()
    cut = folder / f"cut-{fraction}.mcap.part"
    cut.write_bytes(data[: int(len(data) * fraction)])
    return cut


def test_recover_finishes_a_truncated_log(run_log: tuple[Path, dict], tmp_path: Path) -> None:  # type: ignore[type-arg]
    cut = truncated(run_log[0], 0.6, tmp_path)
    info = runner.invoke(app, ["info", str(cut)])
    assert info.exit_code == 0 and "not finished: salvaged" in info.output
    result = runner.invoke(app, ["recover", str(cut)])
    assert result.exit_code == 0, result.output
    fixed = tmp_path / "cut-0.6.mcap"
    found = read_info(fixed)
    assert found.finished and found.counts["/truth/object"] > 100
    assert "messages" in result.output and "s of log time" in result.output


def long_run(log: Path) -> tuple[subprocess.Popen[bytes], Path]:
    """Start a slow 600 s simulate run writing ``log`` in its own process group; return it and its
    ``.part`` once the log has been written for 1.5 s."""
    cmd = [sys.executable, "-m", "pushcli", "simulate", str(PREDICT), "--set", "time_limit=600", "-o", str(log)]
    cmd += ["--set", "finger_path=[{to: [0.449, -0.199], speed: 0.0002}]"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    part = log.with_name(log.name + ".part")
    deadline = time.monotonic() + 30
    while not part.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(1.5)
    return proc, part


def test_a_killed_run_loses_at_most_a_second(tmp_path: Path) -> None:
    """SIGKILL both the run and its log writer: chunks flushed each simulated second survive."""
    log = tmp_path / "killed.mcap"
    proc, part = long_run(log)
    os.killpg(proc.pid, signal.SIGKILL)  # the whole group: the run and its writer process
    proc.wait(timeout=10)
    assert part.exists()
    found = read_info(part)
    assert not found.finished and found.counts.get("/truth/object", 0) > 0
    result = runner.invoke(app, ["recover", str(part)])
    assert result.exit_code == 0, result.output
    recovered = read_log(log)
    kept = recovered.column("/truth/object", "x")  # 120 Hz: seconds kept = count / 120
    assert len(kept) > 0
    # Flushes come every simulated second: what was lost is at most the last second before the kill.
    last = recovered.messages["/truth/object"][-1]["t"] / 1e9
    assert last >= 1.0


def test_the_writer_finishes_the_log_when_its_run_is_killed(tmp_path: Path) -> None:
    """SIGKILL the run alone: its log writer sees the pipe close, finishes the ``.part`` and exits
    (a forked writer that kept the run's end of the pipe open would wait for ever)."""
    log = tmp_path / "killed.mcap"
    proc, part = long_run(log)
    proc.kill()  # the run only; its writer is left to notice
    proc.wait(timeout=10)
    deadline = time.monotonic() + 10
    alive = True
    while alive and time.monotonic() < deadline:
        try:
            os.killpg(proc.pid, 0)  # anyone left in the run's process group?
            time.sleep(0.05)
        except ProcessLookupError:
            alive = False
    if alive:
        os.killpg(proc.pid, signal.SIGKILL)
    assert not alive, "the log writer outlived its run"
    found = read_info(part)
    assert found.finished and found.counts.get("/truth/object", 0) > 120  # more than a second of truth


def fuzz(run_log: tuple[Path, dict], tmp_path: Path, plot_every: int) -> None:  # type: ignore[type-arg]
    rng = np.random.default_rng(0)
    data = bytearray(run_log[0].read_bytes())
    for i in range(200):
        mutated = bytearray(data)
        if i % 2:
            mutated = mutated[: int(rng.integers(1, len(mutated)))]
        else:
            for offset in rng.integers(0, len(mutated), size=int(rng.integers(1, 20))):
                mutated[offset] ^= 0xFF
        path = tmp_path / f"fuzz{i}.mcap"
        path.write_bytes(bytes(mutated))
        commands = ("info", "analyze", "plot") if i % plot_every == 0 else ("info", "analyze")
        for command in commands:
            result = runner.invoke(app, [command, str(path)])
            assert result.exit_code in (0, 2), (command, i, result.output)
            assert "Traceback" not in result.output and "internal error" not in result.output, (
                command,
                i,
                result.output,
            )


def test_fuzzed_logs_never_crash(run_log: tuple[Path, dict], tmp_path: Path) -> None:  # type: ignore[type-arg]
    """200 truncated or byte-flipped copies through info and analyze, every 5th through plot too."""
    fuzz(run_log, tmp_path, plot_every=5)


@pytest.mark.slow
def test_fuzzed_logs_never_crash_plot_all(run_log: tuple[Path, dict], tmp_path: Path) -> None:  # type: ignore[type-arg]
    fuzz(run_log, tmp_path, plot_every=1)


def test_plot_writes_a_png(run_log: tuple[Path, dict], tmp_path: Path) -> None:  # type: ignore[type-arg]
    """A scripted run has no prediction topic: the figure is drawn without it."""
    png = tmp_path / "run.png"
    result = runner.invoke(app, ["plot", str(run_log[0]), "-o", str(png)])
    assert result.exit_code == 0, result.output
    assert "/predict/object" not in read_log(run_log[0]).messages
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000


def test_a_log_cut_before_its_summary_is_titled_from_recomputed_metrics(
    run_log: tuple[Path, dict], tmp_path: Path
) -> None:  # type: ignore[type-arg]
    from pushcli.runner.offline import analyze_log, figure_inputs

    cut = truncated(run_log[0], 0.6, tmp_path)
    assert read_log(cut).summary() is None
    scene, _, _ = figure_inputs(cut)
    m = analyze_log(cut).metrics
    assert isinstance(m, SimulateMetrics)
    travel, turn = 1000 * m.object_travel_m, np.degrees(m.object_rotation_rad)
    assert scene.outcome.startswith(f"object moved {travel:.1f} mm, turned {turn:.1f} deg")
    assert scene.outcome.endswith("(recomputed: the log has no summary)")


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (b"", "empty"),
        (b"name: icetea\n", "not an MCAP file"),
        (b"\x89MCAP0\r\n" + b"\x00" * 40, "not a pushcli log"),
    ],
)
@pytest.mark.parametrize("command", ["info", "analyze", "recover", "plot"])
def test_bad_files(tmp_path: Path, content: bytes, words: str, command: str) -> None:
    path = tmp_path / "bad.mcap"
    path.write_bytes(content)
    result = runner.invoke(app, [command, str(path)])
    assert result.exit_code == 2, result.output
    assert words in result.output and "Traceback" not in result.output


@pytest.mark.parametrize("command", ["info", "analyze", "recover", "plot"])
def test_missing_file_and_config_given_as_log(tmp_path: Path, command: str) -> None:
    for path, words in (
        (tmp_path / "none.mcap", "no such file"),
        (PREDICT, "not an MCAP file"),
        (tmp_path, "is a folder"),
    ):
        result = runner.invoke(app, [command, str(path)])
        assert result.exit_code == 2 and words in result.output, (command, path, result.output)


def test_plot_draws_a_prediction_when_there_is_one(run_log: tuple[Path, dict], tmp_path: Path) -> None:  # type: ignore[type-arg]
    """A log with /predict/object (here: the truth shifted by 1 cm) is drawn with it."""
    from pushcli.log.writer import LogWriter

    source = read_log(run_log[0])
    log = tmp_path / "predicted.mcap"
    with LogWriter(log, "simulate", 0, source.metadata["config"]) as out:
        for body in source.messages["/truth/object"]:
            out.write_pose("/truth/object", body["t"], body["x"], body["y"], body["theta"])
            out.write_pose("/predict/object", body["t"], body["x"] + 0.01, body["y"], body["theta"])
        for body in source.messages["/sensors/fingertip"]:
            out.write_fingertip(body["t"], body["x"], body["y"], body["fx"], body["fy"])
    assert "/predict/object" in read_log(log).messages
    without = tmp_path / "without.png"
    with_prediction = tmp_path / "with.png"
    assert runner.invoke(app, ["plot", str(run_log[0]), "-o", str(without)]).exit_code == 0
    result = runner.invoke(app, ["plot", str(log), "-o", str(with_prediction)])
    assert result.exit_code == 0, result.output
    assert with_prediction.read_bytes()[:4] == b"\x89PNG"


def test_a_log_from_a_newer_pushcli_is_refused_clearly(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import pushcli.log.writer as writer_module

    monkeypatch.setattr(writer_module, "LOG_FORMAT", 99)
    log = tmp_path / "future.mcap"
    with writer_module.LogWriter(log, "simulate", 0, "name: x\n", background=False) as out:
        out.write_pose("/truth/object", 0, 0.0, 0.0, 0.0)
    for command in ("info", "analyze"):
        result = runner.invoke(app, [command, str(log)])
        assert result.exit_code == 2 and "log format 99" in result.output and "upgrade pushcli" in result.output
