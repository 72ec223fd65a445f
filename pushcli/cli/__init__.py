"""The ``pushcli`` command line: thin wrappers over the package, and the only typer importer.

- :mod:`~pushcli.cli.common`: the typer app, shared options, messages and the exit codes (docs/commands.md#exit-codes);
- :mod:`~pushcli.cli.configs`: ``validate``, ``model``;
- :mod:`~pushcli.cli.runs`: ``simulate``, ``predict``, ``push``, ``sweep``, ``explore``;
- :mod:`~pushcli.cli.gym`: ``gym record``;
- :mod:`~pushcli.cli.logs`: ``replay``, ``import mcube``, ``fit``, ``info``, ``analyze``, ``recover``,
  ``plot``, ``report``;
- :mod:`~pushcli.cli.render`: how each command shows its results (lines and tables on stderr).

Heavy modules (numpy, pydantic, pymunk, mcap, matplotlib, rich) are imported inside the commands,
so ``pushcli --help`` starts fast.
"""

from __future__ import annotations

import importlib
import inspect

from pushcli.cli.common import app, import_app
from pushcli.cli.gym import gym_app

# Importing a command module registers its commands; the help lists the panels in this order.
for _module in ("configs", "runs", "gym", "logs"):
    importlib.import_module(f"pushcli.cli.{_module}")

__all__ = ["app", "main"]


def _unwrap(doc: str | None) -> str | None:
    """A docstring's paragraphs as single lines: the help wraps them to the terminal (in rich markup
    mode a newline in the text would otherwise stay a line break)."""
    if doc is None:
        return None
    paragraphs = inspect.cleandoc(doc).split("\n\n")
    return "\n\n".join(" ".join(line.strip() for line in p.splitlines()) for p in paragraphs)


for _typer in (app, import_app, gym_app):
    for _command in _typer.registered_commands:
        if _command.callback is not None:
            _command.callback.__doc__ = _unwrap(_command.callback.__doc__)


def main() -> None:
    """Entry point of the ``pushcli`` console script."""
    app()
