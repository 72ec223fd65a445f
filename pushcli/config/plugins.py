"""A trial's plug-ins: ``package.module:Class`` named by ``program``, ``controller.law`` and
``predictor.type`` (docs/plugins.md), found where the trial names them and loaded.

Loading a class imports the user's module (``importlib``); when it is not importable as it is, the
folder of the config file that names it is put on ``sys.path`` and the import tried again, so a
``my_law.py`` beside its trial YAML works, in a sweep's worker processes too (the folder travels
with the trial). A failure is a :class:`~pushcli.errors.ConfigError` at the key's file and line.
"""

from __future__ import annotations

import importlib
import re
import sys
from pathlib import Path

from pushcli.config.document import Document, Key, format_key
from pushcli.config.types import LAWS, PREDICTORS, PluginSpec, TrialSpec
from pushcli.errors import ConfigError, ConfigIssue

#: ``package.module:Class``: dotted identifiers, one colon, a class name.
REF = re.compile(r"^[A-Za-z_]\w*(\.[A-Za-z_]\w*)*:[A-Za-z_]\w*$")


def named(trial: TrialSpec) -> list[tuple[Key, str]]:
    """The plug-ins a trial names: (key, ``package.module:Class``), built-in names left out."""
    found: list[tuple[Key, str]] = []
    if trial.program is not None:
        found.append((("program",), trial.program))
    if trial.controller.law not in LAWS:
        found.append((("controller", "law"), trial.controller.law))
    if trial.predictor.type not in PREDICTORS:
        found.append((("predictor", "type"), trial.predictor.type))
    return found


def plugins_of(trial: TrialSpec, doc: Document) -> tuple[PluginSpec, ...]:
    """Each plug-in ``trial`` names, with where ``doc`` names it and the folder of that file."""
    specs = []
    for key, ref in named(trial):
        issue, origin = doc.issue(key, ""), doc.origin(key)
        folders = [origin.base_dir]
        if trial.source is not None and trial.source.parent not in folders:
            folders.append(trial.source.parent)
        specs.append(PluginSpec(issue.key or format_key(key), ref, issue.where, tuple(folders)))
    return tuple(specs)


def check_names(trial: TrialSpec) -> list[tuple[Key, str]]:
    """Problems of the plug-in keys' form: ``package.module:Class`` or a built-in's name, and no
    ``program`` for exploration (its estimates come from the built-in explorer's record)."""
    problems: list[tuple[Key, str]] = []
    builtin: dict[Key, tuple[str, ...]] = {
        ("controller", "law"): LAWS,
        ("predictor", "type"): PREDICTORS,
        ("program",): (),
    }
    for key, ref in named(trial):
        if not REF.match(ref):
            names = " or ".join(builtin[key]) if builtin[key] else ""
            expected = f"{names} or package.module:Class" if names else "package.module:Class"
            problems.append((key, f"expected {expected}, got {ref!r}"))
    if trial.program is not None and trial.task == "explore":
        problems.append(
            (
                ("program",),
                "an explore trial runs the built-in explorer (its estimates are the explorer's); "
                "a program runs a predict or push trial",
            )
        )
    return problems


def plugin(trial: TrialSpec, key: str, ref: str) -> PluginSpec:
    """The trial's plug-in at ``key`` (dotted), or, for a trial made in Python, one found beside its
    file (or the working folder)."""
    for spec in trial.plugins:
        if spec.key == key and spec.ref == ref:
            return spec
    folder = trial.source.parent if trial.source is not None else Path.cwd()
    return PluginSpec(key, ref, str(trial.source) if trial.source is not None else trial.name, (folder,))


def load_class(spec: PluginSpec) -> type:
    """Import ``spec``'s module (again with its folder on ``sys.path`` if it is not importable as it
    is) and return its class.

    Raises
    ------
    ConfigError
        At ``spec.where``: the module cannot be imported, or has no such class.
    """
    module_name, _, class_name = spec.ref.partition(":")

    def fail(message: str) -> ConfigError:
        return ConfigError([ConfigIssue(spec.where, spec.key, message)])

    try:
        module = _import(module_name, spec.folders)
    except Exception as exc:  # the user's module may raise anything while it is imported
        text = " ".join(str(exc).split())
        raise fail(f"cannot import module '{module_name}' (named by {spec.key}:): {text}") from None
    found = getattr(module, class_name, None)
    if not isinstance(found, type):
        raise fail(f"module '{module_name}' has no class '{class_name}'")
    return found


def _import(name: str, folders: tuple[Path, ...]) -> object:
    """``importlib.import_module(name)``, again with each of ``folders`` on ``sys.path`` in turn
    while the module itself (not one it imports) is not found."""
    top = name.split(".")[0]
    for folder in (None, *folders):
        if folder is not None:
            if str(folder) in sys.path:
                continue
            sys.path.append(str(folder))  # kept: the module may import its neighbours later
            importlib.invalidate_caches()
        try:
            return importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name is None or exc.name.split(".")[0] != top:
                raise  # a module the user's module imports is missing
            missing = exc
    raise missing


def check_imports(trial: TrialSpec) -> list[ConfigIssue]:
    """Each plug-in of ``trial`` that cannot be loaded, at its key."""
    issues: list[ConfigIssue] = []
    for spec in trial.plugins:
        try:
            load_class(spec)
        except ConfigError as exc:
            issues += exc.issues
    return issues
