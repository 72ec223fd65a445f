"""The config reference (``docs/config.md``): a table of every key, generated from the validation.

Each table lists the keys one kind of file takes, with the type, default and constraint that
:mod:`pushcli.config.schema` checks (made from the dataclasses of :mod:`pushcli.config.types`), so
the reference cannot drift from the code. The unit and the meaning of a key are written in the
document itself: regenerating keeps them, row by row, and a key without a meaning is reported.

Regenerate (or check) the document::

    python -m pushcli.config.reference docs/config.md          # rewrite the tables
    python -m pushcli.config.reference --check docs/config.md  # exit 1 if they are out of date
"""

from __future__ import annotations

import argparse
import re
import sys
import types
import typing
from collections.abc import Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Annotated, Any, Literal

import annotated_types as at
from pydantic import BaseModel
from pydantic.fields import FieldInfo
from pydantic_core import PydanticUndefined

from pushcli.config import schema as s

#: Models named in the type column instead of having their keys listed there.
NAMED: dict[type[BaseModel], str] = {
    s.ObjectConfig: "path or mapping (an object config)",
    s.RobotConfig: "path or mapping (a robot config)",
    s.Estimate: "estimate",
}

#: Table name -> the file (or part of one) whose keys it lists.
TABLES: dict[str, type[BaseModel]] = {
    "objects": s.ObjectConfig,
    "robots": s.RobotConfig,
    "trials": s.TrialConfig,
    "sweeps": s.SweepConfig,
    "estimates": s.EstimatesConfig,
    "estimate": s.Estimate,
}

HEADER = "| key | type | default | constraint | unit | meaning |\n|---|---|---|---|---|---|"
BEGIN = "<!-- generated: {name} (python -m pushcli.config.reference docs/config.md) -->"
END = "<!-- end generated -->"
_BLOCK = re.compile(r"<!-- generated: (\w+) .*?-->\n(.*?)<!-- end generated -->", re.DOTALL)
_CELL = re.compile(r"(?<!\\)\|")


@dataclass(frozen=True)
class Row:
    """One key of a table: what the validation says of it, and the field it is made from."""

    key: str  # dotted; ``[]`` an item of a list, ``KEY`` a key the user chooses
    kind: str  # the type, in words
    default: str
    constraint: str
    spec: type | None = None  # the dataclass of pushcli.config.types the key is a field of, if any
    field: str = ""
    unit: str = ""
    meaning: str = ""

    def markdown(self) -> str:
        cells = (f"`{self.key}`", self.kind, self.default, self.constraint, self.unit, self.meaning)
        return "| " + " | ".join(cells) + " |"


def table_rows(model: type[BaseModel]) -> list[Row]:
    """Every key of ``model``, each nested key after the key that holds it (keys that several
    alternatives share, such as a shape's ``type``, once)."""
    merged: dict[str, Row] = {}
    for row in _rows(model, ""):
        first = merged.get(row.key)
        if first is None:
            merged[row.key] = row
        else:
            kinds = dict.fromkeys([*first.kind.split(" or "), *row.kind.split(" or ")])
            merged[row.key] = replace(first, kind=" or ".join(kinds))
    return list(merged.values())


def _rows(model: type[BaseModel], prefix: str) -> Iterator[Row]:
    spec = next((k for k, v in s._MODELS.items() if v is model), None)
    for name, info in model.model_fields.items():
        key = f"{prefix}{name}"
        kind, constraint, nested = _describe(info.annotation, list(info.metadata))
        yield Row(key, kind, _default(info), constraint, spec, name)
        for sub, suffix in nested:
            yield from _rows(sub, f"{key}{suffix}.")


Nested = list[tuple[type[BaseModel], str]]


def _describe(annotation: Any, metadata: list[Any]) -> tuple[str, str, Nested]:
    """(type, constraint, the models nested below and the key suffix they sit under)."""
    annotation, metadata = _unwrap(annotation, metadata)
    constraint = _constraint(metadata, annotation)
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin in (typing.Union, types.UnionType):
        members = [_describe(a, []) for a in args]
        kinds = dict.fromkeys(k for m in members for k in m[0].split(" or "))
        found = dict.fromkeys(c for c in [constraint, *(m[1] for m in members)] if c)
        return " or ".join(kinds), "; ".join(found), [n for m in members for n in m[2]]
    if origin is list:
        item, item_constraint, nested = _describe(args[0], [])
        length = _length(metadata)
        kind = f"[{', '.join([item] * length)}]" if length else f"list of {item}"
        checks = [c for c in (constraint, f"each {item_constraint}" if item_constraint else "") if c]
        return kind, "; ".join(checks), [(m, "[]" + p) for m, p in nested]
    if origin is dict:
        item, item_constraint, nested = _describe(args[1], [])
        return f"mapping of KEY to {item}", item_constraint, [(m, ".KEY" + p) for m, p in nested]
    if origin is Literal:
        return " or ".join(f"`{a}`" for a in args), constraint, []
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        if annotation in NAMED:
            return NAMED[annotation], constraint, []
        return "mapping", constraint, [(annotation, "")]
    simple = {float: "number", int: "integer", str: "text", bool: "boolean", type(None): "null", Any: "any value"}
    if annotation in simple:
        return simple[annotation], constraint, []
    raise TypeError(f"no reference type for {annotation!r}")


