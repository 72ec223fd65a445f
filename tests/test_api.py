"""The Python API (docs/api.md): the worked example runs and prints what the page says, agrees with
the command line to the last bit, and each function keeps its documented contract."""

from __future__ import annotations

import contextlib
import io
import json
import shlex
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import pushcli
from pushcli.cli import app
from pushcli.errors import ConfigError, InputError
from pushcli.log.reader import LogReadError
from pushcli.streams import NS, FingerCommand

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "api.md"
PUSH = ROOT / "configs" / "trials" / "push-icetea.yaml"
runner = CliRunner()


def blocks(kind: str) -> list[str]:
    """The page's fenced code blocks of ``kind`` (python, or "" for plain ones), in order."""
    found, lines, inside = [], [], None
    for line in PAGE.read_text().splitlines(keepends=True):
        if line.startswith("```"):
            if inside is None:
                inside, lines = line[3:].strip(), []
            else:
                if inside == kind:
                    found.append("".join(lines))
                inside = None
        elif inside is not None:
            lines.append(line)
    return found


def digest(path: Path) -> dict[str, list[dict]]:
    """A log's messages by topic, the summary's clock and paths left out."""
    messages = dict(pushcli.read_log(path).messages)
    summary = dict(messages.pop("/summary")[-1])
    for key in ("wall_time_s", "log"):
        summary.pop(key)
    return {**messages, "/summary": [summary]}


def test_the_worked_example_prints_what_the_page_says_and_agrees_with_the_cli(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    assert runner.invoke(app, ["examples", "ex"]).exit_code == 0
    code, (printed, command) = blocks("python")[0], blocks("")[:2]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(PAGE), "exec"), {})
    assert out.getvalue() == printed
    assert (tmp_path / "milk.mcap").is_file()
    # The same push from the command line, as the page gives it.
    args = shlex.split(command.replace("\\\n", " "))  # a shell joins the continued lines
    assert args[0] == "pushcli" and "--json" in args
    result = runner.invoke(app, args[1:])
    assert result.exit_code == 0, result.stderr
    cli = json.loads(result.stdout)
    api = pushcli.read_log("milk.mcap").summary
    assert api is not None
    for summary in (cli, api):
        del summary["wall_time_s"], summary["log"]
    assert cli == api and cli["success"] is True
    assert digest(tmp_path / "milk-cli.mcap") == digest(tmp_path / "milk.mcap")  # message for message


def test_the_api_is_what_all_names(tmp_path: Path) -> None:
    assert {"load_trial", "run", "read_log", "fit", "import_mcube", "check_stack", "Result", "Run"} <= set(
        pushcli.__all__
    )
    for name in pushcli.__all__:
        assert getattr(pushcli, name) is not None
    assert dir(pushcli) == sorted(pushcli.__all__)
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        pushcli.nothing  # noqa: B018


def test_overrides_are_set_s_as_a_mapping_or_as_texts() -> None:
    mapping = pushcli.load_trial(PUSH, {"goal": [0.6, 0.1, 0.3], "controller.s1": 400, "sim.support_grid.0": 6})
    texts = pushcli.load_trial(PUSH, ["goal=[0.6, 0.1, 0.3]", "controller.s1=400", "sim.support_grid[0]=6"])
    assert mapping.goal == texts.goal == (0.6, 0.1, 0.3)
    assert mapping.controller.s1 == texts.controller.s1 == 400
    assert mapping.sim.support_grid == texts.sim.support_grid == (6, 8)
    with pytest.raises(ConfigError, match=r"overrides\['controller.s1'\].*controller.s1"):
        pushcli.load_trial(PUSH, {"controller.s1": "fast"})
    with pytest.raises(ConfigError, match=r"--set controller.s1=fast"):
        pushcli.load_trial(PUSH, ["controller.s1=fast"])
    with pytest.raises(TypeError, match="not one text"):
        pushcli.load_trial(PUSH, "goal=[0.6, 0.1, 0.3]")


