"""Read a pushcli log back in tests: every message decoded, by topic."""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path
from typing import Any

from mcap.reader import make_reader


def messages(path: Path) -> dict[str, list[tuple[int, int, dict[str, Any]]]]:
    """Topic -> [(log_time, publish_time, decoded JSON)] in file order."""
    out: dict[str, list[tuple[int, int, dict[str, Any]]]] = defaultdict(list)
    with open(path, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(log_time_order=False):
            out[channel.topic].append((message.log_time, message.publish_time, json.loads(message.data)))
    return dict(out)


def schemas(path: Path) -> dict[str, tuple[str, str, dict[str, Any]]]:
    """Topic -> (schema name, schema encoding, schema)."""
    out = {}
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
        assert summary is not None
        for channel in summary.channels.values():
            schema = summary.schemas[channel.schema_id]
            out[channel.topic] = (schema.name, schema.encoding, json.loads(schema.data))
            assert channel.message_encoding == "json"
    return out
