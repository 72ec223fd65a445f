"""Load configs: read YAML, graft included files, apply overrides, validate, build dataclasses.

Every problem becomes a :class:`~pushcli.errors.ConfigIssue` that names the file, line and
column of the offending value and its dotted key, so ``pushcli validate`` can print them all.
They are reported together: an include that is missing, the schema's errors of the rest, and the
checks of what did validate (a trial's object and robot when the trial itself does not). Values
outside their plausible range (:mod:`pushcli.config.plausible`) are warned of
(:class:`~pushcli.errors.ConfigWarning`), also beside errors.
"""

from __future__ import annotations

import dataclasses
import typing
import warnings
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any, Literal, TypeVar

from pydantic import BaseModel, ValidationError

from pushcli.config import build, plugins
from pushcli.config.checks import Problems, check_estimates, check_object, check_robot, check_trial
from pushcli.config.document import Document, Key, Origin, display_path, dump_yaml, parse_yaml, read_yaml
from pushcli.config.overrides import Override, apply_override
from pushcli.config.plausible import plausible_estimates, plausible_object, plausible_robot, plausible_trial
from pushcli.config.schema import EstimatesConfig, ObjectConfig, RobotConfig, SweepConfig, TrialConfig
from pushcli.config.schema_errors import located
from pushcli.config.types import (
    ConfigSpec,
    EstimatesSpec,
    ObjectSpec,
    RobotSpec,
    TrialSpec,
)
from pushcli.errors import ConfigError, ConfigIssue, ConfigWarning
from pushcli.paths import portable_text

Kind = Literal["object", "robot", "trial", "sweep", "estimates"]
SCHEMAS: dict[Kind, type[BaseModel]] = {
    "object": ObjectConfig,
    "robot": RobotConfig,
    "trial": TrialConfig,
    "sweep": SweepConfig,
    "estimates": EstimatesConfig,
}
#: Keys of a trial that may name another config file, and the kind that file must be.
INCLUDES: dict[str, Kind] = {"object": "object", "robot": "robot"}
T = TypeVar("T", bound=BaseModel)
#: Problems found before validation, each with the key it leaves unusable (where the schema's own
#: error would only repeat it).
Early = list[tuple[Key, ConfigIssue]]


def detect_kind(data: Any) -> Kind | None:
    """Tell a config's kind from its keys: ``task`` trial, ``vary``/``base`` sweep, ``arm`` robot, ``shape`` object."""
    if not isinstance(data, dict):
        return None
    kinds = (("task", "trial"), ("vary", "sweep"), ("base", "sweep"), ("estimates", "estimates"), ("arm", "robot"))
    for key, kind in (*kinds, ("shape", "object")):
        if key in data:
            return typing.cast(Kind, kind)
    return None


def _kind_or_fail(doc: Document, expect: Kind | None) -> Kind:
    if not isinstance(doc.data, dict):
        got = "empty" if doc.data is None else f"a {type(doc.data).__name__}"
        raise ConfigError([doc.issue((), f"a config must be a mapping of keys, this file is {got}")])
    kind = detect_kind(doc.data)
    if kind is None:
        raise ConfigError(
            [
                doc.issue(
                    (),
                    "cannot tell what config this is: a trial has 'task', a sweep 'base' and 'vary', "
                    "a robot 'arm', an object 'shape', an estimates file 'estimates'",
                )
            ]
        )
    if expect is not None and kind != expect:
        raise ConfigError([doc.issue((), f"this is {_a(kind)} config, expected {_a(expect)} config")])
    return kind


def _a(kind: str) -> str:
    return f"an {kind}" if kind[0] in "aeiou" else f"a {kind}"


def _resolve(doc: Document, key: Key) -> Path:
    value = doc.get(key)
    path = Path(value).expanduser()
    return path if path.is_absolute() else (doc.origin(key).base_dir / path).resolve()


def _expand_includes(doc: Document, early: Early) -> None:
    """Replace ``object:`` and ``robot:`` paths by the files they name (each reported once)."""
    for key, kind in INCLUDES.items():
        if not isinstance(doc.get((key,)), str) or any(found == (key,) for found, _ in early):
            continue
        path = _resolve(doc, (key,))
        if not path.is_file():
            early.append(((key,), doc.issue((key,), f"no {kind} config at {display_path(path)}")))
            continue
        try:
            included = read_yaml(path, root=(key,))
        except ConfigError as exc:  # unreadable, or a syntax error: reported with the trial's problems
            early += [((key,), issue) for issue in exc.issues]
            continue
        found = detect_kind(included.data)
        if found != kind:
            what = _a(found) + " config" if found else "not a recognisable config"
            early.append(((key,), doc.issue((key,), f"{display_path(path)} is {what}, expected {_a(kind)} config")))
            continue
        doc.graft((key,), included)


