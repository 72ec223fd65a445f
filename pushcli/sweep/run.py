"""``pushcli sweep``: a sweep config's trials in parallel, into a results table (docs/commands.md#pushcli-sweep).

A sweep's folder ``DIR`` holds ``sweep.json`` (the sweep, its plan's fingerprint and what it
varies), ``results.csv`` (one row per finished trial, see :mod:`pushcli.sweep.results`) and
``logs/`` (each trial's MCAP log, named after the trial). ``--resume`` plans the sweep again (the
plan is deterministic, :mod:`pushcli.sweep.plan`), refuses a folder made by a different sweep,
and runs the trials the table does not hold.
"""

from __future__ import annotations

import datetime
import functools
import os
import time
from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path
from typing import Any, Protocol

from pushcli import __version__
from pushcli.analysis.sweeps import ERROR_METRICS, aggregates
from pushcli.config import load_sweep
from pushcli.config.overrides import Override
from pushcli.config.types import SweepSpec, VarySpec
from pushcli.errors import InputError
from pushcli.summaries import Head, SweepSummary
from pushcli.sweep.executors import Backend, DaskBackend, Job, Outcome, ProcessBackend, TrialFunction, run_jobs
from pushcli.sweep.plan import Plan, PlannedTrial, plan_sweep
from pushcli.sweep.results import (
    RESULTS,
    ResultsTable,
    cell,
    flatten,
    leading_columns,
    read_sweep_info,
    write_sweep_info,
)
from pushcli.sweep.worker import run_trial

LOGS = "logs"


class Progress(Protocol):
    """What the sweep reports while it runs (the command line draws it)."""

    def start(self, total: int, done: int, failed: int) -> None: ...

    def advance(self, ok: bool) -> None: ...


def default_folder(spec: SweepSpec, folder: Path = Path("logs")) -> Path:
    """``logs/<sweep>-<timestamp>/``."""
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    name = spec.source.stem if spec.source is not None else "sweep"
    return folder / f"{name}-{stamp}"


def vary_columns(v: VarySpec) -> list[str]:
    """The table columns of a varied key: its value, and a relative pose's drawn parts."""
    if v.kind != "relative":
        return [v.key]
    assert v.relative is not None
    parts = zip(("distance", "heading", "turn"), v.relative.drawn, strict=True)
    return [v.key, *(f"{v.key}.{name}" for name, drawn in parts if drawn)]


def _vary_info(v: VarySpec) -> dict[str, Any]:
    info: dict[str, Any] = {"key": v.key, "kind": v.kind, "columns": vary_columns(v)}
    if v.kind in ("grid", "choice", "cycle"):
        info.update(values=list(v.values), cells=[cell(value) for value in v.values])
    elif v.kind == "uniform":
        info.update(low=v.low, high=v.high)
    else:
        r = v.relative
        assert r is not None
        info.update(to=r.to, distance=list(r.distance), heading=list(r.heading), turn=list(r.turn))
    return info


def sweep_info(plan: Plan) -> dict[str, Any]:
    """What ``sweep.json`` says of a sweep."""
    spec = plan.spec
    return {
        "format": 1,
        "pushcli": __version__,
        "sweep": str(spec.source),
        "base": str(spec.base),
        "name": plan.base.name,
        "task": plan.base.task,
        "seed": spec.seed,
        "samples": spec.trials,
        "trials": len(plan.trials),
        "fingerprint": plan.fingerprint(),
        "vary": [_vary_info(v) for v in spec.vary],
        "created": datetime.datetime.now().isoformat(timespec="seconds"),
    }


def _check_folder(folder: Path, plan: Plan, resume: bool) -> bool:
    """Check that the sweep may use its folder; return whether the folder holds this sweep already."""
    if folder.exists() and not folder.is_dir():
        raise InputError(f"-o {folder}: is a file; give a folder for the sweep")
    info = read_sweep_info(folder) if folder.is_dir() else {}
    if not info:
        if folder.is_dir() and any(folder.iterdir()):
            raise InputError(f"-o {folder}: the folder is not empty and holds no sweep (no sweep.json)")
        return False
    if not resume:
        raise InputError(f"-o {folder}: holds a sweep already; --resume continues it, or choose another folder")
    if info["fingerprint"] != plan.fingerprint():
        raise InputError(
            f"-o {folder}: holds a different sweep (its trials' configs or seeds differ from {plan.spec.source}'s "
            f"with these options); choose another folder"
        )
    return True


def _log_cell(folder: Path, path: Path) -> str:
    """A log's path as the table gives it: relative to the sweep's folder when inside it."""
    try:
        return os.path.relpath(path, folder) if folder.resolve() in path.resolve().parents else str(path)
    except ValueError:
        return str(path)


