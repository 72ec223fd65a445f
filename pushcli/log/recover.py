"""Turn a log cut short (a crash, a kill, a full disk) into a finished, indexed MCAP file."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mcap.records import Attachment, Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

from pushcli.log.reader import LogReadError, _check_file
from pushcli.streams import NS


@dataclass(frozen=True)
class Recovered:
    """What a recovery kept."""

    path: Path
    messages: int
    start: int  # ns
    end: int  # ns
    problem: str  # where reading stopped, if it stopped early

    @property
    def span(self) -> float:
        """Seconds of log time kept."""
        return (self.end - self.start) / NS if self.messages else 0.0


def default_output(path: Path) -> Path:
    """``run.mcap`` for ``run.mcap.part``; ``run.recovered.mcap`` otherwise."""
    if path.name.endswith(".mcap.part"):
        return path.with_name(path.name.removesuffix(".part"))
    return path.with_name(path.name.removesuffix(".mcap") + ".recovered.mcap")


def recover(path: Path, out: Path | None = None) -> Recovered:
    """Copy every record that can be read, in file order, into a new finished file.

    Raises
    ------
    LogReadError
        When the input is not an MCAP file, or the output would overwrite the input.
    """
    _check_file(path)
    target = out or default_output(path)
    if target.resolve() == path.resolve():
        raise LogReadError(f"{target}: the output would overwrite the log being recovered; choose another with -o")
    schemas: dict[int, int] = {}
    channels: dict[int, int] = {}
    count, start, end, problem = 0, 0, 0, ""
    with open(path, "rb") as source, open(target, "wb") as sink:
        writer = Writer(sink, compression=CompressionType.LZ4)
        writer.start(profile="pushcli", library="pushcli recover")
        try:
            for record in StreamReader(source, skip_magic=False, emit_chunks=False).records:
                if isinstance(record, Schema) and record.id not in schemas:
                    schemas[record.id] = writer.register_schema(record.name, record.encoding, record.data)
                elif isinstance(record, Channel) and record.id not in channels and record.schema_id in schemas:
                    channels[record.id] = writer.register_channel(
                        record.topic, record.message_encoding, schemas[record.schema_id], dict(record.metadata)
                    )
                elif isinstance(record, Message) and record.channel_id in channels:
                    writer.add_message(channels[record.channel_id], record.log_time, record.data, record.publish_time)
                    start = record.log_time if count == 0 else min(start, record.log_time)
                    end = max(end, record.log_time)
                    count += 1
                elif isinstance(record, Metadata):
                    writer.add_metadata(record.name, dict(record.metadata))
                elif isinstance(record, Attachment):
                    writer.add_attachment(
                        record.create_time, record.log_time, record.name, record.media_type, record.data
                    )
        except Exception as exc:  # any parse failure marks the damage: keep what came before it
            problem = f"{type(exc).__name__}: {exc}"
        writer.finish()  # type: ignore[no-untyped-call]
    return Recovered(target, count, start, end, problem)