def _resolve_paths(doc: Document, kind: Kind, issues: list[ConfigIssue]) -> None:
    """Make file paths absolute (relative to the file that wrote them) and check they exist."""
    if kind == "trial" and isinstance(doc.get(("belief",)), str) and doc.get(("belief",)) != "nominal":
        path = _resolve(doc, ("belief",))
        if not path.is_file():
            issues.append(doc.issue(("belief",), f"no estimates file at {display_path(path)} (or use 'nominal')"))
        doc.data["belief"] = str(path)
    if kind == "sweep" and isinstance(doc.get(("base",)), str):
        path = _resolve(doc, ("base",))
        if not path.is_file():
            issues.append(doc.issue(("base",), f"no trial config at {display_path(path)}"))
        doc.data["base"] = str(path)


# --- pydantic errors to located issues ------------------------------------------------------


def _validate(doc: Document, schema: type[T], early: Sequence[tuple[Key, ConfigIssue]] = ()) -> tuple[T | None, Early]:
    """The document checked against ``schema``: the model, or None and the errors in file order
    (but those under a key of an ``early`` problem, which already said what is wrong there)."""
    try:
        return schema.model_validate(doc.data), []
    except ValidationError as exc:
        blocked = [key for key, _ in early]
        found = located(doc, schema, exc)
        return None, [(key, issue) for key, issue in found if not any(key[: len(b)] == b for b in blocked)]


#: A trial's parts checked on their own when the trial does not validate: key, schema, builder,
#: checks, plausible ranges.
PARTS: tuple[
    tuple[str, type[BaseModel], Callable[[Any], Any], Callable[..., Problems], Callable[..., Problems]], ...
] = (
    ("object", ObjectConfig, build.object_spec, check_object, plausible_object),
    ("robot", RobotConfig, build.robot_spec, check_robot, plausible_robot),
)


def _parts(doc: Document, bad: list[Key], warn: bool) -> list[ConfigIssue]:
    """The checks (and warnings) of a trial's object and robot that validated, the trial failing."""
    issues: list[ConfigIssue] = []
    for name, schema, make, check, plausible in PARTS:
        data = doc.get((name,))
        if not isinstance(data, dict) or any(key[:1] == (name,) for key in bad):
            continue
        try:
            spec = make(schema.model_validate(data))
        except ValidationError:  # not reached: the trial's validation found nothing here
            continue
        problems = check(spec, (name,))
        issues += [doc.issue(key, message) for key, message in problems]
        if warn:
            _warn(doc, plausible(spec, (name,)), problems)
    return issues


def _warn(doc: Document, doubts: Problems, problems: Problems) -> None:
    """Warn of each value outside its plausible range, at its file, line and key (but those the
    ``problems`` found wrong: an error says it)."""
    wrong = {key for key, _ in problems}
    for key, message in doubts:
        if key not in wrong:
            warnings.warn(ConfigWarning(doc.issue(key, message)), stacklevel=4)


# --- the pipeline ---------------------------------------------------------------------------


def load_document(
    path: Path | str, overrides: Iterable[Override] = (), expect: Kind | None = None
) -> tuple[Kind, Document]:
    """Read a config file, graft its includes and apply overrides (not yet validated).

    Raises
    ------
    ConfigError
        For an unreadable file, a syntax error, an unknown kind, a missing include or an
        override that cannot be placed.
    """
    kind, doc, early = read_document(path, overrides, expect)
    if early:
        raise ConfigError([issue for _, issue in early])
    return kind, doc


def read_document(
    path: Path | str, overrides: Iterable[Override] = (), expect: Kind | None = None
) -> tuple[Kind, Document, Early]:
    """:func:`load_document`, the problems of its includes returned (to report with the rest).

    Raises
    ------
    ConfigError
        For an unreadable file, a syntax error, an unknown kind or an override that cannot be placed.
    """
    doc = read_yaml(Path(path))
    kind = _kind_or_fail(doc, expect)
    early: Early = []
    if kind == "trial":
        _expand_includes(doc, early)
    for override in overrides:
        apply_override(doc, override)
        if kind == "trial":
            _expand_includes(doc, early)
    return kind, doc, early


