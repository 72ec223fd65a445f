"""YAML documents that remember where every value came from.

A :class:`Document` is the plain data of a config (dicts, lists, scalars) plus an
:class:`Origin` for every node: the file, line and column it was written at (or the ``--set``
override that put it there) and the folder relative paths in it resolve against. Included
files (a trial's ``object:`` and ``robot:``) are grafted in with their own origins, so an error
deep inside an included object file still names that file and line.
"""

from __future__ import annotations

import copy
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pushcli.errors import ConfigError, ConfigIssue

Key = tuple[str | int, ...]


class _Loader(yaml.SafeLoader):
    """Safe loader with YAML 1.2's core scalars.

    PyYAML follows YAML 1.1, where ``no`` and ``off`` are booleans, ``1:30`` is 90 (base 60),
    ``010`` is octal and ``1e-3`` is text. Config authors expect YAML 1.2: only ``true`` and
    ``false`` are booleans, integers are decimal, and ``1e-3`` is a float.
    """


_Loader.yaml_implicit_resolvers = {}
for _tag, _pattern, _first in (
    ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
    ("int", r"^[-+]?[0-9]+$", "-+0123456789"),
    ("float", r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?$", "-+0123456789."),
    ("float", r"^(?:[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$", "-+."),
    ("null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
    ("merge", r"^<<$", "<"),
):
    _Loader.add_implicit_resolver(f"tag:yaml.org,2002:{_tag}", re.compile(_pattern), list(_first))


def _decimal_int(loader: _Loader, node: yaml.ScalarNode) -> int:
    return int(loader.construct_scalar(node))


_Loader.add_constructor("tag:yaml.org,2002:int", _decimal_int)
_SCALAR_TAGS = {f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null")}
#: Deeper nesting than this is refused (no config needs it; it would exhaust the stack).
MAX_DEPTH = 64


def display_path(path: Path) -> str:
    """Return ``path`` relative to the working directory when it lies below it, else absolute."""
    try:
        return os.path.relpath(path) if Path.cwd() in path.resolve().parents else str(path)
    except ValueError:
        return str(path)


@dataclass(frozen=True)
class Origin:
    """Where a node of a document came from.

    Parameters
    ----------
    source : str
        A file as the user should read it, or the ``--set KEY=VALUE`` text.
    base_dir : Path
        Folder that relative paths written at this node resolve against.
    root : tuple
        Key path, in the whole document, of the top of this source (its keys are printed
        relative to it).
    line, col : int or None
        1-based position in ``source`` when it is a file.
    """

    source: str
    base_dir: Path
    root: Key = ()
    line: int | None = None
    col: int | None = None

    @property
    def where(self) -> str:
        """``file:line:col``, or just the source when it has no position."""
        return f"{self.source}:{self.line}:{self.col}" if self.line is not None else self.source

    def at(self, line: int, col: int) -> Origin:
        """Return the same source at another position."""
        return Origin(self.source, self.base_dir, self.root, line, col)


def step(node: Any, part: str | int) -> tuple[bool, Any]:
    """Step from a node to its child ``part`` (mapping key or list index): (found, child)."""
    if isinstance(node, dict) and part in node:
        return True, node[part]
    if isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
        return True, node[part]
    return False, None


def format_key(key: Key) -> str:
    """Dotted key path, list indices as numbers: ``shape.vertices.2.0`` (the ``--set`` syntax)."""
    return ".".join(str(k) for k in key)


@dataclass
class Document:
    """Config data with an origin for each node, keyed by its path from the top."""

    data: Any
    origins: dict[Key, Origin]
    key_origins: dict[Key, Origin] = field(default_factory=dict)

    def origin(self, key: Key) -> Origin:
        """Return the origin of the deepest node on ``key`` that exists."""
        for n in range(len(key), -1, -1):
            if key[:n] in self.origins:
                return self.origins[key[:n]]
        return next(iter(self.origins.values()))

    def locate(self, key: Key, at_key: bool = False) -> Origin:
        """Return the origin of ``key``'s value, or of the key itself with ``at_key``."""
        return self.key_origins[key] if at_key and key in self.key_origins else self.origin(key)

    def issue(self, key: Key, message: str, at_key: bool = False) -> ConfigIssue:
        """Build a :class:`ConfigIssue` located at ``key``, its key printed relative to its file.

        With ``at_key`` the position is that of the mapping key rather than of its value.
        """
        origin = self.locate(key, at_key)
        inner = key[len(origin.root) :] if key[: len(origin.root)] == origin.root else key
        return ConfigIssue(origin.where, format_key(inner), message)

    def get(self, key: Key, default: Any = None) -> Any:
        """Return the value at ``key``, or ``default`` when a step is missing."""
        node = self.data
        for k in key:
            found, node = step(node, k)
            if not found:
                return default
        return node

    def graft(self, key: Key, other: Document) -> None:
        """Replace the node at ``key`` by another document (an included file or an override)."""
        self._put(key, other.data)
        for table, new in ((self.origins, other.origins), (self.key_origins, other.key_origins)):
            for old in [k for k in table if k[: len(key)] == key and (k != key or table is self.origins)]:
                del table[old]
            for sub, origin in new.items():
                table[key + sub] = origin

    def _put(self, key: Key, value: Any) -> None:
        if not key:
            self.data = value
            return
        parent = self.get(key[:-1])
        parent[key[-1]] = value


def _to_data(node: yaml.Node, loader: _Loader, origin: Origin, key: Key, doc: Document) -> Any:
    """Turn a composed YAML node into plain data, recording each node's position."""
    if len(key) > MAX_DEPTH:
        mark = node.start_mark
        raise ConfigError(
            [
                ConfigIssue(
                    origin.at(mark.line + 1, mark.column + 1).where,
                    format_key(key[:3]) + "...",
                    f"nested deeper than {MAX_DEPTH} levels",
                )
            ]
        )
    if isinstance(node, yaml.MappingNode):
        _check_tag(node, "map", origin, key)
        own = sum(1 for k, _ in node.value if k.tag != "tag:yaml.org,2002:merge")
        loader.flatten_mapping(node)  # YAML merge keys: <<: *defaults
        merged = len(node.value) - own  # flatten_mapping puts merged entries first
        result: dict[str, Any] = {}
        seen: dict[str, int] = {}
        for index, (key_node, value_node) in enumerate(node.value):
            name = loader.construct_object(key_node, deep=True)
            mark = key_node.start_mark
            here = origin.at(mark.line + 1, mark.column + 1)
            # Point at a scalar's value, at a collection's key (its line says what it is).
            value_mark = value_node.start_mark if isinstance(value_node, yaml.ScalarNode) else mark
            at_value = origin.at(value_mark.line + 1, value_mark.column + 1)
            if not isinstance(name, str):
                raise ConfigError([ConfigIssue(here.where, format_key(key), f"keys must be text, got {name!r}")])
            if name in seen and index >= merged and seen[name] > 0:
                raise ConfigError(
                    [
                        ConfigIssue(
                            here.where, format_key((*key, name)), f"duplicate key (first given on line {seen[name]})"
                        )
                    ]
                )
            seen[name] = mark.line + 1 if index >= merged else 0  # 0: merged in, may be overridden
            doc.origins[(*key, name)] = at_value
            doc.key_origins[(*key, name)] = here
            result[name] = _to_data(value_node, loader, origin, (*key, name), doc)
        return result
    if isinstance(node, yaml.SequenceNode):
        _check_tag(node, "seq", origin, key)
        items = []
        for i, item in enumerate(node.value):
            mark = item.start_mark
            doc.origins[(*key, i)] = origin.at(mark.line + 1, mark.column + 1)
            items.append(_to_data(item, loader, origin, (*key, i), doc))
        return items
    _check_tag(node, None, origin, key)
    return loader.construct_object(node, deep=True)


def _check_tag(node: yaml.Node, kind: str | None, origin: Origin, key: Key) -> None:
    allowed = _SCALAR_TAGS if kind is None else {f"tag:yaml.org,2002:{kind}"}
    if node.tag not in allowed:
        mark = node.start_mark
        where = origin.at(mark.line + 1, mark.column + 1).where
        raise ConfigError([ConfigIssue(where, format_key(key), f"unsupported YAML tag {node.tag}")])


def parse_yaml(text: str, origin: Origin, positions: bool = True) -> Document:
    """Parse YAML text into a :class:`Document`.

    Parameters
    ----------
    text : str
        One YAML document.
    origin : Origin
        Source name, base folder and key root of the text; positions are filled in per node.
    positions : bool
        Record line and column (a file); without, every node gets ``origin`` as it is (an
        override's value, whose messages name the ``--set`` instead).

    Raises
    ------
    ConfigError
        On a syntax error (with its line and column), several documents in one text, or a
        duplicate key.
    """
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        doc = Document(None, {(): origin.at(1, 1)})
        doc.data = None if node is None else _to_data(node, loader, origin, (), doc)
        if not positions:
            doc.origins = {k: origin for k in doc.origins}
            doc.key_origins = {}
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = origin.at(mark.line + 1, mark.column + 1).where if mark and positions else origin.where
        problem = str(exc.problem or exc.context or "unreadable YAML")
        if mark and not positions:
            problem += f" (at character {mark.column + 1})"
        if exc.context and exc.context_mark is not None and exc.problem:
            problem += f" ({exc.context} on line {exc.context_mark.line + 1})"
        raise ConfigError([ConfigIssue(where, "", f"YAML syntax error: {problem}")]) from None
    except yaml.YAMLError as exc:
        raise ConfigError([ConfigIssue(origin.where, "", f"YAML error: {exc}")]) from None
    except RecursionError:
        raise ConfigError([ConfigIssue(origin.where, "", f"nested deeper than {MAX_DEPTH} levels")]) from None
    finally:
        loader.dispose()
    return doc


def read_yaml(path: Path, root: Key = ()) -> Document:
    """Read a YAML file into a :class:`Document`; a missing or unreadable file is a :class:`ConfigError`."""
    source = display_path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError([ConfigIssue(source, "", "file not found")]) from None
    except IsADirectoryError:
        raise ConfigError([ConfigIssue(source, "", "is a folder, not a config file")]) from None
    except UnicodeDecodeError as exc:
        raise ConfigError([ConfigIssue(source, "", f"not a text file ({exc.reason} at byte {exc.start})")]) from None
    except OSError as exc:
        raise ConfigError([ConfigIssue(source, "", f"cannot read: {exc.strerror}")]) from None
    key = (source, str(path.resolve().parent), root, text)
    if key not in _PARSED:
        if len(_PARSED) >= _PARSED_KEPT:
            _PARSED.pop(next(iter(_PARSED)))
        _PARSED[key] = parse_yaml(text, Origin(source, path.resolve().parent, root))
    found = _PARSED[key]  # a sweep's plan reads the same files once per trial: parsed once
    return Document(copy.deepcopy(found.data), dict(found.origins), dict(found.key_origins))


#: Parsed files by (name, folder, key root, text): the text is read every time, so an edited file
#: is parsed again. Origins are immutable; the data is copied for each reader.
_PARSED: dict[tuple[str, str, Key, str], Document] = {}
_PARSED_KEPT = 64


def dump_yaml(data: Any) -> str:
    """Write plain config data as block-style YAML, keys in their given order."""
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=None, allow_unicode=True)


def walk(data: Any, key: Key = ()) -> Iterator[tuple[Key, Any]]:
    """Yield every (key path, value) of plain data, parents before children."""
    yield key, data
    if isinstance(data, dict):
        for k, v in data.items():
            yield from walk(v, (*key, k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from walk(v, (*key, i))
