"""Exceptions raised by pushcli.

Every error pushcli raises on purpose derives from :class:`PushcliError`, and each subclass also
derives from the builtin it refines (``ConfigError`` is a ``ValueError``), so callers can catch
either. Only the command line (``pushcli.cli``) turns them into exit codes: bad input (a
:class:`InputError`) exits 2, anything else 1. Input that is usable but looks wrong gives a
:class:`PushcliWarning` (Python's ``warnings``), which the command line prints and exits 0.
"""

from __future__ import annotations

from dataclasses import dataclass


class PushcliError(Exception):
    """Base class of every error pushcli raises deliberately."""


class InputError(PushcliError, ValueError):
    """The user's input (arguments, a config, a file) is unusable; the message says why."""


class GeometryError(InputError):
    """A shape, point or array argument does not fit the geometry it is used with."""


@dataclass(frozen=True)
class ConfigIssue:
    """One problem found in a config.

    Parameters
    ----------
    where : str
        ``file:line:col`` of the offending YAML node (1-based), or the ``--set`` text that put
        the value there.
    key : str
        Dotted key path inside that file (``friction.table.kinetic``); empty for the whole file.
    message : str
        What is wrong, with the expected and the received value.
    """

    where: str
    key: str
    message: str

    def __str__(self) -> str:
        return f"{self.where}: {self.key}: {self.message}" if self.key else f"{self.where}: {self.message}"


class ConfigError(InputError):
    """A config file (or an override) failed to parse or validate.

    Parameters
    ----------
    issues : list of ConfigIssue
        Every problem found, in file order; ``str(error)`` gives one line per issue.
    """

    def __init__(self, issues: list[ConfigIssue]) -> None:
        self.issues = list(issues)
        super().__init__("\n".join(str(issue) for issue in self.issues))


class PushcliWarning(UserWarning):
    """Base class of the warnings pushcli gives: the input is usable but looks wrong."""


class ConfigWarning(PushcliWarning):
    """A config value outside the range plausible for a tabletop push (:mod:`pushcli.config.plausible`).

    Parameters
    ----------
    issue : ConfigIssue
        Where the value is and what looks wrong; ``str(warning)`` is ``file:line:col: warning:
        key: message``.
    """

    def __init__(self, issue: ConfigIssue) -> None:
        super().__init__(issue)
        self.issue = issue

    def __str__(self) -> str:
        issue = self.issue
        return f"{issue.where}: warning: {issue.key + ': ' if issue.key else ''}{issue.message}"


class LogWriteError(PushcliError, OSError):
    """A log file cannot be created or written."""


class SimulationError(PushcliError, RuntimeError):
    """The simulation diverged (non-finite state, object off the table, finger sunk into it)."""


class EstimationError(PushcliError, RuntimeError):
    """An exploration action did not give the data an estimate needs; the message says which and why."""