def _checked(kind: Kind, doc: Document, early: Early, warn: bool) -> tuple[BaseModel | None, list[ConfigIssue]]:
    """Paths resolved and the schema checked: the model (None if it failed) and every problem so far,
    with the checks of a failing trial's parts that validated."""
    issues = [issue for _, issue in early]
    _resolve_paths(doc, kind, issues)
    config, found = _validate(doc, SCHEMAS[kind], early)
    issues += [issue for _, issue in found]
    if config is None and kind == "trial":
        issues += _parts(doc, [key for key, _ in (*early, *found)], warn)
    return config, issues


def validated(kind: Kind, doc: Document, early: Sequence[tuple[Key, ConfigIssue]] = ()) -> BaseModel:
    """A loaded document's paths resolved and its keys and values checked against its kind's schema.

    Raises
    ------
    ConfigError
        With one located issue per problem found.
    """
    config, issues = _checked(kind, doc, list(early), warn=True)
    if issues or config is None:
        raise ConfigError(issues)
    return config


def validate_document(
    kind: Kind,
    doc: Document,
    source: Path | None = None,
    early: Sequence[tuple[Key, ConfigIssue]] = (),
    warn: bool = True,
) -> ConfigSpec:
    """Validate a loaded document (any kind but a sweep: :mod:`pushcli.config.sweeps`) and build its
    frozen dataclass. ``early``: the problems :func:`read_document` found; ``warn``: warn of values
    outside their plausible range.

    Raises
    ------
    ConfigError
        With one located issue per problem found.
    """
    config, issues = _checked(kind, doc, list(early), warn)
    if config is None:
        raise ConfigError(issues)
    spec: ConfigSpec
    if kind == "object":
        spec = build.object_spec(config)
        problems, doubts = check_object(spec), plausible_object(spec)
    elif kind == "robot":
        spec = build.robot_spec(config)
        problems, doubts = check_robot(spec), plausible_robot(spec)
    elif kind == "estimates":
        spec = build.estimates_spec(config, source)
        problems, doubts = check_estimates(spec), plausible_estimates(spec)
    else:
        assert kind == "trial", f"a {kind} is validated by its own module"
        spec = build.trial_spec(config, source, "")
        problems, doubts = check_trial(spec) + plugins.check_names(spec), plausible_trial(spec)
    if warn:
        _warn(doc, doubts, problems)
    if issues or problems:
        raise ConfigError([*issues, *(doc.issue(key, message) for key, message in problems)])
    if isinstance(spec, TrialSpec):
        spec = dataclasses.replace(spec, plugins=plugins.plugins_of(spec, doc))
        # A user's file imports its plug-ins now; a log's config (warn False) when a stack is built
        # from it: replaying or scoring a log needs no program that ran in it.
        found = plugins.check_imports(spec) if warn else []
        if found:
            raise ConfigError(found)
        spec = _as_recorded(spec, config, doc)
    return spec


def _as_recorded(spec: TrialSpec, config: Any, doc: Document) -> TrialSpec:
    """The trial with its belief's estimates (from the file it names, or as given inline) and the
    resolved config a log records: object, robot and estimates inline, no path of this machine, so
    that the log's config loads anywhere without a file."""
    resolved = config.model_dump(mode="json")
    resolved["predictor"]["type"] = spec.predictor.type  # the predictor that runs (a push's default)
    if spec.belief.kind == "file":
        # The estimates are read once the trial is sound (its object's name is checked against them).
        estimates, recorded = _estimates_of(config, doc)
        spec = dataclasses.replace(spec, belief=dataclasses.replace(spec.belief, estimates=estimates))
        resolved["belief"] = recorded
    return dataclasses.replace(spec, resolved_yaml=dump_yaml(resolved))


