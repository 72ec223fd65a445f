"""Check a sweep config (docs/config.md#sweeps): its base trial, and the values it varies.

Validation loads the base trial and applies every grid, choice and cycle value and both bounds of
each uniform to it, so a misspelt key or a value that breaks the trial is reported at its vary
line before anything runs. A ``relative`` pose cannot be checked for the table or the arm's reach
before it is drawn, so only its keys and types are checked here. With ``resample`` the same holds
for every value: the sweep redraws what the trial checks refuse, so the checks that relate several
values (on the table, in reach, clear of the fingertip) are applied to each draw when the sweep is
planned, and here only keys, types and single-value limits.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from pushcli.config import build
from pushcli.config.document import Document
from pushcli.config.loader import check_trial_keys, load_document, load_trial, validated
from pushcli.config.overrides import Override, make_override, parse_key
from pushcli.config.schema import SweepConfig
from pushcli.config.types import RelativeSpec, SweepSpec, VarySpec
from pushcli.errors import ConfigError, ConfigIssue

Check = Callable[[Path, list[Override]], object]


def load_sweep(path: Path | str, overrides: Iterable[Override] = ()) -> SweepSpec:
    """Load a sweep config and check its base trial and varied values (see :func:`checked_sweep`).

    Raises
    ------
    ConfigError
        With every problem found, each at its file, line, column and key.
    """
    _, doc = load_document(path, overrides, "sweep")
    return sweep_of(doc, Path(path).resolve())


def sweep_of(doc: Document, source: Path | None) -> SweepSpec:
    """A loaded sweep document validated, built and checked."""
    config = validated("sweep", doc)
    assert isinstance(config, SweepConfig)
    return checked_sweep(config, doc, source)


def checked_sweep(config: Any, doc: Document, source: Path | None) -> SweepSpec:
    """Check that the base is a valid trial and that the varied values keep it valid.

    The trial with every key at its first value is checked, then each value of each key with
    the other keys at their first values; an invalid combination is reported at its vary line.
    (A uniform's first value is its low bound, a relative pose's is drawn at the low ends of its
    spans around the first value of the pose it is relative to.)

    Raises
    ------
    ConfigError
        With one located issue per problem found.
    """
    base = Path(config.base)
    try:
        load_trial(base)
    except ConfigError as exc:
        raise ConfigError([doc.issue(("base",), "the trial this sweep varies is not valid:"), *exc.issues]) from None
    origins = {key: (doc.origin(("vary", key)).where, doc.origin(("vary", key)).base_dir) for key in config.vary}
    resample_where = doc.origin(("resample",)).where if "resample" in doc.data else ""
    spec = build.sweep_spec(config, source, origins, resample_where)
    issues: list[ConfigIssue] = []
    candidates: dict[str, tuple[Any, ...]] = {}
    relatives: dict[str, VarySpec] = {}
    vary = list(spec.vary)
    for i, v in enumerate(vary):
        if v.kind in ("grid", "choice", "cycle"):
            candidates[v.key] = v.values
        elif v.kind == "uniform":
            problem = _uniform_problem(v)
            if problem is None:
                candidates[v.key] = (v.low, v.high)
            else:
                issues.append(doc.issue(("vary", v.key, "uniform", *problem[0]), problem[1]))
        else:
            found = _relative_problems(v, vary[:i], base, doc)
            issues += found
            if not found:
                vary[i] = dataclasses.replace(v, relative=_with_origin(v, vary[:i], base))
                relatives[v.key] = vary[i]
    if issues:
        raise ConfigError(issues)
    spec = dataclasses.replace(spec, vary=tuple(vary))
    physical = spec.resample is None
    _check_values(doc, base, candidates, relatives, physical)
    return spec


def _uniform_problem(v: VarySpec) -> tuple[tuple[str, ...], str] | None:
    lows = v.low if isinstance(v.low, list) else [v.low]
    highs = v.high if isinstance(v.high, list) else [v.high]
    if isinstance(v.low, list) != isinstance(v.high, list) or len(lows) != len(highs):
        return (), f"low {v.low} and high {v.high} differ in shape"
    if any(lo > hi for lo, hi in zip(lows, highs, strict=True)):
        return ("high",), f"low {v.low} > high {v.high}"
    return None


def _is_pose(value: Any) -> bool:
    return (
        isinstance(value, list)
        and len(value) == 3
        and all(isinstance(x, int | float) and not isinstance(x, bool) for x in value)
    )


def _relative_problems(v: VarySpec, before: list[VarySpec], base: Path, doc: Document) -> list[ConfigIssue]:
    """A relative pose's spans in order, and a pose to be relative to: varied before it, or the base's."""
    r = v.relative
    assert r is not None
    here = ("vary", v.key, "relative")
    issues = []
    for name, (lo, hi) in (("distance", r.distance), ("heading", r.heading), ("turn", r.turn)):
        if lo > hi:
            issues.append(doc.issue((*here, name), f"low {lo} > high {hi}"))
    if r.distance[0] < 0:
        issues.append(doc.issue((*here, "distance"), f"must be >= 0 m, got {r.distance[0]}"))
    earlier = {u.key: u for u in before}
    if r.to == v.key:
        issues.append(doc.issue((*here, "to"), "a pose cannot be relative to itself"))
    elif r.to in earlier:
        other = earlier[r.to]
        values = (other.low, other.high) if other.kind == "uniform" else other.values
        if other.kind != "relative" and not all(_is_pose(value) for value in values):
            issues.append(doc.issue((*here, "to"), f"vary {r.to} gives values that are not poses [x, y, theta]"))
    elif r.to in {key for key in doc.get(("vary",), {})}:
        issues.append(doc.issue((*here, "to"), f"{r.to} is varied after {v.key}: list it first"))
    elif not _is_pose(_base_value(base, r.to)):
        found = _base_value(base, r.to)
        message = f"{r.to} is not varied, and the base trial's {r.to} is not a pose [x, y, theta] (it is {found!r})"
        issues.append(doc.issue((*here, "to"), message))
    return issues


def _base_value(base: Path, key: str) -> Any:
    """The base trial's value at a dotted key (its includes grafted), None where it has none."""
    _, trial = load_document(base, (), "trial")
    return trial.get(parse_key(key))


