"""pushcli's Python API (docs/api.md): load a trial, run it, read its log, fit and import recorded
pushes. The command line is built on the same functions (:mod:`pushcli.runner.commands`), so a trial
run here and the same trial run with ``pushcli push`` give the same numbers to the last bit."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from pushcli.analysis.metrics import Metrics
from pushcli.config.types import TrialSpec
from pushcli.data import PROBE_RADIUS
from pushcli.log.reader import LogData
from pushcli.log.writer import Keep
from pushcli.model.params import Estimate
from pushcli.robot.base import RobotStack
from pushcli.runner.commands import TrialSummary
from pushcli.summaries import ExploreSummary, FitSummary, ImportSummary, Refused

#: What a robot stack must have (pushcli.robot.base.RobotStack).
STACK_METHODS = ("on_fingertip", "on_camera", "on_joints", "command", "done", "pop_events", "pop_outputs")


def load_trial(path: str | Path, overrides: Mapping[str, Any] | Sequence[str] | None = None) -> TrialSpec:
    """Load and validate a trial config.

    Parameters
    ----------
    path : str or Path
        The trial's YAML file.
    overrides : mapping or sequence of str, optional
        Applied as ``--set`` applies them, before validation: a mapping of dotted keys (list indices
        allowed: ``"perturbations.0.time"``) to Python values, or ``--set`` texts
        (``"goal=[0.6, 0.1, 0.3]"``, the value parsed as YAML). Relative paths in values resolve
        against the current folder.

    Raises
    ------
    ConfigError
        For a bad config or override: every problem with its file, line and key.
    """
    from pushcli.config.loader import load_trial as load
    from pushcli.config.overrides import overrides_of

    given = overrides_of(overrides)
    return load(Path(path), given)


@dataclass(frozen=True)
class Result:
    """What :func:`run` gives: the run's summary, typed, and its log.

    Attributes
    ----------
    trial : TrialSpec
        The trial that ran.
    seed : int
        The seed of its sensors' noise.
    details : summary
        The typed summary (``PushSummary``, ``PredictSummary``, ``ExploreSummary``: pushcli/summaries.py).
    log : Path or None
        The log written (as given to :func:`run`), or None.
    """

    trial: TrialSpec
    seed: int
    details: TrialSummary
    log: Path | None = None

    @property
    def success(self) -> bool | None:
        """A push within 1 cm and 5 deg of the goal; an exploration that measured every parameter;
        None for a prediction."""
        return self.details.success

    @property
    def metrics(self) -> Metrics | None:
        """The metrics, as attributes (``.final_position_error_m``, ...); None for an exploration."""
        return None if isinstance(self.details, ExploreSummary) else self.details.metrics

    @property
    def estimates(self) -> dict[str, Estimate]:
        """An exploration's estimates by name (empty for the other tasks)."""
        return dict(self.details.estimates) if isinstance(self.details, ExploreSummary) else {}

    @property
    def summary(self) -> dict[str, Any]:
        """The JSON summary: the object ``--json`` prints and the log's ``/summary``."""
        return self.details.to_json()


def _stack(stack: Any, trial: TrialSpec) -> RobotStack:
    """A stack given to :func:`run`: a class is built with the trial's ``RobotSetup``."""
    if isinstance(stack, type):
        from pushcli.runner.stacks import setup_for

        stack = stack(setup_for(trial))
    missing = [name for name in STACK_METHODS if not hasattr(stack, name)]
    if missing:
        raise TypeError(f"a robot stack has {', '.join(STACK_METHODS)}; {stack!r} has no {', '.join(missing)}")
    return stack  # type: ignore[no-any-return]


def run(
    trial: TrialSpec | str | Path,
    *,
    seed: int | None = None,
    log: str | Path | None = None,
    stack: Any = None,
    estimates: str | Path | None = None,
    keep: Keep = "full",
) -> Result:
    """Run the trial's task (explore, predict or push) in the simulator, as its command does.

    Parameters
    ----------
    trial : TrialSpec, str or Path
        The trial, or its file (loaded with :func:`load_trial`).
    seed : int, optional
        Seed of the sensors' noise; by default the trial's.
    log : str or Path, optional
        Where the MCAP log goes; None runs without a file (the run is the same to the last bit).
    stack : object or class, optional
        A robot stack of one's own in place of the trial's (predict and push trials): an object with
        the ``RobotStack`` methods, or a class taking a ``RobotSetup``. A stack object is stateful:
        give each run a new one.
    estimates : str or Path, optional
        An exploration's estimates file (default: beside the log; without a log, none).
    keep : {"full", "lean", "summary"}
        What the log keeps (a sweep's ``log:``).

    Raises
    ------
    ConfigError
        For a trial file that does not validate, or a plug-in that cannot be loaded.
    InputError
        For a stack given to an exploration, a push trial without a goal, a predict trial without a
        finger path.
    SimulationError
        When the simulation diverges (the log is finished first).
    """
    from pushcli.runner.commands import run_command

    spec = trial if isinstance(trial, TrialSpec) else load_trial(trial)
    chosen = spec.seed if seed is None else seed
    robot = None if stack is None else _stack(stack, spec)
    out = None if log is None else Path(log)
    file = None if estimates is None else Path(estimates)
    details = run_command(spec.task, spec, out, chosen, keep=keep, stack=robot, estimates_out=file)
    return Result(spec, chosen, details, out)


