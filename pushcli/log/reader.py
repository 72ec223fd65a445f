"""Read pushcli logs: what a log holds (topics, counts, rates, duration, config) and its streams.

Records are read in file order with the stream reader, so a finished file, an unfinished
``.part`` and a damaged file are read the same way: up to the end, or up to the damage.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from mcap.reader import make_reader
from mcap.records import Channel, Footer, Message, Metadata
from mcap.stream_reader import StreamReader

from pushcli import topics
from pushcli.errors import InputError
from pushcli.log.schemas import LOG_FORMAT, PUSHCLI_SCHEMAS, TOPICS
from pushcli.streams import NS

MAGIC = b"\x89MCAP0\r\n"


class LogReadError(InputError):
    """A file is not a readable pushcli log."""


@dataclass
class LogInfo:
    """What a log holds."""

    path: Path
    finished: bool
    counts: dict[str, int] = field(default_factory=dict)
    start: int = 0  # ns
    end: int = 0  # ns
    metadata: dict[str, str] = field(default_factory=dict)
    problem: str = ""  # for an unfinished file: where and why reading stopped

    @property
    def duration(self) -> float:
        """Seconds between the first and the last message."""
        return (self.end - self.start) / NS


def _check_file(path: Path) -> None:
    try:
        with open(path, "rb") as f:
            head = f.read(len(MAGIC))
    except FileNotFoundError:
        raise LogReadError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise LogReadError(f"{path}: is a folder, not a log") from None
    except OSError as exc:
        raise LogReadError(f"{path}: cannot read ({exc.strerror})") from None
    if head != MAGIC:
        what = "empty" if not head else "not an MCAP file"
        raise LogReadError(f"{path}: {what}; pushcli logs are MCAP files (.mcap)")


def _checked(info: LogInfo) -> LogInfo:
    if "version" not in info.metadata:
        raise LogReadError(f"{info.path}: an MCAP file, but not a pushcli log (no 'pushcli' metadata)")
    found = int(info.metadata.get("format", "0") or 0)
    if found > LOG_FORMAT:
        raise LogReadError(
            f"{info.path}: written by pushcli {info.metadata['version']} in log format {found}; "
            f"this pushcli reads format {LOG_FORMAT} and older: upgrade pushcli"
        )
    return info


def read_info(path: Path) -> LogInfo:
    """Summarise a log: from its index when finished, by reading it through otherwise.

    Raises
    ------
    LogReadError
        For a missing, empty or non-MCAP file, or an MCAP file pushcli did not write.
    """
    _check_file(path)
    try:
        info = _from_index(path)
    except Exception:  # a damaged index or summary: read the records themselves instead
        info = None
    return _checked(info if info is not None else _scan(path))


def _from_index(path: Path) -> LogInfo | None:
    """The summary section's statistics and metadata, or None for a file without them."""
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            return None
        stats = summary.statistics
        topics = {cid: ch.topic for cid, ch in summary.channels.items()}
        info = LogInfo(path, True, start=stats.message_start_time, end=stats.message_end_time)
        info.counts = {topics[cid]: n for cid, n in stats.channel_message_counts.items()}
        for record in reader.iter_metadata():
            if record.name == "pushcli":
                info.metadata = dict(record.metadata)
        return info


@dataclass
class _Records:
    """A log read record by record in file order: topics, messages, metadata, and where it stopped."""

    topics: dict[int, str] = field(default_factory=dict)
    messages: list[tuple[str, int, bytes]] = field(default_factory=list)  # topic, log time, data
    metadata: dict[str, str] = field(default_factory=dict)
    complete: bool = False  # reached the footer
    problem: str = ""  # the damage that stopped the reading, if any


def _read_records(path: Path) -> _Records:
    """Read every record up to the end, or up to the first damage (kept: what came before it)."""
    found = _Records()
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, skip_magic=False, emit_chunks=False).records:
                if isinstance(record, Channel):
                    found.topics[record.id] = record.topic
                elif isinstance(record, Message) and record.channel_id in found.topics:
                    found.messages.append((found.topics[record.channel_id], record.log_time, record.data))
                elif isinstance(record, Metadata) and record.name == "pushcli":
                    found.metadata = dict(record.metadata)
                elif isinstance(record, Footer):
                    found.complete = True
        except Exception as exc:  # any parse failure marks the damage: keep what came before it
            found.problem = f"{type(exc).__name__}: {exc}"
    if not found.complete and not found.problem:
        found.problem = "the file ends before its summary (the run did not finish writing it)"
    return found


def _scan(path: Path) -> LogInfo:
    """Summarise a log that has no usable index by reading it through."""
    found = _read_records(path)
    info = LogInfo(path, False, metadata=found.metadata, problem=found.problem)
    info.counts = dict(Counter(topic for topic, _, _ in found.messages))
    if found.messages:
        times = [t for _, t, _ in found.messages]
        info.start, info.end = min(times), max(times)
    return info


