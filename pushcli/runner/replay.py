"""``pushcli replay``: run a predictor again on a log's recorded sensor streams, into a new log.

The recording is played back (:mod:`pushcli.runner.playback`) to the predictor as the run fed it,
on the one job runner, so replaying a log with the predictor and the beliefs it was recorded with
reproduces its prediction exactly. Many logs (:func:`replay_many`) are replayed one after the
other, each into its own new log; one that cannot be is reported and the others still run; the
metrics' median and 90th percentile over them are :func:`aggregate`'s.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pushcli import topics
from pushcli.analysis.metrics import predict_metrics
from pushcli.analysis.spread import FinalSpread
from pushcli.config import load_estimates, make_override
from pushcli.config.types import TrialSpec
from pushcli.errors import InputError, PushcliError
from pushcli.log.reader import read_log
from pushcli.paths import portable
from pushcli.runner.job import Job, run_job
from pushcli.runner.offline import has_streams, trial_of
from pushcli.runner.playback import Playback, arrivals, thin
from pushcli.runner.spread import trial_spread
from pushcli.runner.stacks import replaying_for
from pushcli.runner.trial import RunStats
from pushcli.streams import NS
from pushcli.summaries import Head, Refused, ReplaySummary, ReplayTotals


def replay(
    log: Path,
    out: Path,
    predictor: str | None = None,
    belief: Path | None = None,
    camera_rate: float | None = None,
    open_loop: bool = False,
    contact: str | None = None,
    adapt: bool = False,
    spread: int | None = None,
    seed: int | None = None,
) -> ReplaySummary:
    """Rerun a predictor on ``log``'s sensor streams; write ``out``; return the summary (docs/summaries.md#replay).

    With ``open_loop`` only the first camera pose is given: the whole motion is predicted from the
    fingertip stream. ``contact`` (force | geometry) replaces the predictor's contact test; ``adapt``
    makes the fused predictor adapt the finger friction (``predictor.adapt``). ``spread`` (open
    loop, with a belief that holds a fit's variation) draws that many final poses
    (:func:`final_spread`), from ``seed`` (default the log's).

    Raises
    ------
    InputError
        For a log without the streams a predictor needs, a config it cannot rebuild, a bad rate,
        or a spread without open loop or without a variation to draw from.
    """
    data = read_log(log)
    has_streams(log, data, "replay")
    overrides = []
    if predictor is not None:
        overrides.append(make_override("predictor.type", predictor, f"--predictor {predictor}", Path.cwd()))
    if contact is not None:
        overrides.append(make_override("predictor.contact", contact, f"--contact {contact}", Path.cwd()))
    if adapt:
        overrides.append(make_override("predictor.adapt", True, "--adapt", Path.cwd()))
    if belief is not None:
        overrides.append(make_override("belief", str(belief.resolve()), f"--belief {belief}", Path.cwd()))
    trial = trial_of(log, data, nominal=False, overrides=overrides)
    tips, camera = data.messages.get(topics.FINGERTIP, []), data.messages.get(topics.CAMERA, [])
    if not tips or not camera:
        raise InputError(f"{log}: no fingertip or camera stream to predict from")
    if camera_rate is not None:
        check_rate(camera_rate)
        camera = thin(camera, camera_rate)
    if open_loop:
        camera = camera[:1]
    truth = data.messages.get(topics.TRUTH_OBJECT, [])
    events = arrivals(trial, {"tip": tips, "camera": camera, "truth": truth})
    source, kind, how = portable(log), trial.predictor.type, trial.predictor.contact
    run_seed = int(data.metadata.get("seed", 0)) if seed is None else seed
    drawn = None
    if spread is not None:
        drawn = final_spread(trial, tips, camera[0], truth, spread, np.random.default_rng(run_seed), open_loop)

    def result(stats: RunStats, head: Head) -> ReplaySummary:
        recorded = stats.recorded()
        metrics = predict_metrics(recorded.truth, recorded.prediction, recorded.camera)
        return ReplaySummary(
            head=head,
            success=None,
            source=source,
            predictor=kind,
            camera_rate_hz=camera_rate,
            open_loop=open_loop,
            contact=how,
            metrics=metrics,
            camera_poses=len(camera),
            predicted_final=drawn,
        )

    header = {
        "source": source,
        "predictor": kind,
        "camera_rate_hz": camera_rate,
        "open_loop": open_loop,
        "contact": how,
    }
    job = Job("replay", replaying_for(trial), None, result, header)
    return run_job(trial, out, run_seed, job, source=lambda robot, record: Playback(robot, events, record))


def final_spread(
    trial: TrialSpec,
    tips: Sequence[dict[str, Any]],
    first: dict[str, Any],
    truth: Sequence[dict[str, Any]],
    draws: int,
    rng: np.random.Generator,
    open_loop: bool = True,
) -> FinalSpread:
    """``draws`` final poses of the push, open loop from the ``first`` camera pose through the
    fingertip stream (:func:`pushcli.robot.spread.sample_finals`: the model step of the paper's
    predictor, the belief's values with the finger friction and the model's error drawn from its
    variation), at the last truth pose's time (else the last fingertip sample's), scored against
    that truth pose where the log has one.

    Raises
    ------
    InputError
        Without ``open_loop``, for fewer than 1 draw, or for a belief without a variation.
    """
    if not open_loop:
        raise InputError(f"--spread {draws}: a spread is of an open-loop prediction; add --open-loop")
    tip = np.array([[m["t"] / NS, m["x"], m["y"], m["fx"], m["fy"]] for m in tips], dtype=float).reshape(-1, 5)
    start = [first["t"] / NS, first["x"], first["y"], first["theta"]]
    poses = np.array([[m["t"] / NS, m["x"], m["y"], m["theta"]] for m in truth], dtype=float).reshape(-1, 4)
    how = "give --belief a file that pushcli fit -o wrote from at least 2 pushes"
    return trial_spread(trial, tip, start, poses, draws, rng, how)


def check_rate(camera_rate: float | None) -> None:
    """``--camera-rate``, if given, must be a rate.

    Raises
    ------
    InputError
        For a rate that is not > 0 Hz.
    """
    if camera_rate is not None and not camera_rate > 0:
        raise InputError(f"--camera-rate must be > 0 Hz, got {camera_rate:g}")


@dataclass(frozen=True)
class Options:
    """How to replay (the arguments of :func:`replay` but the logs)."""

    predictor: str | None = None
    belief: Path | None = None
    camera_rate: float | None = None  # Hz
    open_loop: bool = False
    contact: str | None = None
    adapt: bool = False
    spread: int | None = None  # draws
    seed: int | None = None


def replay_with(log: Path, out: Path, options: Options) -> ReplaySummary:
    """:func:`replay` with its settings in ``options``."""
    o = options
    return replay(log, out, o.predictor, o.belief, o.camera_rate, o.open_loop, o.contact, o.adapt, o.spread, o.seed)


def check_spread(options: Options) -> None:
    """``--spread``, if given: at least one draw, open loop, and a ``--belief`` with a variation
    (a belief the logs themselves hold is checked per log).

    Raises
    ------
    InputError
        For a spread that cannot be drawn.
    """
    n = options.spread
    if n is None:
        return
    if n < 1:
        raise InputError(f"--spread must be at least 1 draw, got {n}")
    if not options.open_loop:
        raise InputError(f"--spread {n}: a spread is of an open-loop prediction; add --open-loop")
    if options.belief is not None and load_estimates(options.belief).variation is None:
        raise InputError(
            f"--spread {n}: {options.belief} holds no variation to draw from; pushcli fit -o writes one "
            "from at least 2 pushes"
        )


#: A replayed log's name: the log's, ``.mcap`` replaced.
SUFFIX = ".replay.mcap"


def find_logs(paths: Sequence[Path]) -> list[Path]:
    """The logs to replay: each file as given; each folder's ``*.mcap`` files (searched recursively,
    sorted) but the replays in it (``*.replay.mcap``, what replay writes); no repeats.

    Raises
    ------
    InputError
        For a path that does not exist, or a folder without logs.
    """
    found: list[Path] = []
    for path in paths:
        if path.is_dir():
            logs = sorted(p for p in path.rglob("*.mcap") if p.is_file() and not p.name.endswith(SUFFIX))
            if not logs:
                raise InputError(f"{path}: no logs in this folder (*.mcap, other than replays *{SUFFIX})")
        elif path.exists():
            logs = [path]
        else:
            raise InputError(f"{path}: no such file or folder")
        found += [log for log in logs if log not in found]
    return found


def replayed_name(log: Path) -> str:
    """``NAME.replay.mcap`` of ``NAME.mcap`` (of any other name, the name with ``.replay.mcap``)."""
    return f"{log.name.removesuffix('.mcap')}{SUFFIX}"


def targets(logs: Sequence[Path], folder: Path | None) -> list[Path]:
    """Where each log's replay goes: beside it, or in ``folder`` (a name met again gets ``-2``, ...).

    Raises
    ------
    InputError
        For a ``folder`` that names a log file.
    """
    if folder is None:
        return [log.with_name(replayed_name(log)) for log in logs]
    if folder.name.endswith(".mcap"):
        raise InputError(f"-o {folder}: with several logs -o is a folder, not a log file")
    seen: dict[str, int] = {}
    out = []
    for log in logs:
        name = replayed_name(log)
        seen[name] = seen.get(name, 0) + 1
        out.append(folder / (name if seen[name] == 1 else f"{name.removesuffix(SUFFIX)}-{seen[name]}{SUFFIX}"))
    return out


def replay_many(
    pairs: Sequence[tuple[Path, Path]],
    options: Options,
    progress: Callable[[int, ReplaySummary | Refused], None] | None = None,
) -> list[ReplaySummary | Refused]:
    """Replay each ``(log, out)``; return per log its summary, or :class:`~pushcli.summaries.Refused`
    for one that could not be replayed (``bad_input``: an input error, not a failure).

    ``progress(i, result)`` is called after each. The settings are checked first, once: a bad rate
    or belief file stops everything.

    Raises
    ------
    InputError
        For a bad ``--camera-rate`` or belief file.
    """
    check_rate(options.camera_rate)
    check_spread(options)
    if options.belief is not None:
        load_estimates(options.belief)  # once, before any log: its errors are the command's
    results: list[ReplaySummary | Refused] = []
    for i, (log, out) in enumerate(pairs):
        result: ReplaySummary | Refused
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            result = replay_with(log, out, options)
        except PushcliError as exc:
            reason = str(exc) if str(log) in str(exc) else f"{log}: {exc}"
            result = Refused("replay", str(log), reason, isinstance(exc, InputError))
        results.append(result)
        if progress is not None:
            progress(i, result)
    return results


def aggregate(results: Sequence[ReplaySummary | Refused]) -> ReplayTotals:
    """Over the replayed logs: how many, and each metric's median and 90th percentile (linear
    interpolation between order statistics, numpy's default; None where no log has the metric)."""
    done = [r.metrics.as_dict() for r in results if isinstance(r, ReplaySummary)]
    # By metric name: the aggregate is a table of the metrics, whichever they are.
    names = list(dict.fromkeys(name for m in done for name in m))
    metrics: dict[str, dict[str, float | None]] = {}
    for name in names:
        values = [m[name] for m in done if m.get(name) is not None]
        values = [v for v in values if math.isfinite(v)]
        found = bool(values)
        median = float(np.median(values)) if found else None
        metrics[name] = {"median": median, "p90": float(np.percentile(values, 90)) if found else None}
    return ReplayTotals(len(results), len(done), len(results) - len(done), metrics)