def test_a_run_without_a_log_writes_nothing_and_is_the_run_with_one(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    trial = pushcli.load_trial(PUSH, {"time_limit": 6.0})
    quiet = pushcli.run(trial, seed=1)
    assert quiet.log is None and list(tmp_path.iterdir()) == []
    logged = pushcli.run(trial, seed=1, log=tmp_path / "a.mcap")
    assert logged.log == tmp_path / "a.mcap" and logged.log.is_file()
    a, b = quiet.summary, logged.summary
    for summary in (a, b):
        del summary["wall_time_s"], summary["log"]
    assert a == b
    assert quiet.metrics is not None and quiet.metrics.path_length_m == logged.metrics.path_length_m
    assert quiet.seed == 1 and quiet.trial is trial and quiet.estimates == {}


class StandStill:
    """A robot stack of one's own: it never moves the finger, and says it is done at once."""

    def __init__(self, setup: pushcli.RobotSetup) -> None:
        self.goal = None if setup is None else setup.goal

    done = True

    def on_fingertip(self, msg: object) -> None:
        pass

    def on_camera(self, msg: object) -> None:
        pass

    def on_joints(self, msg: object) -> None:
        pass

    def command(self, t: int) -> FingerCommand:
        return FingerCommand(t, 0.0, 0.0)

    def pop_events(self) -> list[tuple[int, str]]:
        return []

    def pop_outputs(self) -> list[object]:
        return []


def test_a_stack_of_ones_own_runs_in_the_trials_world_and_is_scored_by_its_task() -> None:
    trial = pushcli.load_trial(PUSH, {"time_limit": 2.0})
    result = pushcli.run(trial, stack=StandStill)  # a class: built with the trial's RobotSetup
    assert pushcli.check_stack(StandStill) > 0
    assert result.success is False and result.metrics is not None
    assert result.metrics.path_length_m == 0.0  # nothing pushed the object
    assert result.summary["stop_reason"] == "finished: the robot is done and the object rests"
    assert pushcli.run(trial, stack=StandStill(None)).summary["metrics"] == result.summary["metrics"]  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="has no on_fingertip, on_camera"):
        pushcli.run(trial, stack=object())
    with pytest.raises(InputError, match="built-in explorer"):
        pushcli.run(pushcli.load_trial(ROOT / "configs" / "trials" / "explore-icetea.yaml"), stack=StandStill)


def test_a_run_read_back_gives_its_config_summary_topics_and_tables(tmp_path: Path) -> None:
    result = pushcli.run(PUSH, log=tmp_path / "p.mcap", seed=0)
    run = pushcli.read_log(tmp_path / "p.mcap")
    assert run.command == "push" and run.seed == 0 and run.complete
    assert run.config.name == "push-icetea" and run.config.goal == result.trial.goal
    assert run.summary == result.summary
    assert run.topics["/summary"] == 1 and run.topics["/truth/object"] == len(run.stream("/truth/object"))
    truth = run.stream("/truth/object")
    assert truth.dtype.names == ("t", "x", "y", "theta") and truth["t"].dtype == np.int64
    assert truth["t"][-1] / NS == pytest.approx(result.summary["sim_time_s"], abs=0.01)
    joints = run.stream("/arm/joints")
    assert joints["q"].shape == (len(joints), 3)
    assert len(run.stream("/predict/covariance")) > 0
    with pytest.raises(KeyError, match="not a topic"):
        run.stream("/truth/nothing")
    with pytest.raises(LogReadError, match="not a table"):
        run.stream("/scene")
    with pytest.raises(LogReadError, match="no such file"):
        pushcli.read_log(tmp_path / "none.mcap")


def test_an_exploration_gives_its_estimates_and_writes_their_file_only_when_asked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    trial = pushcli.load_trial(ROOT / "configs" / "trials" / "explore-icetea.yaml", {"repetitions": 1})
    result = pushcli.run(trial)
    assert result.success is True and result.metrics is None and list(tmp_path.iterdir()) == []
    assert set(result.estimates) == {"mass", "table_static", "table_kinetic", "finger_static", "finger_kinetic"}
    assert result.estimates["mass"].value == pytest.approx(trial.object.mass, rel=0.1)
    asked = pushcli.run(trial, estimates=tmp_path / "e.yaml")
    assert (tmp_path / "e.yaml").is_file() and asked.summary["estimates_file"] == "e.yaml"
    assert asked.estimates == result.estimates  # the same run, with or without its file
    believed = pushcli.load_trial(PUSH, {"belief": str(tmp_path / "e.yaml")})
    assert believed.belief.kind != "nominal"
