"""Load configs: read YAML, graft included files, apply overrides, validate, build dataclasses.

Every problem becomes a :class:`~pushcli.errors.ConfigIssue` that names the file, line and
column of the offending value and its dotted key, so ``pushcli validate`` can print them all.
"""

from __future__ import annotations

import dataclasses
import difflib
import re
import typing
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any, Literal, TypeVar

from pydantic import BaseModel, ValidationError

from pushcli.config import build
from pushcli.config.checks import check_estimates, check_object, check_robot, check_trial
from pushcli.config.document import Document, Key, Origin, display_path, dump_yaml, parse_yaml, read_yaml, step
from pushcli.config.overrides import Override, apply_override
from pushcli.config.schema import EstimatesConfig, ObjectConfig, RobotConfig, SweepConfig, TrialConfig
from pushcli.config.types import (
    ESTIMATE_NAMES,
    ConfigSpec,
    EstimatesSpec,
    ObjectSpec,
    RobotSpec,
    TrialSpec,
)
from pushcli.errors import ConfigError, ConfigIssue
from pushcli.model.params import Estimate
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


def _expand_includes(doc: Document, issues: list[ConfigIssue]) -> None:
    """Replace ``object:`` and ``robot:`` paths by the files they name."""
    for key, kind in INCLUDES.items():
        if not isinstance(doc.get((key,)), str):
            continue
        path = _resolve(doc, (key,))
        if not path.is_file():
            issues.append(doc.issue((key,), f"no {kind} config at {display_path(path)}"))
            continue
        included = read_yaml(path, root=(key,))
        found = detect_kind(included.data)
        if found != kind:
            what = _a(found) + " config" if found else "not a recognisable config"
            issues.append(doc.issue((key,), f"{display_path(path)} is {what}, expected {_a(kind)} config"))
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


def _match(doc: Document, loc: Sequence[str | int]) -> Key:
    """Follow a pydantic error location through the data, skipping union tags it inserts."""
    node, key = doc.data, []
    for part in loc:
        found, child = step(node, part)
        if found:
            node = child
            key.append(part)
    return tuple(key)


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    found: list[type[BaseModel]] = []
    if typing.get_origin(annotation) is typing.Annotated:
        return _models_in(typing.get_args(annotation)[0])
    for arg in typing.get_args(annotation):
        found += _models_in(arg)
    return found


def _tagged(model: type[BaseModel], tag: str) -> bool:
    field = model.model_fields.get("type")
    return field is not None and typing.get_args(field.annotation) == (tag,)


def _allowed_keys(schema: type[BaseModel], loc: Sequence[str | int]) -> list[str]:
    """Keys the schema allows at a location (following union tags such as a shape's type)."""
    models = [schema]
    for part in loc:
        if any(part in model.model_fields for model in models):
            fields = [model.model_fields[str(part)] for model in models if part in model.model_fields]
            models = [m for field in fields for m in _models_in(field.annotation)]
        elif isinstance(part, str) and any(_tagged(model, part) for model in models):
            models = [model for model in models if _tagged(model, part)]
    return sorted({name for model in models for name in model.model_fields})


def _describe(value: Any) -> str:
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    return repr(value)


def _message(error: Any, schema: type[BaseModel]) -> str:
    kind, loc, value = error["type"], error["loc"], error.get("input")
    if kind == "missing":
        return "missing required key"
    if kind == "extra_forbidden":
        name = str(loc[-1])
        allowed = _allowed_keys(schema, loc[:-1])
        close = difflib.get_close_matches(name, allowed, n=1, cutoff=0.75)
        hint = f" (did you mean '{close[0]}'?)" if close else f"; allowed keys: {', '.join(allowed)}"
        return f"unknown key{hint}"
    if kind == "shape_type":
        kinds = "rectangle (with size) or polygon (with vertices)"
        if isinstance(value, dict) and "type" in value:
            return f"unknown shape type {value['type']!r}; expected {kinds}"
        return f"missing key type: {kinds}" if isinstance(value, dict) else f"expected a mapping with type: {kinds}"
    if kind == "union_tag_invalid":
        return f"unknown type '{error['ctx']['tag']}'; expected one of {error['ctx']['expected_tags']}"
    if kind == "union_tag_not_found":
        return f"missing key {error['ctx']['discriminator']} (which kind of value this is)"
    message = re.sub(r" or instance of \w+", "", str(error["msg"]).removeprefix("Value error, "))
    if kind == "value_error" or isinstance(value, dict):
        return message
    hint = "; quote it if you mean text" if isinstance(value, bool) and kind in ("string_type", "literal_error") else ""
    return f"{message} (got {_describe(value)}{hint})"


def _validate(doc: Document, schema: type[T]) -> T:
    try:
        return schema.model_validate(doc.data)
    except ValidationError as exc:
        issues = []
        for error in exc.errors(include_url=False):
            key = _match(doc, error["loc"])
            if error["type"] == "missing":
                key = (*key, error["loc"][-1])
            at_key = error["type"] in ("extra_forbidden", "missing")
            origin = doc.locate(key, at_key)
            issues.append(
                ((origin.source, origin.line or 0, origin.col or 0), doc.issue(key, _message(error, schema), at_key))
            )
        raise ConfigError([issue for _, issue in sorted(issues, key=lambda pair: pair[0])]) from None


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
    doc = read_yaml(Path(path))
    kind = _kind_or_fail(doc, expect)
    issues: list[ConfigIssue] = []
    if kind == "trial":
        _expand_includes(doc, issues)
    for override in overrides:
        apply_override(doc, override)
        if kind == "trial":
            _expand_includes(doc, issues)
    if issues:
        raise ConfigError(issues)
    return kind, doc


