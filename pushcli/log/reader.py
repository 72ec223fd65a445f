"""Read pushcli logs: what a log holds (topics, counts, rates, duration, config)."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Metadata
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
    with open(path, "rb") as f:
        try:
            reader = make_reader(f)
            summary = reader.get_summary()
        except (McapError, ValueError, EOFError):
            summary = None
        if summary is not None and summary.statistics is not None:
            stats = summary.statistics
            topics = {cid: ch.topic for cid, ch in summary.channels.items()}
            info = LogInfo(path, True, start=stats.message_start_time, end=stats.message_end_time)
            info.counts = {topics[cid]: n for cid, n in stats.channel_message_counts.items()}
            for record in reader.iter_metadata():
                if record.name == "pushcli":
                    info.metadata = dict(record.metadata)
            return _checked(info)
    return _checked(_scan(path))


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
        except (McapError, ValueError, EOFError, OSError):
            pass  # the damaged tail: keep what came before it
    info.counts = dict(counts)
    if times:
        info.start, info.end = min(times), max(times)
    return info