def _with_origin(v: VarySpec, before: list[VarySpec], base: Path) -> RelativeSpec:
    r = v.relative
    assert r is not None
    if r.to in {u.key for u in before}:
        return r
    x, y, theta = (float(value) for value in _base_value(base, r.to))
    return dataclasses.replace(r, origin=(x, y, theta))


def _check_values(
    doc: Document,
    base: Path,
    candidates: dict[str, tuple[Any, ...]],
    relatives: dict[str, VarySpec],
    physical: bool,
) -> None:
    """Apply each candidate value (the others at their first) to the base trial; report the refused.

    ``physical``: the whole trial check; otherwise (``resample``) keys, types and single values.
    Relative poses are only ever checked for their keys and types.
    """

    def override(key: str, value: Any) -> Override:
        origin = doc.origin(("vary", key))
        return make_override(key, value, f"{origin.where} (vary {key} = {value!r})", origin.base_dir)

    def around(combination: dict[str, Any]) -> dict[str, Any]:
        values = dict(combination)
        for key, v in relatives.items():
            r = v.relative
            assert r is not None
            anchor = values.get(r.to, r.origin)
            assert anchor is not None  # a varied pose or the base trial's (checked above)
            values[key] = list(RelativeSpec.pose(tuple(anchor), r.distance[0], r.heading[0], r.turn[0]))
        return values

    first = {key: values[0] for key, values in candidates.items()}
    plans: list[tuple[str, Any, dict[str, Any], Check]] = []
    for key, values in candidates.items():
        for value in values:
            combination = {**first, key: value}
            if physical:
                plans.append((key, value, combination, load_trial))
            else:
                plans.append((key, value, around(combination), check_trial_keys))
    if relatives and (physical or not candidates):
        combination = around(first)
        plans += [(key, combination[key], combination, check_trial_keys) for key in relatives]
    issues: list[ConfigIssue] = []
    checked: set[str] = set()
    reported: set[str] = set()
    for key, value, combination, check in plans:
        label = repr((check is load_trial, sorted(combination.items())))
        if label in checked:
            continue
        checked.add(label)
        try:
            check(Path(base), [override(k, v) for k, v in combination.items()])
        except ConfigError as exc:
            issues.append(doc.issue(("vary", key), f"{key} = {value!r} makes the trial invalid:"))
            issues += [issue for issue in exc.issues if str(issue) not in reported]
            reported.update(str(issue) for issue in exc.issues)
    if issues:
        raise ConfigError(issues)
