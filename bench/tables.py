"""A benchmark's tables: printed as they are measured, and written to ``bench/results/NAME.md``.

README shows these files between markers (``<!-- bench/results/NAME.md -->`` ... ``<!-- end -->``),
copied in by ``bench/readme.py`` (``make readme``); ``tests/test_readme.py`` fails where README
and a results file disagree. Each file says which command measured it, at which commit, when and
on what machine, so a number in README can always be traced to the run that printed it.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import time
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"


def _git(*args: str) -> str:
    try:
        out = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return ""
    return out.stdout.strip()


def commit() -> str:
    """The code measured: the commit, with ``+changes`` when pushcli/ or bench/ differ from it."""
    rev = _git("rev-parse", "--short=7", "HEAD") or "unknown"
    dirty = _git("status", "--porcelain", "--", "pushcli", "bench", "pyproject.toml", ":!bench/results")
    return rev + ("+changes" if dirty else "")


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _versions(names: Sequence[str]) -> str:
    found = []
    for name in names:
        try:
            found.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            continue
    return ", ".join(found)


def cell(text: object) -> str:
    """A table cell: a pipe would end it."""
    return str(text).replace("|", "\\|")


class Tables:
    """The tables of one benchmark run, in the order measured.

    Parameters
    ----------
    name : str
        The results file's name (``bench/results/NAME.md``).
    command : str
        How a user runs this benchmark (``make bench-real``), named in the file.
    """

    def __init__(self, name: str, command: str) -> None:
        self.name = name
        self.command = command
        self.started = time.perf_counter()
        self.commit = commit()  # the code as the run starts: a commit made while it runs is not what it measured
        self._parts: list[str] = []

    def table(self, header: Sequence[str], rows: Sequence[Sequence[object]], title: str = "") -> None:
        """Add (and print) a markdown table; ``title`` is a line above it."""
        lines = [f"{title}", ""] if title else []
        lines.append("| " + " | ".join(cell(h) for h in header) + " |")
        lines.append("|" + "---|" * len(header))
        lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
        self._add("\n".join(lines))

    def text(self, paragraph: str) -> None:
        """Add (and print) a paragraph: what a table's columns mean, or a console transcript."""
        self._add(paragraph.rstrip())

    def _add(self, block: str) -> None:
        self._parts.append(block)
        print("\n" + block, flush=True)

    def write(self, path: Path | None = None) -> Path:
        """Write the file: a provenance line, then the tables. Returns its path."""
        minutes = (time.perf_counter() - self.started) / 60.0
        provenance = (
            f"Measured by `{self.command}` at commit {self.commit} on {time.strftime('%Y-%m-%d')} "
            f"({_cpu()}, {os.cpu_count()} cores; Python {platform.python_version()}, "
            f"{_versions(('numpy', 'scipy', 'pymunk'))}; {minutes:.0f} min)."
        )
        target = path or RESULTS / f"{self.name}.md"
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text("\n\n".join([provenance, *self._parts]) + "\n")
        print(f"\nwrote {target}", file=sys.stderr)
        return target