def result_row(folder: Path, p: PlannedTrial, outcome: Outcome | None) -> dict[str, Any]:
    """A trial's row: id, varied values, seed, status, error, summary metrics, success, log."""
    row: dict[str, Any] = {"id": p.id, **p.values, **p.derived, "seed": p.seed}
    summary = outcome.summary if outcome is not None else None
    if summary is not None:
        row.update(status="ok", error="", **flatten(summary))
        # Where the trial's log is (its /summary names it portably: relative, or its file name).
        row.update(success=summary.success, log=_log_cell(folder, folder / LOGS / Path(summary.log or "").name))
        return row
    error = outcome.error if outcome is not None else p.error
    row.update(status="failed", error=error or "", success=None, log="")
    if p.trial is not None:
        log = folder / LOGS / f"{p.trial.name}.mcap"
        for found in (log, log.with_name(log.name + ".part")):
            if found.exists():
                row["log"] = _log_cell(folder, found)
    return row


def _backend(workers: int | None, scheduler: str | None) -> Backend:
    if scheduler is not None:
        return DaskBackend(scheduler)
    return ProcessBackend(workers or os.cpu_count() or 1)


def summary_of(plan: Plan, folder: Path, table: ResultsTable, wall: float) -> SweepSummary:
    """The sweep's JSON summary (docs/summaries.md#sweep): the common keys, then trials, completed, failed,
    results and aggregates (success rate and error quantiles over the recorded trials)."""
    # The rows are the results table's text cells: tabular data, read by column name.
    rows = list(table.rows.values())
    sim = sum(float(r.get("sim_time_s") or 0.0) for r in rows if r.get("status") == "ok")
    metrics = [m for m in ERROR_METRICS.get(plan.base.task, ()) if m in table.columns]
    return SweepSummary(
        head=Head("sweep", plan.base.name, plan.spec.seed, str(folder / LOGS), sim, wall),
        success=None,
        trials=len(plan.trials),
        completed=table.count("ok"),
        failed=table.count("failed"),
        pending=len(plan.trials) - len(table.rows),
        results=str(folder / RESULTS),
        folder=str(folder),
        aggregates=aggregates(rows, metrics),
    )


def _run(
    plan: Plan, folder: Path, table: ResultsTable, backend: Backend, run: TrialFunction, progress: Progress | None
) -> None:
    """Record the trials the config refused, then run the others that the table does not hold."""
    by_id = {p.id: p for p in plan.trials}
    if progress is not None:
        progress.start(len(plan.trials), len(table.rows), table.count("failed"))

    def record(outcome: Outcome | None, planned: PlannedTrial) -> None:
        table.add(result_row(folder, planned, outcome))
        if progress is not None:
            progress.advance(outcome is not None and outcome.summary is not None)

    for p in plan.trials:
        if p.trial is None and p.id not in table.rows:
            record(None, p)
    logs = (folder / LOGS).resolve()
    jobs = [Job(p.id, p.trial, p.seed, logs) for p in plan.trials if p.trial is not None and p.id not in table.rows]
    if jobs:
        run_jobs(jobs, backend, run, lambda outcome: record(outcome, by_id[outcome.id]))


def sweep(
    path: Path,
    overrides: Iterable[Override] = (),
    folder: Path | None = None,
    seed: int | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Progress | None = None,
    run: TrialFunction = run_trial,
) -> SweepSummary:
    """Plan a sweep, run its trials (those not recorded yet, with ``resume``), record each as it ends.

    Parameters
    ----------
    path : Path
        The sweep config; ``overrides`` apply to it (``--set trials=12``), ``seed`` replaces its seed.
    folder : Path, optional
        The sweep's folder (default ``logs/<sweep>-<timestamp>``).
    workers, scheduler
        Trials at once in a local process pool (default: one per core), or the address of a Dask
        scheduler to run them on instead.
    progress : Progress, optional
        Told the totals, then of each finished trial.
    run : callable
        ``run(trial, seed, out_dir) -> summary`` (picklable): :func:`run_trial`.

    Returns
    -------
    SweepSummary
        The sweep's summary (docs/summaries.md#sweep).

    Raises
    ------
    ConfigError, InputError
        For a bad sweep, an unusable folder or an unreachable scheduler (nothing runs).
    KeyboardInterrupt
        After Ctrl-C, once the running trials are stopped; the table is consistent.
    """
    started = time.perf_counter()
    # First the backend: its workers start while the sweep is planned, and an unreachable
    # scheduler leaves no folder behind.
    backend = _backend(workers, scheduler)
    try:
        spec = load_sweep(path, overrides)
        if seed is not None:
            spec = replace(spec, seed=seed)
        plan = plan_sweep(spec)
        if run is run_trial and spec.log != "full":  # a run of one's own writes its own logs
            run = functools.partial(run_trial, keep=spec.log)
        folder = folder if folder is not None else default_folder(spec)
        existing = _check_folder(folder, plan, resume)
        (folder / LOGS).mkdir(parents=True, exist_ok=True)
        if not existing:
            write_sweep_info(folder, sweep_info(plan))
        columns = [c for v in spec.vary for c in vary_columns(v)]
        table = ResultsTable(folder / RESULTS, list(dict.fromkeys(leading_columns(columns))))
        try:
            _run(plan, folder, table, backend, run, progress)
        finally:
            table.rewrite()
    finally:
        backend.close(cancel=True)
    return summary_of(plan, folder, table, time.perf_counter() - started)