def validated(kind: Kind, doc: Document) -> BaseModel:
    """A loaded document's paths resolved and its keys and values checked against its kind's schema.

    Raises
    ------
    ConfigError
        With one located issue per problem found.
    """
    issues: list[ConfigIssue] = []
    _resolve_paths(doc, kind, issues)
    if issues:
        raise ConfigError(issues)
    return _validate(doc, SCHEMAS[kind])


def validate_document(kind: Kind, doc: Document, source: Path | None = None) -> ConfigSpec:
    """Validate a loaded document (any kind but a sweep: :mod:`pushcli.config.sweeps`) and build its
    frozen dataclass.

    Raises
    ------
    ConfigError
        With one located issue per problem found.
    """
    config = validated(kind, doc)
    spec: ConfigSpec
    if kind == "object":
        spec = build.object_spec(config)
        problems = check_object(spec)
    elif kind == "robot":
        spec = build.robot_spec(config)
        problems = check_robot(spec)
    elif kind == "estimates":
        spec = build.estimates_spec(config, source)
        problems = check_estimates(spec)
    else:
        assert kind == "trial", f"a {kind} is validated by its own module"
        spec = build.trial_spec(config, source, "")
        problems = check_trial(spec)
    if problems:
        raise ConfigError([doc.issue(key, message) for key, message in problems])
    if isinstance(spec, TrialSpec):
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
    found, doc = load_document(path, overrides, kind)
    return validate_document(found, doc, Path(path).resolve())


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
    issues: list[ConfigIssue] = []
    _expand_includes(doc, issues)
    for override in overrides:
        apply_override(doc, override)
        _expand_includes(doc, issues)
    if issues:
        raise ConfigError(issues)
    return typing.cast(TrialSpec, validate_document(kind, doc, None))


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
    kind, doc = load_document(path, overrides, "trial")
    issues: list[ConfigIssue] = []
    _resolve_paths(doc, kind, issues)
    if issues:
        raise ConfigError(issues)
    _validate(doc, TrialConfig)


ESTIMATED = ("mass", "table_static", "table_kinetic", "finger_static", "finger_kinetic")
#: The header of an estimates file, by what wrote it.
ESTIMATES_HEADER = {
    "explore": "# What exploration measured (pushcli explore); a trial's `belief:` may point here.\n"
    "# Each value's std is its standard error; spread is the repetitions' standard deviation.\n",
    "fit": "# What a fit of recorded pushes found (pushcli fit); a trial's `belief:` and `replay --belief`\n"
    "# may point here. The values it does not hold are the object config's.\n",
}


def estimates_text(
    obj: ObjectSpec,
    values: dict[str, Estimate],
    source: dict[str, str | int | float],
    by: Literal["explore", "fit"] = "explore",
) -> str:
    """The estimates YAML a trial's ``belief:`` accepts, for what was measured of ``obj``.

    Parameters
    ----------
    obj : ObjectSpec
        The explored object (its name and footprint go into the file).
    values : dict
        An :class:`~pushcli.config.types.Estimate` per measured parameter: exploration gives all
        of mass (kg), table_static, table_kinetic, finger_static and finger_kinetic; a fit of
        pushes some of :data:`~pushcli.config.types.ESTIMATE_NAMES`.
    source : dict
        Where the estimates came from (trial, log, seed, ...), for the reader.
    by : {"explore", "fit"}
        What measured them.
    """
    needed = ESTIMATED if by == "explore" else ()
    missing = [name for name in needed if name not in values]
    unknown = [name for name in values if name not in ESTIMATE_NAMES]
    if missing or unknown or not values:
        what = f"no value for {', '.join(missing)}" if missing else f"unknown estimates {', '.join(unknown) or 'none'}"
        raise ConfigError([ConfigIssue("estimates", "", what)])
    data = {
        "object": obj.name,
        "shape": build.shape_config(obj.shape),
        "estimates": {name: _estimate_entry(values[name]) for name in ESTIMATE_NAMES if name in values},
        "source": dict(source),
    }
    return ESTIMATES_HEADER[by] + dump_yaml(data)


def _estimate_entry(estimate: Estimate) -> dict[str, Any]:
    """An estimate as the file holds it: value, std (its standard error), n, and the repetitions'
    spread where there were several."""
    entry: dict[str, Any] = {"value": estimate.value, "std": estimate.std, "n": estimate.n}
    if estimate.spread is not None:
        entry["spread"] = estimate.spread
    return entry


def load_estimates(path: Path | str, overrides: Iterable[Override] = ()) -> EstimatesSpec:
    """Load an estimates file written by exploration (see :func:`pushcli.config.files.load`)."""
    return typing.cast(EstimatesSpec, _load(path, overrides, "estimates"))
