"""Plug-ins from YAML (``program``, ``controller.law``, ``predictor.type``): what a stack is given,
the shipped examples run and keep the contract, a user's module is found beside its config, in
sweeps too, and a bad one is a config error at its key (docs/plugins.md)."""

from __future__ import annotations

import csv
import json
import textwrap
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import load_trial, parse_override
from pushcli.config.types import BeliefSpec
from pushcli.errors import ConfigError
from pushcli.log.reader import read_log
from pushcli.runner import stacks
from pushcli.runner.contract import check_law, check_predictor, check_stack
from pushcli.runner.predict import predict
from pushcli.runner.push import push
from pushcli.sweep.run import sweep

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TRIALS = CONFIGS / "trials"
PUSH, PREDICT = TRIALS / "push-icetea.yaml", TRIALS / "predict-icetea.yaml"
LAW, PREDICTOR = "proportional_law:ProportionalLaw", "constant_velocity:ConstantVelocity"
runner = CliRunner()

# A program of one's own built from the RobotSetup alone: the built-in pushing program, as a user
# would assemble it from pushcli's parts (so its run must be the built-in's, to the last bit).
MY_PUSHER = """\
from pushcli.robot.control.law import PaperLaw
from pushcli.robot.predict.fused import FusedPredictor
from pushcli.robot.programs.push import Pusher, Tolerance


class MyPusher(Pusher):
    def __init__(self, setup):
        predictor = FusedPredictor(setup.model, setup.finger_radius, setup.camera_noise, setup.contact)
        super().__init__(setup.model, predictor, setup.arm, setup.finger_radius, setup.force_limit, setup.period,
                         setup.goal, setup.gains, setup.reapproaches, Tolerance(*setup.tolerance), PaperLaw(setup))
"""


def trial_text(**keys: str) -> str:
    lines = [f"name: mine\ntask: push\nobject: {CONFIGS}/objects/icetea.yaml\nrobot: {CONFIGS}/robots/rosie.yaml"]
    lines += ["start: [0.55, 0.05, 0.0]\ngoal: [0.70, -0.12, 0.0]\ntime_limit: 8.0\npredictor: {type: fused}"]
    return "\n".join(lines + [f"{k}: {v}" for k, v in keys.items()]) + "\n"


def test_the_setup_holds_the_belief_and_the_robots_specification_not_the_truth() -> None:
    trial = load_trial(PUSH, [parse_override("belief={mass: 1.0, finger_static: 0.6}")])
    setup = stacks.setup_for(trial)
    assert setup.model.mass == 1.0 != trial.object.mass  # the belief's, not the simulated object's
    assert setup.model.finger.static == 0.6 != trial.object.finger.static
    assert setup.goal == trial.goal and setup.finger_path == ()
    assert setup.period == 1.0 / trial.robot.sensors.fingertip.rate
    camera = trial.robot.sensors.camera
    assert setup.camera_noise == (camera.position_noise, camera.angle_noise)
    assert setup.gains == stacks.gains_for(trial) and setup.predictor == "fused"


def test_the_belief_is_built_once_per_stack(monkeypatch: pytest.MonkeyPatch) -> None:
    built = []
    model = BeliefSpec.model
    monkeypatch.setattr(BeliefSpec, "model", lambda self, obj: built.append(1) or model(self, obj))
    stacks.stack_for(load_trial(PUSH))  # the pushing program and its predictor share it
    assert len(built) == 1


def test_a_program_made_from_the_setup_alone_pushes_as_the_builtin(tmp_path: Path) -> None:
    (tmp_path / "my_pusher.py").write_text(MY_PUSHER)
    mine = tmp_path / "mine.yaml"
    mine.write_text(trial_text(program="my_pusher:MyPusher"))
    theirs = load_trial(PUSH, [parse_override("time_limit=8.0")])
    ours = push(load_trial(mine), tmp_path / "mine.mcap", 0)
    builtin = push(theirs, tmp_path / "builtin.mcap", 0)
    assert ours.metrics == builtin.metrics
    for topic in ("/truth/object", "/control/command", "/predict/object"):
        a, b = read_log(tmp_path / "mine.mcap").messages[topic], read_log(tmp_path / "builtin.mcap").messages[topic]
        assert a == b and len(a) > 500
    assert (ours.stop_reason, ours.pushes) == (builtin.stop_reason, builtin.pushes)


def test_the_example_law_pushes_and_passes_the_checks(tmp_path: Path) -> None:
    trial = load_trial(TRIALS / "push-proportional.yaml")
    law = stacks.pusher_for(trial).law
    assert type(law).__name__ == "ProportionalLaw"
    assert check_law(type(law)) == 200
    short = replace(trial, time_limit=5.0)
    assert check_stack(lambda: stacks.pusher_for(short), short) > 1000
    summary = push(trial, tmp_path / "law.mcap", 0)
    # Measured at this commit: 1.8 mm, 3.0 deg from the goal (docs/plugins.md#a-controller-law).
    assert summary.success is True
    lateral = [m["v_lat"] for m in read_log(tmp_path / "law.mcap").messages["/control/command"]]
    assert any(v != 0.0 for v in lateral)  # the law steered


