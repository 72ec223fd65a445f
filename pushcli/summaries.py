"""Each command's summary as a typed record (docs/summaries.md#json-summaries).

A run's summary is what ``--json`` prints and the last message of its log (``/summary``). Here it is
one frozen dataclass per command: :class:`RunSummary` holds the keys every run has (its
:class:`Head`, ``success`` and, for a run that stopped early, ``error``), each command's class its
own. ``to_json()`` gives the JSON object exactly as the command writes it (the same keys in the same
order, optional keys only when they are there); ``from_json()`` reads one back, as a log's
``/summary`` holds it (:func:`summary_from_json` picks the class by ``command``).

Keys named by the data (a parameter, a metric, a stream) stay mappings; the keys the docs fix are
attributes, so a renamed key fails the type check, not a reader.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar, Self

from pushcli.analysis.metrics import PredictMetrics, PushMetrics, SimulateMetrics
from pushcli.analysis.spread import FinalSpread, VariationSummary
from pushcli.analysis.sweeps import Group, aggregates_data, group_from_data
from pushcli.model.params import Estimate


@dataclass(frozen=True)
class Head:
    """The keys every run's summary has but ``success`` (docs/summaries.md#keys-of-every-run)."""

    command: str
    trial: str
    seed: int
    log: str | None  # a fit writes none
    sim_time_s: float = 0.0  # the simulated (or recorded) time the run covered
    wall_time_s: float = 0.0  # the time the run itself took

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Head:
        """The head of a summary's JSON object."""
        keys = ("command", "trial", "seed", "log", "sim_time_s", "wall_time_s")
        return cls(*(data[k] for k in keys))


@dataclass(frozen=True, kw_only=True)
class RunSummary:
    """What every run's summary has: its head, whether the task succeeded (None: no success to
    have), and why the run stopped when it stopped early (then only in the log's ``/summary``)."""

    head: Head
    success: bool | None
    error: str | None = None

    #: The command whose summary this class is.
    COMMAND: ClassVar[str] = ""

    @property
    def command(self) -> str:
        """The command."""
        return self.head.command

    @property
    def trial(self) -> str:
        """The trial's name (a sweep: its base trial's; a fit: the object's)."""
        return self.head.trial

    @property
    def seed(self) -> int:
        """The seed the run used."""
        return self.head.seed

    @property
    def log(self) -> str | None:
        """The log written (a sweep: its folder of logs; a fit: None)."""
        return self.head.log

    @property
    def sim_time_s(self) -> float:
        """Simulated (or recorded) time the run covered, s."""
        return self.head.sim_time_s

    @property
    def wall_time_s(self) -> float:
        """Time the run itself took, s."""
        return self.head.wall_time_s

    def _header(self) -> dict[str, Any]:
        """The command's own keys right after ``log``, before the times."""
        return {}

    def _body(self) -> dict[str, Any]:
        """The keys after the times: ``success`` (and ``error``), then the command's own."""
        out: dict[str, Any] = {"success": self.success}
        if self.error is not None:
            out["error"] = self.error
        return out

    def to_json(self) -> dict[str, Any]:
        """The JSON object, as ``--json`` prints it and ``/summary`` records it."""
        h = self.head
        out: dict[str, Any] = {"command": h.command, "trial": h.trial, "seed": h.seed, "log": h.log}
        out.update(self._header())
        out.update(sim_time_s=h.sim_time_s, wall_time_s=h.wall_time_s)
        out.update(self._body())
        return out

    #: How a field is read from its JSON value, where it is not the value itself (each class's own).
    READERS: ClassVar[dict[str, Callable[[Any], Any]]] = {}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Self:
        """Read the JSON object back (``to_json``'s inverse): each field from its key, through the
        class's ``READERS``; an optional key that is not there keeps its default, a key that is no
        field is left out.

        Raises
        ------
        KeyError, TypeError
            For an object without a key the class needs.
        """
        values: dict[str, Any] = {"head": Head.from_json(data)}
        for f in fields(cls):
            if f.name != "head" and f.name in data:
                read = cls.READERS.get(f.name)
                values[f.name] = data[f.name] if read is None else read(data[f.name])
        return cls(**values)