def _unwrap(annotation: Any, metadata: list[Any]) -> tuple[Any, list[Any]]:
    """The bare type under ``Annotated`` layers, and the constraints gathered on the way."""
    found = list(metadata)
    while typing.get_origin(annotation) is Annotated:
        found += list(annotation.__metadata__)
        annotation = typing.get_args(annotation)[0]
    flat: list[Any] = []
    for item in found:
        flat += item.metadata if isinstance(item, FieldInfo) else [item]
    return annotation, flat


def _lengths(metadata: list[Any]) -> tuple[int, int | None]:
    """The least and the most items (or characters) allowed."""
    low, high = 0, None
    for item in metadata:
        if isinstance(item, at.MinLen | at.Len):
            low = max(low, item.min_length)
        if isinstance(item, at.MaxLen | at.Len) and item.max_length is not None:
            high = item.max_length if high is None else min(high, item.max_length)
    return low, high


def _length(metadata: list[Any]) -> int | None:
    """The length of a list whose length is fixed."""
    low, high = _lengths(metadata)
    return low if low == high else None


def _constraint(metadata: list[Any], annotation: Any) -> str:
    """The checks in words: ``> 0``, ``>= 0, < 1``, ``2 to 4 items``, ``not empty``."""
    words: list[str] = []
    for item in metadata:
        if isinstance(item, at.Interval):
            bounds = ((">", item.gt), (">=", item.ge), ("<", item.lt), ("<=", item.le))
            words += [f"{op} {value}" for op, value in bounds if value is not None]
        elif isinstance(item, at.Gt):
            words.append(f"> {item.gt}")
        elif isinstance(item, at.Ge):
            words.append(f">= {item.ge}")
        elif isinstance(item, at.Lt):
            words.append(f"< {item.lt}")
    low, high = _lengths(metadata)
    if typing.get_origin(annotation) is list and high is not None and low != high:
        words.append(f"{low} to {high} items")
    elif high is None and low:
        words.append("not empty" if low == 1 else f"at least {low} items")
    return ", ".join(dict.fromkeys(words))


def _default(info: FieldInfo) -> str:
    if info.default_factory is not None:
        return "its keys' defaults"
    if info.default is PydanticUndefined:
        return "required"
    return f"`{_yaml(info.default)}`"


def _yaml(value: Any) -> str:
    """A default as YAML flow text."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_yaml(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_yaml(v)}" for k, v in value.items()) + "}"
    return str(value)


# --- the document ---------------------------------------------------------------------------


def written(text: str) -> dict[str, dict[str, tuple[str, str]]]:
    """Table -> key -> (unit, meaning), as the document gives them."""
    found: dict[str, dict[str, tuple[str, str]]] = {}
    for match in _BLOCK.finditer(text):
        cells: dict[str, tuple[str, str]] = {}
        for line in match.group(2).splitlines():
            parts = [p.strip() for p in _CELL.split(line.strip())[1:-1]]
            if len(parts) == 6 and parts[0].startswith("`"):
                cells[parts[0].strip("`")] = (parts[4], parts[5])
        found[match.group(1)] = cells
    return found


def table(name: str, given: dict[str, tuple[str, str]]) -> str:
    """The markdown table of ``TABLES[name]``, with the units and meanings ``given`` by key."""
    lines = [HEADER]
    for row in table_rows(TABLES[name]):
        unit, meaning = given.get(row.key, ("", ""))
        lines.append(replace(row, unit=unit, meaning=meaning).markdown())
    return "\n".join(lines) + "\n"


def update(text: str) -> str:
    """The document with every generated table made anew from the code (units and meanings kept)."""
    given = written(text)

    def block(match: re.Match[str]) -> str:
        name = match.group(1)
        if name not in TABLES:
            raise KeyError(f"no config table named {name!r}; there are {', '.join(TABLES)}")
        return f"{BEGIN.format(name=name)}\n{table(name, given.get(name, {}))}{END}"

    return _BLOCK.sub(block, text)


def problems(text: str) -> list[str]:
    """What is wrong with the document: tables missing or out of date, keys with no meaning."""
    found = [f"no generated table '{name}'" for name in TABLES if name not in written(text)]
    if update(text) != text:
        found.append("the tables differ from the code: run python -m pushcli.config.reference docs/config.md")
    for name, cells in written(update(text)).items():
        found += [f"{name}: {key}: no meaning written" for key, (_, meaning) in cells.items() if not meaning]
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Regenerate the config tables of docs/config.md from the code.")
    parser.add_argument("document", type=Path)
    parser.add_argument("--check", action="store_true", help="only check; exit 1 if the document is out of date")
    args = parser.parse_args(argv)
    text = args.document.read_text()
    if not args.check:
        args.document.write_text(update(text))
        text = args.document.read_text()
    found = problems(text)
    for line in found:
        print(f"{args.document}: {line}", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
