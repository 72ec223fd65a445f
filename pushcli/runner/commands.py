"""The commands that run a trial in the simulator, by name: the one way in for the command line, the
Python API (:func:`pushcli.run`) and a sweep's workers, so that the three give the same run for the
same trial and seed, to the last bit."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pushcli.config.types import TrialSpec
from pushcli.errors import InputError
from pushcli.log.writer import Keep
from pushcli.robot.base import RobotStack
from pushcli.summaries import ExploreSummary, PredictSummary, PushSummary, SimulateSummary

Command = Literal["simulate", "predict", "push", "explore"]
#: The commands that run a trial, and the tasks (``task:``) that name one.
COMMANDS: tuple[Command, ...] = ("simulate", "predict", "push", "explore")
#: What one of them returns.
TrialSummary = SimulateSummary | PredictSummary | PushSummary | ExploreSummary


def run_command(
    command: Command,
    trial: TrialSpec,
    out: Path | None,
    seed: int,
    *,
    keep: Keep = "full",
    stack: RobotStack | None = None,
    estimates_out: Path | None = None,
    spread: int | None = None,
) -> TrialSummary:
    """Run ``command`` on ``trial``: its log at ``out`` (None: no file), the sensors' noise from
    ``seed``; ``stack`` in place of the trial's robot stack (predict, push); ``estimates_out`` the
    estimates file of an exploration (default beside the log); ``spread`` the final poses a
    prediction draws (predict, :func:`pushcli.runner.predict.predict`).

    Raises
    ------
    InputError
        For a stack given to a command that runs none of its own (simulate's scripted path,
        exploration's explorer), an estimates file given to another command or a spread to
        another than predict; and what the command itself raises.
    """
    # The commands' modules are imported when run: a worker, the CLI and ``import pushcli`` load
    # only what they use.
    if stack is not None and command in ("simulate", "explore"):
        what = "runs the trial's finger_path" if command == "simulate" else "runs the built-in explorer"
        raise InputError(f"{command} {what}: a robot stack of one's own runs a predict or push trial")
    if estimates_out is not None and command != "explore":
        raise InputError(f"an estimates file is an exploration's, not {command}'s")
    if spread is not None and command != "predict":
        raise InputError(f"a spread of final poses is drawn by predict, not {command}")
    if command == "simulate":
        from pushcli.runner.simulate import simulate

        return simulate(trial, out, seed)
    if command == "predict":
        from pushcli.runner.predict import predict

        return predict(trial, out, seed, keep, stack, spread)
    if command == "push":
        from pushcli.runner.push import push

        return push(trial, out, seed, keep, stack)
    if command == "explore":
        from pushcli.runner.explore import explore

        return explore(trial, out, seed, estimates_out, keep)
    raise InputError(f"no command {command!r}: one of {', '.join(COMMANDS)}")