@dataclass(frozen=True, kw_only=True)
class StoppedSummary(RunSummary):
    """The summary of a run that stopped early (a diverged simulation, Ctrl-C, SIGTERM), as its log
    records it: what was known then (the command's own keys before the times), ``error`` why."""

    header: dict[str, Any] = field(default_factory=dict)  # as the command wrote them: its own keys

    def _header(self) -> dict[str, Any]:
        return dict(self.header)

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Self:
        keys = list(data)
        own = keys[keys.index("log") + 1 : keys.index("sim_time_s")]
        return cls(
            head=Head.from_json(data),
            success=data["success"],
            error=data["error"],
            header={k: data[k] for k in own},
        )


@dataclass(frozen=True, kw_only=True)
class SimulateSummary(RunSummary):
    """``pushcli simulate`` (docs/summaries.md#simulate)."""

    metrics: SimulateMetrics
    stop_reason: str
    COMMAND: ClassVar[str] = "simulate"
    READERS: ClassVar[dict[str, Callable[[Any], Any]]] = {"metrics": lambda m: SimulateMetrics(**m)}

    def _body(self) -> dict[str, Any]:
        return {**super()._body(), "metrics": self.metrics.as_dict(), "stop_reason": self.stop_reason}


@dataclass(frozen=True, kw_only=True)
class PredictSummary(RunSummary):
    """``pushcli predict`` (docs/summaries.md#predict); ``warnings`` only written when there is one."""

    predictor: str
    metrics: PredictMetrics
    stop_reason: str
    warnings: tuple[str, ...] = ()
    predicted_final: FinalSpread | None = None  # with --spread only
    COMMAND: ClassVar[str] = "predict"
    READERS: ClassVar[dict[str, Callable[[Any], Any]]] = {
        "metrics": lambda m: PredictMetrics(**m),
        "warnings": tuple,
        "predicted_final": FinalSpread.from_json,
    }

    def _header(self) -> dict[str, Any]:
        return {"predictor": self.predictor}

    def _body(self) -> dict[str, Any]:
        out = {**super()._body(), "metrics": self.metrics.as_dict(), "stop_reason": self.stop_reason}
        if self.warnings:
            out["warnings"] = list(self.warnings)
        return out if self.predicted_final is None else {**out, "predicted_final": self.predicted_final.to_json()}


@dataclass(frozen=True, kw_only=True)
class PushSummary(RunSummary):
    """``pushcli push`` (docs/summaries.md#push)."""

    metrics: PushMetrics
    stop_reason: str
    approaches: int
    pushes: tuple[str, ...]  # how each push ended
    COMMAND: ClassVar[str] = "push"
    READERS: ClassVar[dict[str, Callable[[Any], Any]]] = {"metrics": lambda m: PushMetrics(**m), "pushes": tuple}

    def _body(self) -> dict[str, Any]:
        own = {"metrics": self.metrics.as_dict(), "stop_reason": self.stop_reason, "approaches": self.approaches}
        return {**super()._body(), **own, "pushes": list(self.pushes)}


@dataclass(frozen=True)
class FailedAction:
    """An exploration's action that could not give its measurement: which, in which repetition
    (1-based; 0 before the first), why."""

    action: str
    repetition: int
    reason: str

    def to_json(self) -> dict[str, Any]:
        """``{action, repetition, reason}``."""
        return {"action": self.action, "repetition": self.repetition, "reason": self.reason}


def estimate_json(estimate: Estimate) -> dict[str, Any]:
    """An exploration's estimate as its summary writes it: ``{value, std, spread, n}`` (``spread``
    null for one repetition)."""
    return {"value": estimate.value, "std": estimate.std, "spread": estimate.spread, "n": estimate.n}


def _estimate(data: dict[str, Any]) -> Estimate:
    return Estimate(data["value"], data["std"], data["n"], data.get("spread"))


