"""Load any config file, its kind told from its keys: objects, robots, trials and estimates by the
loader (:mod:`pushcli.config.loader`), sweeps by :mod:`pushcli.config.sweeps` (whose checks load
trials with the loader)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from pushcli.config.loader import Kind, read_document, validate_document
from pushcli.config.overrides import Override
from pushcli.config.sweeps import sweep_of
from pushcli.config.types import ConfigSpec


def load(path: Path | str, overrides: Iterable[Override] = (), expect: Kind | None = None) -> ConfigSpec:
    """Load, check and build any config file; its kind is told from its keys.

    Parameters
    ----------
    path : Path or str
        The YAML file.
    overrides : iterable of Override
        Applied in order before validation (``--set``).
    expect : str, optional
        Require this kind (``object``, ``robot``, ``trial``, ``sweep``, ``estimates``).

    Raises
    ------
    ConfigError
        With every problem found, each at its file, line, column and key.
    """
    kind, doc, early = read_document(path, overrides, expect)
    source = Path(path).resolve()
    if kind == "sweep":
        return sweep_of(doc, source)  # a sweep includes no file (its base is checked as a trial)
    return validate_document(kind, doc, source, early)
