"""Config files: the user's main interface (objects, robots, trials, sweeps).

This package is the only place that imports pydantic and yaml. The rest of pushcli consumes the
frozen dataclasses of :mod:`pushcli.config.types`; load them with :func:`load` (any kind, told
from its keys) or :func:`load_object`, :func:`load_robot`, :func:`load_trial`,
:func:`load_sweep`, and apply ``--set`` overrides parsed by :func:`parse_override`. The loader
is imported on first use so that ``pushcli.config.types`` stays light.
"""

from __future__ import annotations

from typing import Any

_LAZY = {
    "load": "files",
    "load_object": "loader",
    "load_robot": "loader",
    "load_trial": "loader",
    "load_trial_text": "loader",
    "load_sweep": "sweeps",
    "load_estimates": "loader",
    "estimates_text": "estimates",
    "detect_kind": "loader",
    "parse_override": "overrides",
    "make_override": "overrides",
    "Override": "overrides",
}

__all__ = sorted(_LAZY)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"pushcli.config.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'pushcli.config' has no attribute {name!r}")
