"""Pydantic's validation errors as located config issues: each at its file, line, column and key,
with a message a config author reads (the key's allowed neighbours, the value received).
"""

from __future__ import annotations

import difflib
import re
import typing
from collections.abc import Sequence
from typing import Any

from pydantic import BaseModel, ValidationError

from pushcli.config.document import Document, Key, step
from pushcli.errors import ConfigIssue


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


def located(doc: Document, schema: type[BaseModel], exc: ValidationError) -> list[tuple[Key, ConfigIssue]]:
    """Each error of ``exc`` (the validation of ``doc`` against ``schema``) with its key, in file order."""
    issues = []
    for error in exc.errors(include_url=False):
        key = _match(doc, error["loc"])
        if error["type"] == "missing":
            key = (*key, error["loc"][-1])
        at_key = error["type"] in ("extra_forbidden", "missing")
        origin = doc.locate(key, at_key)
        issue = doc.issue(key, _message(error, schema), at_key)
        issues.append(((origin.source, origin.line or 0, origin.col or 0), key, issue))
    return [(key, issue) for _, key, issue in sorted(issues, key=lambda found: found[0])]
