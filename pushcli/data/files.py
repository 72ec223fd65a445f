"""Find push files (files, folders, zip archives) and load their three streams (JSON or HDF5).

A source is a file's :class:`~pathlib.Path`, or ``(archive, member)`` for a member of a zip
archive (the MIT push dataset ships per-shape zips of its files). Formats are told from the
content, not the name: HDF5 by its signature, anything else must parse as JSON. h5py is
imported only for an HDF5 file.
"""

from __future__ import annotations

import io
import json
import zipfile
from collections.abc import Sequence
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np

from pushcli.errors import InputError

STREAMS = ("tip_pose", "ft_wrench", "object_pose")
#: Names a folder or an archive is searched for.
SUFFIXES = (".json", ".h5", ".hdf5")
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"

Source = Path | tuple[Path, str]


def label(source: Source) -> str:
    """How a source reads in messages: ``path`` or ``archive.zip:member``."""
    return f"{source[0]}:{source[1]}" if isinstance(source, tuple) else str(source)


def stem(source: Source) -> str:
    """The push's name: its file name without the suffix (a member's own file name)."""
    name = PurePosixPath(source[1]).name if isinstance(source, tuple) else source.name
    for suffix in (*SUFFIXES, ".zip"):
        if name.lower().endswith(suffix):
            return name[: -len(suffix)]
    return name


def _is_push(name: str) -> bool:
    return name.lower().endswith(SUFFIXES) and not PurePosixPath(name).name.startswith(".")


def _members(archive: Path) -> list[Source]:
    try:
        with zipfile.ZipFile(archive) as zf:
            names = sorted(info.filename for info in zf.infolist() if not info.is_dir())
    except (OSError, zipfile.BadZipFile) as exc:
        raise InputError(f"{archive}: not a readable zip archive ({exc})") from None
    return [(archive, name) for name in names if _is_push(name) and "__MACOSX/" not in name]


def find_pushes(paths: Sequence[Path]) -> list[Source]:
    """The pushes that files, folders and zip archives hold, in the order given.

    Parameters
    ----------
    paths : sequence of Path
        A file is taken as it is (whatever its name: reading it tells what it is); a folder is
        searched recursively, sorted, for ``*.json``, ``*.h5``, ``*.hdf5`` and ``*.zip``; a
        ``*.zip`` archive gives its members with those names, sorted.

    Returns
    -------
    list
        Paths, and ``(archive, member)`` pairs for members of zip archives; no repeats.

    Raises
    ------
    InputError
        For a path that does not exist, an unreadable archive, or a folder or archive with no push.
    """
    found: list[Source] = []
    for path in paths:
        if path.is_dir():
            inside = sorted(p for p in path.rglob("*") if p.is_file() and (_is_push(p.name) or p.suffix == ".zip"))
            sources = [m for p in inside for m in (_members(p) if p.suffix.lower() == ".zip" else [p])]
        elif path.is_file():
            sources = _members(path) if path.suffix.lower() == ".zip" else [path]
        else:
            raise InputError(f"{path}: no such file or folder")
        if not sources:
            raise InputError(f"{path}: no push files in it (*.json, *.h5, *.hdf5, or zip archives of them)")
        found += [s for s in sources if s not in found]
    return found


def _read_bytes(source: Source) -> bytes:
    try:
        if isinstance(source, tuple):
            with zipfile.ZipFile(source[0]) as zf:
                return zf.read(source[1])
        return source.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{label(source)}: no such file") from None
    except KeyError:
        raise InputError(f"{label(source)}: no such member in the archive") from None
    except (OSError, zipfile.BadZipFile) as exc:
        raise InputError(f"{label(source)}: cannot be read ({exc})") from None


def _is_hdf5(data: bytes) -> bool:
    """HDF5's signature sits at offset 0 or, after a user block, at 512, 1024, 2048, ..."""
    offset = 0
    while offset + len(HDF5_SIGNATURE) <= len(data):
        if data[offset : offset + len(HDF5_SIGNATURE)] == HDF5_SIGNATURE:
            return True
        offset = 512 if offset == 0 else 2 * offset
    return False


def _foreign(where: str, found: str) -> InputError:
    return InputError(f"{where}: not an MIT push dataset file: needs {', '.join(STREAMS)} (found {found or 'nothing'})")


def _load_hdf5(data: bytes, where: str) -> dict[str, Any]:
    try:
        import h5py
    except ImportError:
        raise InputError(f"{where}: reading HDF5 files needs h5py: pip install 'pushcli[data]'") from None
    try:
        with h5py.File(io.BytesIO(data), "r") as h5:
            if any(key not in h5 for key in STREAMS):
                raise _foreign(where, ", ".join(sorted(h5.keys())))
            streams: dict[str, Any] = {}
            for key in STREAMS:
                node = h5[key]
                if not isinstance(node, h5py.Dataset):
                    raise InputError(f"{where}: {key} must be a dataset of [t, a, b, c] rows, found a group")
                streams[key] = np.asarray(node[()])
            return streams
    except OSError as exc:
        raise InputError(f"{where}: not a readable HDF5 file ({exc})") from None


def load_streams(source: Source) -> dict[str, Any]:
    """The three streams of a push file, unchecked: lists of rows (JSON) or arrays (HDF5).

    Raises
    ------
    InputError
        For a missing or unreadable file, a file that is neither JSON nor HDF5, one that lacks a
        stream (another dataset's file), or HDF5 without h5py installed.
    """
    where = label(source)
    data = _read_bytes(source)
    if _is_hdf5(data):
        streams = _load_hdf5(data, where)
    else:
        try:
            streams = json.loads(data.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise InputError(f"{where}: not a JSON or HDF5 file ({exc})") from None
    if not isinstance(streams, dict):
        raise _foreign(where, f"a {type(streams).__name__}")
    if any(key not in streams for key in STREAMS):
        raise _foreign(where, ", ".join(sorted(map(str, streams))))
    return streams


def rows(values: Any, key: str, where: str) -> np.ndarray:
    """Check one stream's rows: at least two, four finite numbers each; return them as floats.

    Raises
    ------
    InputError
        Naming the stream, the first bad row and what is wrong with it.
    """
    if isinstance(values, np.ndarray):
        if values.ndim != 2 or values.shape[1] != 4 or values.dtype.kind not in "iuf":
            raise InputError(
                f"{where}: {key} must be rows of four numbers [t, a, b, c], got {values.dtype} {values.shape}"
            )
        array = values.astype(float)
    else:
        if not isinstance(values, list):
            raise InputError(f"{where}: {key} must be a list of [t, a, b, c] rows, got a {type(values).__name__}")
        for i, row in enumerate(values):
            if not (isinstance(row, list) and len(row) == 4 and all(type(v) in (int, float) for v in row)):
                text = json.dumps(row)[:60] if isinstance(row, list | int | float | str | None) else type(row).__name__
                raise InputError(f"{where}: {key}[{i}] must be four numbers [t, a, b, c], got {text}")
        array = np.asarray(values, dtype=float).reshape(-1, 4)
    if len(array) < 2:
        raise InputError(f"{where}: {key} must have at least two [t, a, b, c] rows, got {len(array)}")
    finite = np.isfinite(array).all(axis=1)
    if not finite.all():
        raise InputError(f"{where}: {key}[{int(np.flatnonzero(~finite)[0])}] is not a finite number")
    return array
