"""One trial of a sweep, as a worker runs it: the command of its task. Apart from the sweep's own
modules, so that a worker imports only what its trials run (a worker's start is a fixed cost)."""

from __future__ import annotations

from pathlib import Path

from pushcli.config.types import TrialSpec
from pushcli.log.writer import Keep
from pushcli.runner.commands import TrialSummary, run_command


def run_trial(trial: TrialSpec, seed: int, out_dir: Path, keep: Keep = "full") -> TrialSummary:
    """Run one trial of a sweep with the command of its task (as ``pushcli.run`` and the command line
    run it); its log is ``out_dir/<trial name>.mcap``, keeping what ``keep`` says (the sweep's ``log``).

    Returns
    -------
    PushSummary or PredictSummary or ExploreSummary
        The command's summary (docs/summaries.md#keys-of-every-run).
    """
    return run_command(trial.task, trial, out_dir / f"{trial.name}.mcap", seed, keep=keep)
