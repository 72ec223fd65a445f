"""The run's record: the simulator loop and playback hand their streams to one Recorder, whose
in-memory record is the one read back from the log to the last bit; a run without a log is the run
with one."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from pushcli.analysis.recorded import Recorded
from pushcli.config import load_trial
from pushcli.log.reader import read_log
from pushcli.log.writer import LogWriter
from pushcli.robot.programs.predict import Predicting
from pushcli.runner.offline import recorded
from pushcli.runner.playback import Playback, arrivals
from pushcli.runner.push import push
from pushcli.runner.record import Recorder
from pushcli.runner.stacks import predictor_for, pusher_for
from pushcli.runner.trial import TrialLoop

TRIALS = Path(__file__).resolve().parents[2] / "configs" / "trials"
PUSH = TRIALS / "push-icetea.yaml"


def assert_same(online: Recorded, offline: Recorded) -> None:
    """Every stream of two records equal to the last bit."""
    for name in ("truth", "finger", "fingertip", "camera", "prediction", "force", "finger_path"):
        a, b = getattr(online, name), getattr(offline, name)
        assert a.shape == b.shape and a.tobytes() == b.tobytes(), name
    assert online.phases == offline.phases
    assert online.slips == offline.slips


@pytest.fixture(scope="module")
def pushed(tmp_path_factory: pytest.TempPathFactory) -> tuple[Recorded, Path]:
    """A push in the simulator (push-icetea.yaml), its record in memory and its log."""
    trial = load_trial(PUSH, [])
    path = tmp_path_factory.mktemp("push") / "push.mcap"
    with LogWriter(path, "push", 0, trial.resolved_yaml) as log:
        loop = TrialLoop(trial, pusher_for(trial), Recorder(log), 0)
        loop.run()
    return loop.record.recorded(), path


def test_the_simulator_s_record_is_the_log_s(pushed: tuple[Recorded, Path]) -> None:
    online, path = pushed
    assert_same(online, recorded(read_log(path)))
    # A push has every stream the record keeps: nothing above compared empty arrays only.
    assert all(len(getattr(online, name)) for name in ("truth", "finger", "fingertip", "camera", "prediction"))
    assert {phase for _, phase in online.phases} >= {"look", "approach", "push"}
    assert online.slips  # the finger slips on the box now and then (docs/log.md#events)


def test_playback_s_record_is_its_log_s(pushed: tuple[Recorded, Path], tmp_path: Path) -> None:
    """A replay of the push (its fingertip, camera and truth fed to a predictor): what it kept is what
    its own log holds."""
    _, source = pushed
    data = read_log(source)
    trial = load_trial(PUSH, [])
    streams = {
        kind: data.messages[topic]
        for kind, topic in (("tip", "/sensors/fingertip"), ("camera", "/sensors/camera"), ("truth", "/truth/object"))
    }
    out = tmp_path / "replay.mcap"
    with LogWriter(out, "replay", 0, trial.resolved_yaml) as log:
        playback = Playback(Predicting(None, predictor_for(trial)), arrivals(trial, streams), Recorder(log))
        playback.run()
    online = playback.record.recorded()
    assert_same(online, recorded(read_log(out)))
    assert len(online.prediction) and not len(online.finger) and online.finger_measured


def test_a_run_without_a_log_is_the_run_with_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """run_job with out=None: no file anywhere, the same summary but its log (None) and wall time."""
    monkeypatch.chdir(tmp_path)
    trial = load_trial(PUSH, [])
    logged = push(trial, tmp_path / "push.mcap", 3)
    unlogged = push(trial, None, 3)
    assert unlogged.log is None and logged.log is not None
    assert sorted(os.listdir(tmp_path)) == ["push.mcap"]
    texts = [summary.to_json() for summary in (logged, unlogged)]
    for text in texts:
        del text["log"], text["wall_time_s"]
    assert texts[0] == texts[1]
    assert logged.metrics.path_length_m is not None and logged.metrics.path_length_m > 0.0  # it moved: a run to compare


def test_an_event_kept_but_not_logged(tmp_path: Path) -> None:
    """Playback keeps its stack's events in memory only; the simulator's go to /events too."""
    path = tmp_path / "e.mcap"
    with LogWriter(path, "test", 0, "", background=False) as log:
        record = Recorder(log)
        record.event(1, "finger slips")
        record.event(2, "kept only", logged=False)
        record.event(3, "finger sticks")
    assert [m["message"] for m in read_log(path).messages["/events"]] == ["finger slips", "finger sticks"]
    assert record.events == [(1, "finger slips"), (2, "kept only"), (3, "finger sticks")]
    assert record.recorded().slips == ((1e-9, 3e-9),)
