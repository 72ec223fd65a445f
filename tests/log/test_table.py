"""A log written in memory and read back: each published output on its topic, and each topic as a
table with the columns docs/log.md#tables lists (round trip, exact values)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pushcli import topics
from pushcli.errors import LogWriteError
from pushcli.log import scene
from pushcli.log.reader import LogReadError, read_log
from pushcli.log.writer import LogWriter
from pushcli.streams import ControlCommand, FingerCommand, PoseCovariance, PredictedPose

COVARIANCE = tuple(float(i) / 7 for i in range(9))


@pytest.fixture
def written(tmp_path: Path) -> Path:
    path = tmp_path / "t.mcap"
    with LogWriter(path, "test", 0, "", background=False) as log:
        for k in range(3):
            t = k * 8_333_333
            log.write_pose(topics.TRUTH_OBJECT, t, 0.5 + k / 3, -0.1, 0.25)
            log.write_fingertip(t, 0.4, 0.0, 0.1 * k, -0.2)
            log.write_joints(t, (0.1, 0.2, 0.3), (0.0, -1.0, 1 / 3))
            log.write_output(PredictedPose(t, 0.5, -0.1 * k, 0.3))
            log.write_output(PoseCovariance(t, COVARIANCE))
            log.write_output(ControlCommand(t, 0.01, 0.02, 0.03, 0.04, "back off" if k else "look"))
            log.write(topics.EVENTS, t, scene.event(t, f"event {k}" * (k + 1), scene.WARNING))
        log.write(topics.SUMMARY, t, {"command": "test", "trial": "t", "seed": 0})
    return path


def test_each_output_is_written_on_its_topic_with_its_fields(written: Path) -> None:
    data = read_log(written)
    assert data.messages[topics.PREDICTION][1] == {"t": 8_333_333, "x": 0.5, "y": -0.1, "theta": 0.3}
    assert data.messages[topics.COVARIANCE][0] == {"t": 0, "covariance": list(COVARIANCE)}
    command = {"t": 0, "vx": 0.01, "vy": 0.02, "v_for": 0.03, "v_lat": 0.04, "phase": "look"}
    assert data.messages[topics.COMMAND][0] == command


def test_a_message_that_is_not_an_output_is_refused(tmp_path: Path) -> None:
    log = LogWriter(tmp_path / "r.mcap", "test", 0, "", background=False)
    with log, pytest.raises(LogWriteError, match="FingerCommand, which is not a robot's output"):
        log.write_output(FingerCommand(0, 0.0, 0.0))  # type: ignore[arg-type]


def test_tables_name_their_columns_time_first_in_ns(written: Path) -> None:
    data = read_log(written)
    truth = data.table(topics.TRUTH_OBJECT)
    assert truth.dtype.names == ("t", "x", "y", "theta") and truth.dtype["t"] == np.int64
    assert truth["t"].tolist() == [0, 8_333_333, 16_666_666]
    assert truth["x"].tolist() == [m["x"] for m in data.messages[topics.TRUTH_OBJECT]]  # exact round trip
    assert data.table(topics.FINGERTIP).dtype.names == ("t", "x", "y", "fx", "fy")
    joints = data.table(topics.JOINTS)
    assert joints.dtype.names == ("t", "q", "qd") and joints["q"].shape == (3, 3)
    assert joints["qd"][2].tolist() == [0.0, -1.0, 1 / 3]
    covariance = data.table(topics.COVARIANCE)
    assert covariance["covariance"].shape == (3, 9) and tuple(covariance["covariance"][0]) == COVARIANCE
    commands = data.table(topics.COMMAND)
    assert commands.dtype.names == ("t", "vx", "vy", "v_for", "v_lat", "phase")
    assert commands["phase"].tolist() == ["look", "back off", "back off"]
    events = data.table(topics.EVENTS)
    assert events.dtype.names == ("t", "level", "message")
    assert events["t"].tolist() == truth["t"].tolist() and set(events["level"].tolist()) == {scene.WARNING}
    assert events["message"].tolist() == ["event 0", "event 1event 1", "event 2event 2event 2"]


def test_a_topic_without_messages_is_an_empty_table_of_its_columns(written: Path) -> None:
    camera = read_log(written).table(topics.CAMERA)
    assert camera.shape == (0,) and camera.dtype.names == ("t", "x", "y", "theta")


@pytest.mark.parametrize("topic", [topics.TF, topics.SCENE, topics.SUMMARY, "/elsewhere"])
def test_what_is_not_a_table_is_refused_with_the_topics_that_are(written: Path, topic: str) -> None:
    with pytest.raises(LogReadError, match=f"{topic} is not a table; these are: /truth/object"):
        read_log(written).table(topic)


def test_an_optional_field_left_out_is_nan_and_a_damaged_message_refused(tmp_path: Path) -> None:
    path = tmp_path / "o.mcap"
    with LogWriter(path, "test", 0, "", background=False) as log:
        log.write(topics.COMMAND, 0, {"t": 0, "vx": 0.1, "vy": 0.2})  # the schema requires t, vx, vy only
        log.write_json(topics.TRUTH_OBJECT, 0, json.dumps({"t": 0, "x": "far", "y": 0.0, "theta": 0.0}))
    data = read_log(path)
    command = data.table(topics.COMMAND)
    assert np.isnan(command["v_for"][0]) and command["phase"][0] == ""
    with pytest.raises(LogReadError, match="a /truth/object message without numbers"):
        data.table(topics.TRUTH_OBJECT)
