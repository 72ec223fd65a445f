"""The commands that run trials in the simulator: ``simulate``, ``predict``, ``push``, ``sweep``, ``explore``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pushcli.cli.common import (
    PANEL_RUN,
    JsonOption,
    OutOption,
    SeedOption,
    SetOption,
    app,
    emit_json,
    errors,
    fail,
    overrides,
    run_trial_file,
)
from pushcli.cli.render import show_explore, show_predict, show_push, show_simulate, show_sweep


@app.command(rich_help_panel=PANEL_RUN)
def simulate(
    trial_file: Annotated[Path, typer.Argument(metavar="TRIAL.yaml", help="Trial config with a finger_path.")],
    seed: SeedOption = None,
    set_: SetOption = None,
    out: OutOption = None,
    json_out: JsonOption = False,
) -> None:
    """Run a trial's scripted [b]finger_path[/b] in the simulator (no robot-side stack) and record it."""
    with errors(run=True):
        from pushcli.summaries import SimulateSummary

        _, summary = run_trial_file("simulate", trial_file, set_, out, seed)
        assert isinstance(summary, SimulateSummary)
        show_simulate(summary)
        emit_json(summary.to_json(), json_out)


@app.command(rich_help_panel=PANEL_RUN)
def predict(
    trial_file: Annotated[Path, typer.Argument(metavar="TRIAL.yaml", help="Trial config with a finger_path.")],
    spread: Annotated[
        int | None,
        typer.Option(
            "--spread",
            metavar="N",
            help="Then draw N final poses of the run's push from the belief's variation (a fit's file as the "
            "trial's belief), open loop from its first camera pose, scored against the truth (docs/spread.md).",
        ),
    ] = None,
    seed: SeedOption = None,
    set_: SetOption = None,
    out: OutOption = None,
    json_out: JsonOption = False,
) -> None:
    """Run a trial's scripted [b]finger_path[/b] with the predictor online; score it against the truth.

    The predictor (the trial's [b]predictor.type[/b]; [b]paper[/b]: Sec. VI, believe each camera pose
    on arrival and integrate the fingertip's motion through the model in between) writes
    /predict/object; its errors are printed beside the raw camera's. [b]--spread N[/b] then draws N
    final poses of the push from the belief's variation: their median and 50 % / 90 % intervals, and
    whether they hold the true final pose (the draws from the run's seed).
    """
    with errors(run=True):
        from pushcli.summaries import PredictSummary

        _, summary = run_trial_file("predict", trial_file, set_, out, seed, spread=spread)
        assert isinstance(summary, PredictSummary)
        show_predict(summary)
        emit_json(summary.to_json(), json_out)


@app.command(rich_help_panel=PANEL_RUN)
def push(
    trial_file: Annotated[Path, typer.Argument(metavar="TRIAL.yaml", help="Trial config with a goal (task: push).")],
    seed: SeedOption = None,
    set_: SetOption = None,
    out: OutOption = None,
    json_out: JsonOption = False,
) -> None:
    """Push the object to the trial's [b]goal[/b] with one fingertip (Sec. VII); score where it ends.

    The robot chooses a pushing point (Fig. 7), goes around the object, touches it, checks with eq. 8
    that it pushes the object it believes, and pushes with the feedback law of eq. 23 on the fused
    predictor's state; when a push ends off the goal (contact lost, a poke, the goal behind the
    pushing face) it backs off and approaches again. [b]success[/b]: the object ends within 1 cm and
    5 deg of the goal. Exit 0 also for a miss; exit 2 for a goal off the table or out of reach.
    """
    with errors(run=True):
        from pushcli.summaries import PushSummary

        _, summary = run_trial_file("push", trial_file, set_, out, seed)
        assert isinstance(summary, PushSummary)
        show_push(summary)
        emit_json(summary.to_json(), json_out)


@app.command(rich_help_panel=PANEL_RUN)
def sweep(
    sweep_file: Annotated[Path, typer.Argument(metavar="SWEEP.yaml", help="Sweep config (base, trials, seed, vary).")],
    workers: Annotated[
        int | None, typer.Option("--workers", min=1, help="Trials at once in local processes (default: one per core).")
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            metavar="tcp://HOST:PORT",
            help="Run the trials on a Dask cluster instead (the extra pushcli\\[cluster]).",
        ),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", metavar="DIR", help="The sweep's folder (default logs/<sweep>-<timestamp>/)."),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue the sweep in DIR: run only the trials it has not recorded.")
    ] = False,
    seed: Annotated[
        int | None,
        typer.Option("--seed", min=0, help="Seed of the draws and the trials' seeds (default: the sweep's)."),
    ] = None,
    set_: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Run a sweep's trials in parallel: one row per trial in [b]DIR/results.csv[/b], each trial's log in DIR/logs/.

    Grid keys combine as a product; [b]trials[/b] samples run at every grid point, their choice,
    uniform and relative values drawn from the sweep's seed (the same sweep always gives the same
    trials). A failed trial is a row with its error; Ctrl-C or a kill leaves the table consistent,
    and [b]--resume[/b] runs the rest. [b]--set[/b] applies to the sweep file (--set trials=12).
    """
    with errors(run=True):
        from pushcli.cli.progress import ProgressBar
        from pushcli.errors import InputError
        from pushcli.sweep.run import sweep as run_sweep

        if workers is not None and scheduler is not None:
            raise InputError("--workers and --scheduler: give one (the cluster decides how many trials run at once)")
        progress = ProgressBar()
        try:
            summary = run_sweep(sweep_file, overrides(set_), out, seed, workers, scheduler, resume, progress)
        finally:
            progress.stop()
        show_sweep(summary)
        emit_json(summary.to_json(), json_out)


@app.command(rich_help_panel=PANEL_RUN)
def explore(
    trial_file: Annotated[
        Path, typer.Argument(metavar="TRIAL.yaml", help="Trial config (task: explore; or another task's: its object).")
    ],
    estimates_out: Annotated[
        Path | None,
        typer.Option(
            "--estimates-out",
            metavar="FILE",
            help="Estimates YAML for a trial's belief: (default: next to the log, <log>.estimates.yaml).",
        ),
    ] = None,
    seed: SeedOption = None,
    set_: SetOption = None,
    out: OutOption = None,
    json_out: JsonOption = False,
) -> None:
    """Let the robot measure the object's weight, table and finger friction by acting on it (Sec. V).

    Each repetition touches a face, pushes through the centre (break-away and sliding force),
    speeds the push up and down (mass), and slides the finger along the pressed face (finger
    friction). A measurement that fails for want of signal is repeated (up to three attempts);
    exit 1, with the action and the reason, when an action cannot give its value. A trial of
    another task explores its object and robot from its start pose (the summary warns that the
    task's own settings go unused). Estimates print as value +- standard error, with the
    repetitions' spread.
    """
    with errors(run=True):
        from pushcli.errors import InputError
        from pushcli.summaries import ExploreSummary

        if estimates_out is not None and estimates_out.is_dir():
            raise InputError(f"--estimates-out {estimates_out}: is a folder; give a file name")
        trial, summary = run_trial_file("explore", trial_file, set_, out, seed, estimates_out)
        assert isinstance(summary, ExploreSummary)
        show_explore(summary, trial.object.name)
        emit_json(summary.to_json(), json_out)
        failure = summary.failure
        if failure is not None:
            where = f" (repetition {failure.repetition})" if failure.repetition else ""
            fail(f"exploration failed: {failure.action}{where}: {failure.reason}; no estimates file written", 1)