@dataclass
class LogData:
    """A log's decoded messages, by topic, sorted by time, and how much of the file was read."""

    path: Path
    metadata: dict[str, str]
    messages: dict[str, list[dict[str, Any]]]
    complete: bool  # read to a proper end (False: unfinished or damaged, salvaged up to there)
    problem: str = ""  # what stopped the reading early

    def column(self, topic: str, *fields: str) -> np.ndarray:
        """The named fields of a topic's messages as an array, shape (n, len(fields)).

        Raises
        ------
        LogReadError
            For a message without a number in one of the fields (a damaged log).
        """
        try:
            rows = [[m[f] for f in fields] for m in self.messages.get(topic, [])]
            return np.asarray(rows, dtype=float).reshape(-1, len(fields))
        except (KeyError, TypeError, ValueError):
            wanted = ", ".join(fields)
            raise LogReadError(f"{self.path}: a {topic} message without numbers {wanted} (a damaged log)") from None

    def table(self, topic: str) -> np.ndarray:
        """A topic's messages as a table: a numpy structured array, one row per message in time
        order, named columns, time first (docs/log.md#tables).

        ``t`` is the message's time in integer ns (``int64``; on ``/events`` its ``timestamp``), then
        the message's fields in the schema's order: numbers as ``float64``, lists as sub-arrays
        (``q`` and ``qd`` of ``/arm/joints``, ``covariance``'s 9), text as a string column
        (``phase`` of ``/control/command``; ``level`` and ``message`` of ``/events``). A number a
        message leaves out (an optional field) is NaN, a text "".

        Raises
        ------
        LogReadError
            For a topic that is not a table (``/tf``, ``/scene``, ``/summary``), one that is not a
            pushcli topic, or a message without a number in one of its fields (a damaged log).
        """
        messages = self.messages.get(topic, [])
        if topic == topics.EVENTS:
            return self._events_table()
        name = TOPICS.get(topic)
        if name is None or name not in PUSHCLI_SCHEMAS or name == "pushcli.Summary":
            tables = ", ".join(t for t, n in TOPICS.items() if n in PUSHCLI_SCHEMAS and n != "pushcli.Summary")
            raise LogReadError(f"{topic} is not a table; these are: {tables}, {topics.EVENTS}")
        properties = PUSHCLI_SCHEMAS[name]["properties"]
        columns: list[tuple[Any, ...]] = []
        for field_name, prop in properties.items():
            kind = prop["type"]
            if field_name == "t":
                columns.append(("t", np.int64))
            elif kind == "number":
                columns.append((field_name, np.float64))
            elif kind == "string":
                longest = max((len(str(m.get(field_name, ""))) for m in messages), default=0)
                columns.append((field_name, f"U{max(longest, 1)}"))
            else:  # a list of numbers: as long as the schema says, or as the messages have it
                size = prop.get("minItems") or (len(messages[0].get(field_name, [])) if messages else 0)
                columns.append((field_name, np.float64, (size,)))
        dtype = np.dtype(columns)
        try:
            rows = [tuple(_cell(m, c) for c in columns) for m in messages]
            return np.array(rows, dtype=dtype)
        except (KeyError, TypeError, ValueError):
            raise LogReadError(
                f"{self.path}: a {topic} message without numbers in its fields (a damaged log)"
            ) from None

    def _events_table(self) -> np.ndarray:
        messages = self.messages.get(topics.EVENTS, [])
        longest = max((len(str(m.get("message", ""))) for m in messages), default=0)
        dtype = np.dtype([("t", np.int64), ("level", np.int64), ("message", f"U{max(longest, 1)}")])
        try:
            rows = [
                (m["timestamp"]["sec"] * NS + m["timestamp"]["nsec"], m.get("level", 0), m.get("message", ""))
                for m in messages
            ]
            return np.array(rows, dtype=dtype)
        except (KeyError, TypeError, ValueError):
            raise LogReadError(
                f"{self.path}: an {topics.EVENTS} message without its timestamp (a damaged log)"
            ) from None

    def summary(self) -> dict[str, Any] | None:
        """The run's ``/summary``, if it got that far."""
        found = self.messages.get(topics.SUMMARY)
        return found[-1] if found else None


def _cell(message: dict[str, Any], column: tuple[Any, ...]) -> Any:
    """A message's value for a table's column (a field it leaves out: NaN, or "" for text)."""
    name, kind = column[0], column[1]
    if name == "t":
        return message["t"]
    value = message.get(name)
    listed = len(column) == 3
    if value is None:
        if listed:
            raise KeyError(name)
        return "" if isinstance(kind, str) else math.nan
    if listed and len(value) != column[2][0]:
        raise ValueError(name)
    return value


def read_log(path: Path) -> LogData:
    """Decode every message of a log (JSON, once), salvaging what precedes any damage.

    Raises
    ------
    LogReadError
        For a missing, empty or non-MCAP file, or an MCAP file pushcli did not write.
    """
    _check_file(path)
    found = _read_records(path)
    _checked(LogInfo(path, found.complete, metadata=found.metadata))
    by_topic: dict[str, list[tuple[int, dict[str, Any]]]] = {}
    problem = found.problem if not found.complete else ""
    try:
        for topic, t, data in found.messages:
            by_topic.setdefault(topic, []).append((t, json.loads(data)))
    except ValueError as exc:  # a damaged message: keep those before it
        problem = f"a message that is not JSON ({exc})"
    messages = {topic: [m for _, m in sorted(items, key=lambda item: item[0])] for topic, items in by_topic.items()}
    return LogData(path, found.metadata, messages, found.complete and not problem, problem)
