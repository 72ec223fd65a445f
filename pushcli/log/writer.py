"""Write a run's MCAP log: JSON messages with JSON-schema schemas, metadata, attachments.

The file is written as ``NAME.mcap.part``, flushed (chunk finished, stream flushed) every
second of simulated time so that a crash loses at most that much, and finished and renamed to
``NAME.mcap`` when the run ends, however it ends.
"""

from __future__ import annotations

import json
from pathlib import Path
from types import TracebackType
from typing import Any

from mcap.writer import CompressionType, Writer

from pushcli import __version__
from pushcli.errors import LogWriteError
from pushcli.log.schemas import LOG_FORMAT, PROFILE, TOPICS, schema
from pushcli.streams import NS


def part_path(path: Path) -> Path:
    """Where a log is written until it is finished: ``NAME.mcap.part``."""
    return path.with_name(path.name + ".part")


class LogWriter:
    """An MCAP log being written.

    Parameters
    ----------
    path : Path
        Final file name (``.mcap``); the parent folder is created.
    command : str
        The pushcli command that runs (metadata).
    seed : int
        The run's seed (metadata).
    config_yaml : str
        The resolved config (metadata and attachment ``config.yaml``).
    flush_every : int
        Simulated time between flushes (ns).
    """

    def __init__(self, path: Path, command: str, seed: int, config_yaml: str, flush_every: int = NS) -> None:
        self.path = path
        self.part = part_path(path)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._file = open(self.part, "wb")  # noqa: SIM115 - closed in close()
        except OSError as exc:
            raise LogWriteError(f"cannot write the log {self.part}: {exc.strerror}") from None
        self._writer = Writer(self._file, compression=CompressionType.LZ4)  # fast enough to write at 120 Hz
        self._writer.start(profile=PROFILE, library=f"pushcli {__version__}")
        self._channels: dict[str, int] = {}
        self._schemas: dict[str, int] = {}
        self._flush_every = flush_every
        self._next_flush = flush_every
        self._closed = False
        meta = {
            "version": __version__,
            "format": str(LOG_FORMAT),
            "command": command,
            "seed": str(seed),
            "config": config_yaml,
        }
        self._writer.add_metadata("pushcli", meta)
        self._writer.add_attachment(0, 0, "config.yaml", "application/yaml", config_yaml.encode())
        for topic in TOPICS:
            self._channel(topic)
        self._file.flush()

    def _channel(self, topic: str) -> int:
        if topic not in self._channels:
            name = TOPICS[topic]
            if name not in self._schemas:
                data = json.dumps(schema(name)).encode()
                self._schemas[name] = self._writer.register_schema(name, "jsonschema", data)
            self._channels[topic] = self._writer.register_channel(topic, "json", self._schemas[name])
        return self._channels[topic]

    def write(self, topic: str, t: int, message: dict[str, Any]) -> None:
        """Add a message; ``t`` (ns) is its log and publish time (and its own ``t``/``timestamp``)."""
        self.write_json(topic, t, json.dumps(message, separators=(",", ":"), allow_nan=False))

    def write_json(self, topic: str, t: int, text: str) -> None:
        """Add a message already encoded as JSON text (see :func:`write`)."""
        self._writer.add_message(self._channels[topic], log_time=t, data=text.encode(), publish_time=t)
        if t >= self._next_flush:
            self.flush()
            self._next_flush = (t // self._flush_every + 1) * self._flush_every

    def flush(self) -> None:
        """Finish the chunk in progress and push everything to the file."""
        self._writer.flush()  # type: ignore[no-untyped-call]

    def close(self) -> Path:
        """Finish the file (summary and index) and rename it to its final name; return that."""
        if not self._closed:
            self._closed = True
            try:
                self._writer.finish()  # type: ignore[no-untyped-call]
            finally:
                self._file.close()
            self.part.replace(self.path)
        return self.path

    def __enter__(self) -> LogWriter:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, traceback: TracebackType | None
    ) -> None:
        self.close()
