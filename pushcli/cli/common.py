"""What every command shares: the typer app, its option types, messages, warnings, errors, exit
codes and ``--json`` output.

Exit codes (docs/commands.md#exit-codes): 0 done; 1 runtime failure; 2 bad input (one line per problem, no
traceback); 130 interrupted; 143 terminated. Warnings (a config value outside its plausible range)
go to stderr, each once, and leave the exit code alone. ``--json`` prints JSON Lines: every object
on one line; a command of many inputs prints one per input, then its aggregate (key ``aggregate``).
"""

from __future__ import annotations

import json
import os
import signal
import sys
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn

import typer

from pushcli import __version__

if TYPE_CHECKING:
    from pushcli.config.overrides import Override
    from pushcli.config.types import TrialSpec
    from pushcli.runner.commands import Command, TrialSummary


PANEL_CONFIG = "Configs and the model"
PANEL_RUN = "Run trials in the simulator"
PANEL_LOGS = "Logs"

app = typer.Typer(
    name="pushcli",
    help=(
        "Effect-aware robot pushing after Ruiz-Ugalde, Cheng and Beetz, [i]Fast Adaptation for "
        "Effect-aware Pushing[/i]: the paper's sliding model, in a simulated world of YAML configs."
    ),
    rich_markup_mode="rich",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)
import_app = typer.Typer(help="Convert recorded pushes from other formats to pushcli logs.", no_args_is_help=True)
app.add_typer(import_app, name="import", rich_help_panel=PANEL_LOGS)

SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="KEY.PATH=VALUE",
        help="Override a config value before validation (value parsed as YAML; list indices allowed). Repeatable.",
    ),
]
JsonOption = Annotated[
    bool,
    typer.Option("--json", help="Print JSON on stdout, one object per line (JSON Lines); human output goes to stderr."),
]
SeedOption = Annotated[
    int | None, typer.Option("--seed", help="Seed of the run's random draws (default: the trial's seed).")
]
OutOption = Annotated[
    Path | None, typer.Option("--out", "-o", help="Log file (default logs/<trial>-<timestamp>.mcap).", metavar="LOG")
]


def say(message: str) -> None:
    """A line of human output (stderr: stdout is for ``--json``)."""
    print(message, file=sys.stderr)


def json_line(payload: Any) -> str:
    """One object as a line of JSON Lines: compact, no line breaks."""
    return json.dumps(payload, separators=(",", ":"))


def emit_json(payload: Any, json_out: bool) -> None:
    """``--json``: the command's JSON object on stdout, on one line."""
    if json_out:
        print(json_line(payload), flush=True)


def emit_json_lines(items: list[dict[str, Any]], aggregate: dict[str, Any] | None, json_out: bool) -> None:
    """``--json`` of a command of many inputs: one line per input, then ``aggregate`` (under the key
    ``aggregate``, beside the command's name) on a line of its own."""
    if json_out:
        for item in items:
            print(json_line(item))
        if aggregate is not None:
            command = items[0].get("command") if items else None
            print(json_line({"command": command, "aggregate": aggregate}), flush=True)


def fail(message: str, code: int) -> NoReturn:
    """Say what went wrong (``error:`` unless it is bad input) and exit with ``code``."""
    for line in message.splitlines() or [""]:
        say(f"error: {line}" if code != 2 else line)
    raise typer.Exit(code)


class _Terminated(BaseException):
    """SIGTERM, raised where the run is so that its log gets finished on the way out."""


def _on_sigterm(signum: int, frame: object) -> None:
    raise _Terminated


@contextmanager
def errors(run: bool = False) -> Iterator[None]:
    """Turn pushcli's exceptions into one-line messages and exit codes (docs/commands.md#exit-codes).

    ``run``: the command runs a trial or a sweep, whose log must be finished however it ends: a
    SIGTERM then raises where the run is (exit 143), as Ctrl-C does (exit 130).
    """
    from pushcli.errors import InputError, PushcliError

    if run:
        signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        with shown_warnings():
            yield
    except typer.Exit:
        raise
    except InputError as exc:
        fail(str(exc), 2)
    except PushcliError as exc:
        fail(str(exc), 1)
    except KeyboardInterrupt:
        say("interrupted")
        raise typer.Exit(130) from None
    except _Terminated:
        say("terminated")
        raise typer.Exit(143) from None
    except Exception as exc:
        if os.environ.get("PUSHCLI_DEBUG"):
            raise
        fail(f"internal error: {type(exc).__name__}: {exc} (set PUSHCLI_DEBUG=1 for a traceback)", 1)


@contextmanager
def shown_warnings() -> Iterator[None]:
    """pushcli's warnings on stderr as they come, each text once (a sweep loads its base trial once
    per sample, and each time it would warn again)."""
    from pushcli.errors import PushcliWarning

    seen: set[str] = set()
    with warnings.catch_warnings():
        warnings.simplefilter("always", PushcliWarning)
        others = warnings.showwarning

        def show(message: Warning | str, category: type[Warning], *where: Any, **more: Any) -> None:
            if not issubclass(category, PushcliWarning):
                others(message, category, *where, **more)
            elif str(message) not in seen:
                seen.add(str(message))
                say(str(message))

        warnings.showwarning = show
        yield


def recorded_warnings(caught: list[warnings.WarningMessage]) -> list[str]:
    """The texts of the pushcli warnings ``warnings.catch_warnings(record=True)`` caught, each once
    (any other warning caught is shown as it would have been)."""
    from pushcli.errors import PushcliWarning

    texts = []
    for w in caught:
        if issubclass(w.category, PushcliWarning):
            texts.append(str(w.message))
        else:  # not ours: shown as it would have been
            warnings.showwarning(w.message, w.category, w.filename, w.lineno, w.file, w.line)
    return list(dict.fromkeys(texts))


def overrides(values: list[str] | None) -> list[Override]:
    """The ``--set`` options, parsed."""
    from pushcli.config import parse_override

    return [parse_override(text) for text in values or []]


def run_trial_file(
    command: Command,
    trial_file: Path,
    set_: list[str] | None,
    out: Path | None,
    seed: int | None,
    estimates_out: Path | None = None,
    spread: int | None = None,
) -> tuple[TrialSpec, TrialSummary]:
    """Load a trial (with --set), pick its log path (-o or the default) and seed (--seed or the
    trial's), and run ``command`` on it as ``pushcli.run`` does (one code path); return the trial and
    the run's summary (``spread``: predict's draws)."""
    from pushcli.api import load_trial
    from pushcli.runner.commands import run_command
    from pushcli.runner.simulate import default_log_path

    trial = load_trial(trial_file, set_ or None)
    path = out or default_log_path(trial)
    run_seed = trial.seed if seed is None else seed
    return trial, run_command(command, trial, path, run_seed, estimates_out=estimates_out, spread=spread)


def _version(value: bool) -> None:
    if value:
        print(f"pushcli {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """Effect-aware robot pushing (Ruiz-Ugalde, Cheng, Beetz): model, configs and tools."""