def _estimates_of(config: Any, doc: Document) -> tuple[EstimatesSpec, dict[str, Any]]:
    """The estimates a trial's belief names (a file) or holds (inline), which must be about the
    trial's object, and the inline form a log records: the values with their std and n, and in
    ``source`` where they came from (an estimates file by its name alone, ``source.file``)."""
    if isinstance(config.belief, str):
        path = Path(config.belief)
        try:
            kind, found = load_document(path, (), "estimates")
            estimates_config = validated(kind, found)
            estimates = _checked_estimates(estimates_config, path, found, ())
        except ConfigError as exc:
            raise ConfigError([doc.issue(("belief",), "the estimates file is not valid:"), *exc.issues]) from None
        given: dict[str, Any] = {"file": path.name}
    else:
        estimates_config, given = config.belief, {}
        estimates = _checked_estimates(estimates_config, None, doc, ("belief",))
    if estimates.object != config.object.name:
        message = f"the estimates are for '{estimates.object}', but the trial's object is '{config.object.name}'"
        raise ConfigError([doc.issue(("belief",), message)])
    recorded: dict[str, Any] = estimates_config.model_dump(mode="json", exclude_none=True)
    source = {**given, **{k: v for k, v in recorded.pop("source", {}).items() if k not in given}}
    if source:
        recorded["source"] = {k: portable_text(v) if isinstance(v, str) else v for k, v in source.items()}
    return estimates, recorded


def _checked_estimates(config: Any, source: Path | None, doc: Document, at: Key) -> EstimatesSpec:
    """Build estimates and check them; each problem at its key below ``at`` in ``doc``."""
    estimates = build.estimates_spec(config, source)
    problems = check_estimates(estimates)
    if problems:
        raise ConfigError([doc.issue((*at, *key), message) for key, message in problems])
    return estimates


def _load(path: Path | str, overrides: Iterable[Override], kind: Kind) -> ConfigSpec:
    """Load, check and build a config file of one kind (not a sweep: :mod:`pushcli.config.sweeps`).

    Raises
    ------
    ConfigError
        With every problem found, each at its file, line, column and key.
    """
    found, doc, early = read_document(path, overrides, kind)
    return validate_document(found, doc, Path(path).resolve(), early)


def load_trial_text(text: str, source: str, overrides: Iterable[Override] = ()) -> TrialSpec:
    """Load a trial from YAML text, e.g. the resolved config a log carries (see :func:`load_trial`).

    Parameters
    ----------
    text : str
        The YAML of a whole trial; a log's holds object, robot and the belief's estimates inline, so
        that loading it reads no file.
    source : str
        How to name the text in messages.
    overrides : iterable of Override
        Applied before validation.
    """
    doc = parse_yaml(text, Origin(source, Path.cwd()))
    kind = _kind_or_fail(doc, "trial")
    early: Early = []
    _expand_includes(doc, early)
    for override in overrides:
        apply_override(doc, override)
        _expand_includes(doc, early)
    # Written by pushcli (a log's config, an import's): no warnings of its values, which were the
    # user's files' (warned of when they were loaded).
    return typing.cast(TrialSpec, validate_document(kind, doc, None, early, warn=False))


def load_object(path: Path | str, overrides: Iterable[Override] = ()) -> ObjectSpec:
    """Load an object config (see :func:`pushcli.config.files.load`)."""
    return typing.cast(ObjectSpec, _load(path, overrides, "object"))


def load_robot(path: Path | str, overrides: Iterable[Override] = ()) -> RobotSpec:
    """Load a robot config (see :func:`pushcli.config.files.load`)."""
    return typing.cast(RobotSpec, _load(path, overrides, "robot"))


def load_trial(path: Path | str, overrides: Iterable[Override] = ()) -> TrialSpec:
    """Load a trial config with its object and robot (see :func:`pushcli.config.files.load`)."""
    return typing.cast(TrialSpec, _load(path, overrides, "trial"))


def check_trial_keys(path: Path | str, overrides: Iterable[Override] = ()) -> None:
    """Check a trial's keys and single values (the schema), without the checks that relate several
    values (on the table, in reach): what a sweep can know of a value it will draw later.

    Raises
    ------
    ConfigError
        With one located issue per problem found.
    """
    kind, doc, early = read_document(path, overrides, "trial")
    issues = [issue for _, issue in early]
    _resolve_paths(doc, kind, issues)
    _, found = _validate(doc, TrialConfig, early)
    issues += [issue for _, issue in found]
    if issues:
        raise ConfigError(issues)


def load_estimates(path: Path | str, overrides: Iterable[Override] = ()) -> EstimatesSpec:
    """Load an estimates file written by exploration (see :func:`pushcli.config.files.load`)."""
    return typing.cast(EstimatesSpec, _load(path, overrides, "estimates"))
