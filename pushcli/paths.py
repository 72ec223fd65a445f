"""Paths as a log records them: a log travels (to another folder, another machine), so it holds no
absolute path of the machine it was written on.

A path the user gave relative stays as given; an absolute one becomes relative to the working
folder when it lies inside it, else its file name. A log's ``/summary`` names its own file so, and
so does the ``--json`` summary, which is the same object.
"""

from __future__ import annotations

from pathlib import Path


def portable(path: Path | str) -> str:
    """``path`` as a log records it: as given if relative; if absolute, relative to the working
    folder when inside it, else the file name alone."""
    given = Path(path)
    if not given.is_absolute():
        return str(path)
    try:
        return str(given.relative_to(Path.cwd()))
    except ValueError:
        return given.name


def portable_text(text: str) -> str:
    """A text that may name paths (``a.mcap, /tmp/b.mcap``: comma-separated), each absolute one made
    :func:`portable`; any other text is left alone."""
    parts = text.split(",")
    if not any(Path(part.strip()).is_absolute() for part in parts):
        return text
    return ",".join(_portable_part(part) for part in parts)


def _portable_part(part: str) -> str:
    stripped = part.strip()
    if not Path(stripped).is_absolute():
        return part
    return part[: len(part) - len(part.lstrip())] + portable(stripped)
