"""``check_stack``, ``check_predictor`` and ``check_law``: every built-in stack, predictor and law
keeps the contract, and stacks broken on purpose fail it, each with the rule it breaks."""

from __future__ import annotations

import math
import random
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from pushcli.config import load_trial
from pushcli.errors import PushcliError
from pushcli.robot.base import RobotSetup
from pushcli.robot.control.law import Command, PaperLaw
from pushcli.robot.predict.fused import FusedPredictor
from pushcli.robot.predict.paper import PaperPredictor
from pushcli.robot.programs.script import ScriptedPath
from pushcli.runner import stacks
from pushcli.runner.contract import StackContractError, check_law, check_predictor, check_stack, shipped_trial
from pushcli.streams import NS, FingerCommand, Fingertip, Output, PredictedPose

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TRIALS = CONFIGS / "trials"


def test_the_error_is_pushclis_and_an_assertion() -> None:
    assert issubclass(StackContractError, PushcliError) and issubclass(StackContractError, AssertionError)


def test_the_pushing_program_passes() -> None:
    trial = shipped_trial()  # trials/push-icetea.yaml, 5 s: look, approach, touch, start, push
    assert check_stack(lambda: stacks.pusher_for(trial), trial) > 1000


def test_the_explorer_passes() -> None:
    trial = shipped_trial("trials/explore-icetea.yaml")
    assert check_stack(lambda: stacks.explorer_for(trial), trial) > 1000


@pytest.mark.parametrize("kind", ["paper", "fused"])
def test_prediction_passes_with_each_predictor(kind: str) -> None:
    trial = load_trial(TRIALS / "predict-icetea.yaml", [])
    trial = replace(trial, predictor=replace(trial.predictor, type=kind))
    assert check_stack(lambda: stacks.predicting_for(trial), trial, seconds=8.0) > 1000  # 8 s: the push begins


@pytest.mark.parametrize("predictor", [PaperPredictor, FusedPredictor])
def test_each_predictor_passes_beside_the_scripted_path(predictor: type) -> None:
    def make(setup: RobotSetup) -> object:
        if predictor is FusedPredictor:
            return FusedPredictor(setup.model, setup.finger_radius, setup.camera_noise, setup.contact)
        return PaperPredictor(setup.model, setup.finger_radius, setup.contact)

    trial = shipped_trial("trials/predict-icetea.yaml")
    setup = stacks.setup_for(trial)
    assert check_predictor(lambda: make(setup), trial) > 0


def test_the_scripted_path_passes() -> None:
    trial = shipped_trial("trials/predict-icetea.yaml")
    assert check_stack(lambda: stacks.scripted_for(trial), trial) > 0


def test_the_paper_law_passes() -> None:
    assert check_law(PaperLaw) == 200


# --- broken on purpose ------------------------------------------------------------------------


class Scripted(ScriptedPath):
    """The predict trial's finger path, as a class taking a RobotSetup (what a user writes)."""

    def __init__(self, setup: RobotSetup) -> None:
        super().__init__(list(setup.finger_path), setup.arm, setup.period)
        self.tip_t = 0


class NotFinite(Scripted):
    def command(self, t: int) -> FingerCommand:
        return FingerCommand(t, math.nan, 0.0) if t > NS else super().command(t)


class WrongTime(Scripted):
    def command(self, t: int) -> FingerCommand:
        command = super().command(t)
        return replace(command, t=t - 1) if t > NS else command


class Undone(Scripted):
    """Says it is done for 0.1 s while its finger keeps moving (so the run goes on), then not."""

    def on_fingertip(self, msg: Fingertip) -> None:
        self.tip_t = msg.t

    def command(self, t: int) -> FingerCommand:
        return FingerCommand(t, 0.0, 0.01)

    @property
    def done(self) -> bool:
        return NS < self.tip_t < NS + NS // 10


class Random(Scripted):
    def command(self, t: int) -> FingerCommand:
        command = super().command(t)
        return replace(command, vx=command.vx + random.uniform(-1e-3, 1e-3))


class Unordered(Scripted):
    def on_fingertip(self, msg: Fingertip) -> None:
        self.tip_t = msg.t

    def pop_outputs(self) -> list[Output]:
        t = self.tip_t
        return [
            PredictedPose(t, 0.5, 0.0, 0.0),
            PredictedPose(t - NS // 120, 0.5, 0.0, 0.0),
        ]


class Ahead(Scripted):
    def on_fingertip(self, msg: Fingertip) -> None:
        self.tip_t = msg.t

    def pop_outputs(self) -> list[Output]:
        return [PredictedPose(self.tip_t + NS, 0.5, 0.0, 0.0)]


class NotFiniteOutput(Ahead):
    def pop_outputs(self) -> list[Output]:
        return [PredictedPose(self.tip_t, 0.5, math.inf, 0.0)]


class LateEvents(Scripted):
    def on_fingertip(self, msg: Fingertip) -> None:
        self.tip_t = msg.t

    def pop_events(self) -> list[tuple[int, str]]:
        return [(self.tip_t, "now"), (0, "long ago")] if self.tip_t > NS else []


@pytest.mark.parametrize(
    ("stack", "rule"),
    [
        (NotFinite, r"^commands are finite: at t = 1\.00\d+ s"),
        (WrongTime, r"^command\(t\) is stamped t: at t = 1\.00\d+ s .* returned t = \d+ ns"),
        (Undone, r"^done is monotone \(once True it stays True\)"),
        (Random, r"^the same inputs give the same answers: at t = 0\.0+ s .*call \d+ \(command\)"),
        (Unordered, r"^outputs are in time order"),
        (Ahead, r"^outputs are not from the future"),
        (NotFiniteOutput, r"^outputs are finite: .*inf"),
        (LateEvents, r"^events are in time order: at t = 0\.0+ s .*'long ago'"),
    ],
)
def test_a_broken_stack_fails_with_its_rule(stack: type, rule: str) -> None:
    trial = shipped_trial("trials/predict-icetea.yaml", seconds=2.0)
    with pytest.raises(StackContractError, match=rule):
        check_stack(stack, trial)
    assert check_stack(Scripted, trial) > 0  # the stack they all break, unbroken


class NaNLaw(PaperLaw):
    def command(self, *state: tuple[float, ...]) -> Command:
        command = super().command(*state)  # type: ignore[arg-type]
        return replace(command, velocity=np.array([math.nan, 0.0]))


class DriftingLaw(PaperLaw):
    def __init__(self, setup: RobotSetup) -> None:
        super().__init__(setup)
        self.drift = random.random()

    def command(self, *state: tuple[float, ...]) -> Command:
        command = super().command(*state)  # type: ignore[arg-type]
        return replace(command, v_lat=command.v_lat + self.drift)


@pytest.mark.parametrize(
    ("law", "rule"),
    [(NaNLaw, r"^the velocity is finite, shape \(2,\): at state 1 "), (DriftingLaw, r"^the same states give the same")],
)
def test_a_broken_law_fails_with_its_rule(law: type, rule: str) -> None:
    with pytest.raises(StackContractError, match=rule):
        check_law(law)
