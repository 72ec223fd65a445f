"""Read pushcli logs: what a log holds (topics, counts, rates, duration, config) and its streams.

Records are read in file order with the stream reader, so a finished file, an unfinished
``.part`` and a damaged file are read the same way: up to the end, or up to the damage.
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from mcap.reader import make_reader
from mcap.records import Channel, Footer, Message, Metadata
from mcap.stream_reader import StreamReader

from pushcli.errors import InputError
from pushcli.log.schemas import LOG_FORMAT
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


def _scan(path: Path) -> LogInfo:
    """Read an unfinished log record by record, up to its end or the first damage."""
    info = LogInfo(path, False)
    topics: dict[int, str] = {}
    counts: Counter[str] = Counter()
    times: list[int] = []
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, skip_magic=False, emit_chunks=False).records:
                if isinstance(record, Channel):
                    topics[record.id] = record.topic
                elif isinstance(record, Message):
                    counts[topics.get(record.channel_id, "?")] += 1
                    times.append(record.log_time)
                elif isinstance(record, Metadata) and record.name == "pushcli":
                    info.metadata = dict(record.metadata)
        except Exception as exc:  # any parse failure marks the damage: keep what came before it
            info.problem = f"read up to damage ({type(exc).__name__}: {exc})"
        else:
            info.problem = "read to its end; it has no summary (the run did not finish it)"
    info.counts = dict(counts)
    if times:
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
        """The named fields of a topic's messages as an array, shape (n, len(fields))."""
        rows = [[m[f] for f in fields] for m in self.messages.get(topic, [])]
        return np.asarray(rows, dtype=float).reshape(-1, len(fields))

    def summary(self) -> dict[str, Any] | None:
        """The run's ``/summary``, if it got that far."""
        found = self.messages.get("/summary")
        return found[-1] if found else None


def read_log(path: Path) -> LogData:
    """Decode every message of a log (JSON, once), salvaging what precedes any damage.

    Raises
    ------
    LogReadError
        For a missing, empty or non-MCAP file, or an MCAP file pushcli did not write.
    """
    _check_file(path)
    topics: dict[int, str] = {}
    found: dict[str, list[tuple[int, dict[str, Any]]]] = {}
    metadata: dict[str, str] = {}
    complete, problem = False, ""
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, skip_magic=False, emit_chunks=False).records:
                if isinstance(record, Channel):
                    topics[record.id] = record.topic
                elif isinstance(record, Message):
                    topic = topics.get(record.channel_id)
                    if topic is not None:
                        found.setdefault(topic, []).append((record.log_time, json.loads(record.data)))
                elif isinstance(record, Metadata) and record.name == "pushcli":
                    metadata = dict(record.metadata)
                elif isinstance(record, Footer):
                    complete = True
        except Exception as exc:  # any parse failure marks the damage: keep what came before it
            problem = f"{type(exc).__name__}: {exc}"
    _checked(LogInfo(path, complete, metadata=metadata))
    messages = {topic: [m for _, m in sorted(items, key=lambda item: item[0])] for topic, items in found.items()}
    if not complete and not problem:
        problem = "the file ends before its summary (the run did not finish writing it)"
    return LogData(path, metadata, messages, complete, problem)