@dataclass(frozen=True, kw_only=True)
class ExploreSummary(RunSummary):
    """``pushcli explore`` (docs/summaries.md#explore): ``failure`` only written when an action
    failed, ``estimates_file`` only when one was written."""

    estimates: dict[str, Estimate]  # the parameters measured, by name
    truth: dict[str, float]  # the simulated object's, by the same names
    repetitions: int
    retried: tuple[FailedAction, ...]
    warnings: tuple[str, ...]
    force_noise_n: float
    object_moved_max_m: float | None
    stop_reason: str
    failure: FailedAction | None = None
    estimates_file: str | None = None
    COMMAND: ClassVar[str] = "explore"
    READERS: ClassVar[dict[str, Callable[[Any], Any]]] = {
        "estimates": lambda found: {k: _estimate(e) for k, e in found.items()},
        "retried": lambda tried: tuple(FailedAction(**r) for r in tried),
        "warnings": tuple,
        "failure": lambda failure: FailedAction(**failure),
    }

    def _body(self) -> dict[str, Any]:
        # The failure comes before success: the run's result names it first.
        out: dict[str, Any] = {} if self.failure is None else {"failure": self.failure.to_json()}
        out.update(super()._body())
        out.update(
            estimates={k: estimate_json(e) for k, e in self.estimates.items()},
            truth=dict(self.truth),
            repetitions=self.repetitions,
            retried=[r.to_json() for r in self.retried],
            warnings=list(self.warnings),
            force_noise_n=self.force_noise_n,
            object_moved_max_m=self.object_moved_max_m,
            stop_reason=self.stop_reason,
        )
        if self.estimates_file is not None:
            out["estimates_file"] = self.estimates_file
        return out


@dataclass(frozen=True, kw_only=True)
class ReplaySummary(RunSummary):
    """``pushcli replay`` of one log (docs/summaries.md#replay)."""

    source: str  # the log replayed
    predictor: str
    camera_rate_hz: float | None
    open_loop: bool
    contact: str
    metrics: PredictMetrics
    camera_poses: int
    predicted_final: FinalSpread | None = None  # with --spread only
    COMMAND: ClassVar[str] = "replay"
    READERS: ClassVar[dict[str, Callable[[Any], Any]]] = {
        "metrics": lambda m: PredictMetrics(**m),
        "predicted_final": FinalSpread.from_json,
    }

    def _header(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "predictor": self.predictor,
            "camera_rate_hz": self.camera_rate_hz,
            "open_loop": self.open_loop,
            "contact": self.contact,
        }

    def _body(self) -> dict[str, Any]:
        out = {**super()._body(), "metrics": self.metrics.as_dict(), "camera_poses": self.camera_poses}
        return out if self.predicted_final is None else {**out, "predicted_final": self.predicted_final.to_json()}


@dataclass(frozen=True)
class ErrorQuantiles:
    """Open-loop final errors over a fit's pushes (docs/summaries.md#fit): median and 90th percentile."""

    position_median_m: float
    angle_median_rad: float
    position_p90_m: float
    angle_p90_rad: float


@dataclass(frozen=True)
class FinalErrors:
    """A fit's open-loop final errors with the nominal and with the fitted parameters."""

    nominal: ErrorQuantiles
    fit: ErrorQuantiles


@dataclass(frozen=True, kw_only=True)
class FitSummary(RunSummary):
    """``pushcli fit`` (docs/summaries.md#fit); ``belief`` only written with ``-o``."""

    pushes: int
    fitted: tuple[str, ...]
    contact: str
    estimates: dict[str, Estimate]  # by the names of an estimates file
    rms_position_m: float
    rms_angle_rad: float
    evaluations: int
    final_error: FinalErrors
    variation: VariationSummary | None = None  # with at least two pushes
    belief: str | None = None
    COMMAND: ClassVar[str] = "fit"
    READERS: ClassVar[dict[str, Callable[[Any], Any]]] = {
        "fitted": tuple,
        "estimates": lambda found: {k: _estimate(e) for k, e in found.items()},
        "final_error": lambda q: FinalErrors(ErrorQuantiles(**q["nominal"]), ErrorQuantiles(**q["fit"])),
        "variation": VariationSummary.from_json,
    }

    def _body(self) -> dict[str, Any]:
        q = self.final_error
        out = {
            **super()._body(),
            "pushes": self.pushes,
            "fitted": list(self.fitted),
            "contact": self.contact,
            "estimates": {k: {"value": e.value, "std": e.std, "n": e.n} for k, e in self.estimates.items()},
            "rms_position_m": self.rms_position_m,
            "rms_angle_rad": self.rms_angle_rad,
            "evaluations": self.evaluations,
            "final_error": {"nominal": vars(q.nominal).copy(), "fit": vars(q.fit).copy()},
        }
        if self.variation is not None:
            out["variation"] = self.variation.to_json()
        if self.belief is not None:
            out["belief"] = self.belief
        return out


@dataclass(frozen=True)
class OutlineCheck:
    """An imported push's probe centre against the object's outline grown by the probe radius
    (docs/summaries.md#import-mcube-one-file)."""

    deepest_depth_m: float
    deepest_time_s: float
    median_distance_m: float | None
    closest_gap_m: float | None
    poses: int
    pushing_poses: int