def test_the_example_predictor_predicts_and_passes_the_check(tmp_path: Path) -> None:
    trial = load_trial(TRIALS / "predict-constant-velocity.yaml")
    predictor = type(stacks.predictor_for(trial))
    assert predictor.__name__ == "ConstantVelocity"
    assert check_predictor(predictor) > 1000
    ours = predict(trial, tmp_path / "cv.mcap", 0)
    paper = predict(load_trial(PREDICT), tmp_path / "paper.mcap", 0)
    assert ours.predictor == PREDICTOR and paper.predictor == "paper"
    # The same world and camera; the model between camera poses is what makes the paper's better.
    assert ours.metrics.camera_position_rmse_m == paper.metrics.camera_position_rmse_m
    assert ours.metrics.position_rmse_m is not None and paper.metrics.position_rmse_m is not None
    assert ours.metrics.position_rmse_m > paper.metrics.position_rmse_m


def test_replay_runs_a_predictor_named_on_the_command_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    predict(load_trial(PREDICT, [parse_override("time_limit=6.0")]), tmp_path / "p.mcap", 0)
    monkeypatch.chdir(TRIALS)  # --predictor's module is found in the working folder
    result = runner.invoke(
        app, ["replay", str(tmp_path / "p.mcap"), "--predictor", PREDICTOR, "-o", str(tmp_path / "r.mcap"), "--json"]
    )
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["predictor"] == PREDICTOR


@pytest.mark.parametrize(
    ("keys", "message"),
    [
        (
            {"program": "no_such_module:Stack"},
            "mine.yaml:9:10: program: cannot import module 'no_such_module' "
            "(named by program:): No module named 'no_such_module'",
        ),
        ({"controller": "{law: 'json:Law'}"}, "mine.yaml:9:19: controller.law: module 'json' has no class 'Law'"),
        (
            {"predictor": "{type: kalman}"},
            "predictor.type: expected paper or fused or package.module:Class, got 'kalman'",
        ),
        ({"task": "explore", "program": "json:JSONDecoder"}, "program: an explore trial runs the built-in explorer"),
    ],
)
def test_a_bad_plugin_is_a_config_error_at_its_key(tmp_path: Path, keys: dict[str, str], message: str) -> None:
    text = trial_text(**{k: v for k, v in keys.items() if k != "task"})
    if "task" in keys:
        text = text.replace("task: push", f"task: {keys['task']}")
    if "predictor" in keys:
        text = text.replace("predictor: {type: fused}\n", "")
    path = tmp_path / "mine.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as caught:
        load_trial(path)
    assert message in str(caught.value)
    for command in (["validate", str(path)], ["push", str(path), "-o", str(tmp_path / "x.mcap")]):
        result = runner.invoke(app, command)
        assert result.exit_code == 2 and message in result.stderr and "Traceback" not in result.stderr


def test_a_sweep_runs_a_program_in_worker_processes(tmp_path: Path) -> None:
    (tmp_path / "my_pusher.py").write_text(MY_PUSHER)  # beside the base trial only
    (tmp_path / "base.yaml").write_text(trial_text(program="my_pusher:MyPusher").replace("8.0", "3.0"))
    path = tmp_path / "sweep.yaml"
    path.write_text(
        "base: base.yaml\ntrials: 2\nseed: 0\nvary:\n  start: {uniform: {low: [0.55, 0.04, 0.0], "
        "high: [0.55, 0.06, 0.0]}}\n"
    )
    summary = sweep(path, folder=tmp_path / "out", workers=2)
    assert summary.completed == 2 and summary.failed == 0


def test_a_sweep_compares_the_paper_law_with_a_users(tmp_path: Path) -> None:
    path = tmp_path / "laws.yaml"  # the module is found beside the base trial, not the sweep
    path.write_text(
        textwrap.dedent(f"""\
        base: {PUSH}
        trials: 1
        seed: 0
        vary:
          time_limit: {{grid: [6.0]}}
          controller.law: {{grid: [paper, "{LAW}"]}}
        """)
    )
    summary = sweep(path, folder=tmp_path / "out", workers=2)
    assert summary.completed == 2 and summary.failed == 0
    with open(tmp_path / "out" / "results.csv", encoding="utf-8", newline="") as file:
        rows = list(csv.DictReader(file))
    assert sorted(row["controller.law"] for row in rows) == sorted(["paper", LAW])
    finals = {row["controller.law"]: float(row["final_position_error_m"]) for row in rows}
    assert np.isfinite(list(finals.values())).all() and finals["paper"] != finals[LAW]


def test_the_shipped_law_sweep_plans_both_laws() -> None:
    from pushcli.config import load_sweep
    from pushcli.sweep.plan import plan_sweep

    plan = plan_sweep(load_sweep(CONFIGS / "sweeps" / "push-laws.yaml"))
    laws = {p.trial.controller.law for p in plan.trials}
    assert laws == {"paper", LAW} and len(plan.trials) == 40
    assert all(stacks.pusher_for(p.trial).law is not None for p in plan.trials[:2])


def test_the_docs_show_the_example_files_as_they_are() -> None:
    page = (CONFIGS.parent / "docs" / "plugins.md").read_text(encoding="utf-8")
    for name in ("proportional_law.py", "constant_velocity.py", "push-proportional.yaml"):
        fence = "python" if name.endswith(".py") else "yaml"
        assert f"```{fence}\n{(TRIALS / name).read_text(encoding='utf-8')}```" in page