class Run:
    """A log, read (:func:`read_log`): its config, summary, topics and streams.

    Parameters
    ----------
    data : LogData
        The log's decoded messages.
    """

    def __init__(self, data: LogData) -> None:
        self._data = data
        self.path: Path = data.path
        self.command: str = data.metadata.get("command", "")
        self.seed: int = int(data.metadata.get("seed", "0") or 0)
        self.config_text: str = data.metadata.get("config", "")
        self.complete: bool = data.complete

    @cached_property
    def config(self) -> TrialSpec:
        """The trial it ran, rebuilt from the resolved config it carries (it reads no other file).

        Raises
        ------
        ConfigError
            For a log whose config is not a valid trial.
        """
        from pushcli.runner.offline import trial_of

        return trial_of(self.path, self._data, nominal=False)

    @property
    def summary(self) -> dict[str, Any] | None:
        """Its ``/summary`` (the JSON summary), or None for a run cut short before it."""
        return self._data.summary()

    @property
    def topics(self) -> dict[str, int]:
        """Topic -> number of messages."""
        return {topic: len(messages) for topic, messages in sorted(self._data.messages.items())}

    def stream(self, topic: str) -> np.ndarray:
        """A topic's messages as a numpy structured array, time (``t``, ns) first
        (docs/log.md#tables); a topic the log lacks gives an empty table of its columns.

        Raises
        ------
        KeyError
            For a name that is no topic of a pushcli log.
        LogReadError
            For a topic that is no table (``/tf``, ``/scene``, ``/summary``: read :attr:`messages`),
            or a damaged message.
        """
        from pushcli.log.schemas import TOPICS

        if topic not in TOPICS:
            raise KeyError(f"{topic!r} is not a topic of a pushcli log: {', '.join(TOPICS)}")
        return self._data.table(topic)

    @property
    def messages(self) -> dict[str, list[dict[str, Any]]]:
        """Every topic's messages as decoded JSON objects, in time order."""
        return self._data.messages

    def __repr__(self) -> str:
        return f"Run({str(self.path)!r}, command={self.command!r}, seed={self.seed})"


def read_log(path: str | Path) -> Run:
    """Read a pushcli log, finished or not (an unfinished or damaged file is read up to its end or
    its damage).

    Raises
    ------
    LogReadError
        For a missing, empty or non-MCAP file, or an MCAP file pushcli did not write.
    """
    from pushcli.log.reader import read_log as read

    return Run(read(Path(path)))


@dataclass(frozen=True)
class FitResult:
    """What :func:`fit` gives: the typed summary (``details``), its estimates and the belief file."""

    details: FitSummary

    @property
    def estimates(self) -> dict[str, Estimate]:
        """The fitted parameters by the names of an estimates file."""
        return dict(self.details.estimates)

    @property
    def summary(self) -> dict[str, Any]:
        """The JSON summary ``pushcli fit --json`` prints."""
        return self.details.to_json()

    @property
    def belief(self) -> Path | None:
        """The belief YAML written, if ``out`` was given."""
        return None if self.details.belief is None else Path(self.details.belief)


def fit(
    paths: Sequence[str | Path],
    object_file: str | Path,
    *,
    fit: Sequence[str] = ("scale", "mu"),
    probe_radius: float | None = None,
    contact: str = "geometry",
    out: str | Path | None = None,
) -> FitResult:
    """``pushcli fit``: the model's parameters from recorded pushes (pushcli logs, or files, folders or
    zip archives of the MIT push dataset); with ``out``, the belief YAML written there.

    ``fit`` names what to fit, of ``scale`` (m_max / f_max), ``mu`` (finger friction) and ``cof``
    (the centre of friction); ``probe_radius`` None measures it from the data; ``contact`` is the
    predictor's contact test (geometry or force). Needs the extra ``pushcli[data]`` (scipy).

    Raises
    ------
    InputError
        For bad settings, pushes that cannot be read, a bad object config.
    """
    from pushcli.runner.fit import contact_of, fit_names, run_fit, write_belief

    names = fit_names(list(fit), ",".join(fit))
    sources = [Path(p) for p in paths]
    details, _, obj, _ = run_fit(sources, Path(object_file), names, probe_radius, contact_of(contact))
    if out is not None:
        details = write_belief(details, obj, sources, Path(out))
    return FitResult(details)


def import_mcube(
    paths: Sequence[str | Path],
    object_file: str | Path,
    out: str | Path | None = None,
    *,
    probe_radius: float = PROBE_RADIUS,
    camera_rate: float = 15.0,
) -> list[ImportSummary | Refused]:
    """``pushcli import mcube``: pushes of the MIT push dataset (JSON or HDF5 files, folders, zip
    archives) as pushcli logs; per push its typed summary (``ImportSummary``), or a
    :class:`~pushcli.summaries.Refused` for a push refused (the others are converted all the same).

    ``out``: with one file, its log (default beside it); otherwise a folder (default
    ``logs/mcube-<timestamp>/``). Reading HDF5 files needs the extra ``pushcli[data]`` (h5py).

    Raises
    ------
    InputError
        For bad settings, a path that does not exist, a bad object config; with a single file, for
        its refusal.
    """
    from pushcli.runner.import_mcube import import_mcube as convert

    target = None if out is None else Path(out)
    return list(convert([Path(p) for p in paths], Path(object_file), target, probe_radius, camera_rate))