@dataclass(frozen=True, kw_only=True)
class ImportSummary(RunSummary):
    """``pushcli import mcube`` of one push file (docs/summaries.md#import-mcube-one-file). Its checks
    come before the times: they are known before the log is written."""

    source: str
    meta: dict[str, str | float]  # the conditions the file's name gives, by their letters
    repairs: dict[str, int]  # samples dropped, per stream and kind
    force: str
    force_check: dict[str, float | None]  # the evidence for ``force``, as the reader gives it
    outline: OutlineCheck
    notes: tuple[str, ...]
    fingertip_samples: int = 0
    object_poses: int = 0
    camera_poses: int = 0
    COMMAND: ClassVar[str] = "import"
    READERS: ClassVar[dict[str, Callable[[Any], Any]]] = {"outline": lambda o: OutlineCheck(**o), "notes": tuple}

    def _header(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "meta": dict(self.meta),
            "repairs": dict(self.repairs),
            "force": self.force,
            "force_check": dict(self.force_check),
            "outline": vars(self.outline).copy(),
            "notes": list(self.notes),
        }

    def _body(self) -> dict[str, Any]:
        counts = {"fingertip_samples": self.fingertip_samples, "object_poses": self.object_poses}
        return {**super()._body(), **counts, "camera_poses": self.camera_poses}


@dataclass(frozen=True, kw_only=True)
class SweepSummary(RunSummary):
    """``pushcli sweep`` (docs/summaries.md#sweep)."""

    trials: int
    completed: int
    failed: int
    pending: int
    results: str  # the results table
    folder: str
    aggregates: Group  # over every recorded trial (docs/summaries.md#a-groups-statistics)
    COMMAND: ClassVar[str] = "sweep"
    READERS: ClassVar[dict[str, Callable[[Any], Any]]] = {"aggregates": group_from_data}

    def _body(self) -> dict[str, Any]:
        counts = {"trials": self.trials, "completed": self.completed, "failed": self.failed, "pending": self.pending}
        return {
            **super()._body(),
            **counts,
            "results": self.results,
            "folder": self.folder,
            "aggregates": aggregates_data(self.aggregates),
        }


@dataclass(frozen=True)
class Refused:
    """An input a command of many refused (docs/summaries.md#a-refused-input); ``bad_input`` (replay
    only) tells bad input (exit 2) from a replay that failed at run time (exit 1)."""

    command: str
    source: str
    error: str
    bad_input: bool | None = None

    def to_json(self) -> dict[str, Any]:
        """The line's JSON object."""
        out: dict[str, Any] = {"command": self.command, "source": self.source, "error": self.error}
        if self.bad_input is not None:
            out["bad_input"] = self.bad_input
        return out


@dataclass(frozen=True)
class ReplayTotals:
    """``pushcli replay`` of several logs: the aggregate line (docs/summaries.md#replay-several-logs)."""

    logs: int
    replayed: int
    refused: int
    metrics: dict[str, dict[str, float | None]]  # per metric name: median and p90

    def to_json(self) -> dict[str, Any]:
        """The ``aggregate`` object."""
        return {"logs": self.logs, "replayed": self.replayed, "refused": self.refused, "metrics": self.metrics}


#: Each command's summary class, by its ``command``.
SUMMARIES: dict[str, type[RunSummary]] = {
    c.COMMAND: c
    for c in (
        SimulateSummary,
        PredictSummary,
        PushSummary,
        ExploreSummary,
        ReplaySummary,
        FitSummary,
        ImportSummary,
        SweepSummary,
    )
}


def summary_from_json(data: dict[str, Any]) -> RunSummary:
    """A run's summary read back from its JSON object (a log's ``/summary``): the class of its
    ``command``, or :class:`StoppedSummary` for a run that stopped early (it has an ``error``).

    Raises
    ------
    ValueError
        For an object that is no command's summary.
    """
    if "error" in data and "sim_time_s" in data:
        return StoppedSummary.from_json(data)
    kind = SUMMARIES.get(str(data.get("command")))
    if kind is None:
        raise ValueError(f"not a run's summary: command {data.get('command')!r}")
    try:
        return kind.from_json(data)
    except (KeyError, TypeError) as exc:
        raise ValueError(f"not a {kind.COMMAND} summary: {exc}") from None
