"""A sweep's folder: ``sweep.json`` (what the sweep is) and ``results.csv`` (one row per trial).

The table is appended to, one line per finished trial, each line flushed and fsynced before the
next; a line that a kill cut short is the only way the file can be damaged, and readers drop such a
torn last line (it has no newline). When a new column appears (the first trial that reports a
metric) and when a run ends, the table is rewritten whole, sorted by trial id, into a temporary
file that then replaces it (``os.replace``). So after Ctrl-C, SIGTERM or a kill the table holds
each finished trial exactly once, and ``--resume`` runs the rest.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from pushcli.errors import InputError
from pushcli.summaries import RunSummary

RESULTS = "results.csv"
SWEEP = "sweep.json"
#: Summary keys that have their own column, or say nothing per trial.
OWN_COLUMNS = ("command", "trial", "seed", "log", "success", "error")
TRAILING = ("success", "log")


def cell(value: Any) -> str:
    """A value as table text: numbers exactly (shortest round trip), lists and mappings as JSON."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    if isinstance(value, int | str):
        return " / ".join(str(value).splitlines())
    return json.dumps(value, separators=(", ", ": "))


def flatten(summary: RunSummary) -> dict[str, Any]:
    """A trial's summary (docs/summaries.md#keys-of-every-run) as flat columns: ``metrics`` by their own names, other
    mappings as ``key.sub``; the keys with their own column left out. (By the JSON object's keys: the
    table's columns are its names, whichever command made it.)"""
    flat: dict[str, Any] = {}

    def put(prefix: str, value: Any) -> None:
        if isinstance(value, dict):
            for key, sub in value.items():
                put(f"{prefix}.{key}" if prefix else str(key), sub)
        else:
            flat[prefix] = value

    for key, value in summary.to_json().items():
        if key in OWN_COLUMNS:
            continue
        put("" if key == "metrics" else key, value)
    return flat


def _fsync_dir(folder: Path) -> None:
    with contextlib.suppress(OSError):  # not every file system lets a folder be opened
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def write_atomic(path: Path, text: str) -> None:
    """Write a file so that readers see the old or the new content, never a part."""
    temp = path.with_name(path.name + ".tmp")
    with open(temp, "w", encoding="utf-8", newline="") as file:
        file.write(text)
        file.flush()
        os.fsync(file.fileno())
    os.replace(temp, path)
    _fsync_dir(path.parent)


def read_rows(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    """Read a results table: its header and rows, without a torn last line; the first row of an id wins.

    Raises
    ------
    InputError
        When the file is not a results table (no ``id`` column).
    """
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return [], []
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the results table ({exc})") from None
    if not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]  # a line cut short by a kill
    lines = list(csv.reader(io.StringIO(text, newline="")))
    if not lines:
        return [], []
    header = lines[0]
    if "id" not in header:
        raise InputError(f"{path}: not a sweep's results table (no id column)")
    rows: dict[str, dict[str, str]] = {}
    for line in lines[1:]:
        if len(line) == len(header):
            row = dict(zip(header, line, strict=True))
            rows.setdefault(row["id"], row)
    return header, list(rows.values())


class ResultsTable:
    """``DIR/results.csv``: one row per finished trial (see the module's description).

    Parameters
    ----------
    path : Path
        The table.
    leading : list of str
        The first columns: ``id``, the varied keys, ``seed``, ``status``, ``error``. Summary columns
        follow in the order they first appear, then ``success`` and ``log``.
    """

    def __init__(self, path: Path, leading: list[str]) -> None:
        self.path = path
        header, rows = read_rows(path)
        self.columns = list(leading)
        for name in header:
            if name not in self.columns and name not in TRAILING:
                self.columns.append(name)
        self.rows: dict[int, dict[str, str]] = {int(row["id"]): row for row in rows if row["id"].isdigit()}
        self.rewrite()

    @property
    def header(self) -> list[str]:
        """Every column, in order."""
        return [*self.columns, *TRAILING]

    def add(self, row: dict[str, Any]) -> None:
        """Record one finished trial (its ``id`` not yet in the table): appended and fsynced, or
        the table rewritten whole when the row brings a new column."""
        text = {name: cell(value) for name, value in row.items()}
        trial_id = int(text["id"])
        assert trial_id not in self.rows, f"trial {trial_id} is recorded already"
        self.rows[trial_id] = text
        new = [name for name in text if name not in self.columns and name not in TRAILING]
        if new:
            self.columns += new
            self.rewrite()
            return
        line = io.StringIO(newline="")
        csv.writer(line, lineterminator="\n").writerow([text.get(name, "") for name in self.header])
        with open(self.path, "a", encoding="utf-8", newline="") as file:
            file.write(line.getvalue())
            file.flush()
            os.fsync(file.fileno())

    def rewrite(self) -> None:
        """Write the whole table, sorted by id, atomically."""
        out = io.StringIO(newline="")
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(self.header)
        for trial_id in sorted(self.rows):
            writer.writerow([self.rows[trial_id].get(name, "") for name in self.header])
        write_atomic(self.path, out.getvalue())

    def count(self, status: str) -> int:
        """Rows with this status (``ok`` or ``failed``)."""
        return sum(1 for row in self.rows.values() if row.get("status") == status)


def read_sweep_info(folder: Path) -> dict[str, Any]:
    """``DIR/sweep.json``, or an empty mapping when there is none.

    Raises
    ------
    InputError
        When it exists but is not a sweep's description.
    """
    path = folder / SWEEP
    if not path.exists():
        return {}
    try:
        info = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"{path}: not a sweep's description ({exc})") from None
    if not isinstance(info, dict) or "fingerprint" not in info:
        raise InputError(f"{path}: not a sweep's description (no fingerprint)")
    return info


def write_sweep_info(folder: Path, info: dict[str, Any]) -> None:
    """Write ``DIR/sweep.json`` atomically."""
    write_atomic(folder / SWEEP, json.dumps(info, indent=2) + "\n")


def leading_columns(varied: Iterable[str]) -> list[str]:
    """``id``, the varied columns, ``seed``, ``status``, ``error``."""
    return ["id", *varied, "seed", "status", "error"]
