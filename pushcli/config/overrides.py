"""``--set KEY.PATH=VALUE`` overrides, applied to a document before it is validated."""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pushcli.config.document import Document, Key, Origin, format_key, parse_yaml, walk
from pushcli.errors import ConfigError, ConfigIssue


@dataclass(frozen=True)
class Override:
    """One replacement of a config value.

    Parameters
    ----------
    key : tuple
        Path of the value: mapping keys as text, list indices as ints.
    value : Document
        The new value, with the override as the origin of every node in it.
    """

    key: Key
    value: Document

    @property
    def source(self) -> str:
        """How the override reads in messages."""
        return self.value.origins[()].source


def parse_key(text: str) -> Key:
    """Split a dotted key path; all-digit parts become list indices.

    ``shape.vertices.0.1`` and ``shape.vertices[0][1]`` are the same key.
    """
    dotted = re.sub(r"\[(\d+)\]", r".\1", text)
    return tuple(int(part) if part.isdigit() else part for part in dotted.split("."))


def make_override(key: str, value: Any, source: str, base_dir: Path) -> Override:
    """Build an override from a Python value (used by sweeps).

    Parameters
    ----------
    key : str
        Dotted key path.
    value : Any
        Plain data (numbers, text, lists, mappings).
    source : str
        Where the override came from, for messages.
    base_dir : Path
        Folder relative paths in ``value`` resolve against.
    """
    origin = Origin(source, base_dir)
    return Override(parse_key(key), Document(value, _origins_for(value, origin)))


def parse_override(text: str, base_dir: Path | None = None) -> Override:
    """Parse ``KEY.PATH=VALUE``; the value is YAML (``0.5``, ``[0.7, -0.1, 0]``, ``{static: 0.3}``).

    Parameters
    ----------
    text : str
        The override as typed after ``--set``.
    base_dir : Path, optional
        Folder relative paths in the value resolve against; the working directory by default.

    Raises
    ------
    ConfigError
        Without ``=``, with an empty key part, or when the value is not valid YAML.
    """
    source = f"--set {text}"
    key_text, sep, value_text = text.partition("=")
    key_text = key_text.strip()
    if not sep or not key_text or any(not part for part in key_text.split(".")):
        raise ConfigError([ConfigIssue(source, "", "expected KEY.PATH=VALUE, e.g. --set robot.sensors.camera.rate=5")])
    origin = Origin(source, base_dir or Path.cwd())
    parsed = parse_yaml(value_text, origin, positions=False)
    return Override(parse_key(key_text), Document(parsed.data, _origins_for(parsed.data, origin)))


def overrides_of(given: Mapping[str, Any] | Sequence[str] | None) -> list[Override]:
    """Overrides as the Python API takes them: a mapping of dotted keys (list indices allowed) to
    Python values, or ``--set`` texts (``"goal=[0.6, 0.1, 0.3]"``, the value parsed as YAML); relative
    paths in values resolve against the current folder.

    Raises
    ------
    TypeError
        For a single text (a list of texts was meant).
    """
    if given is None:
        return []
    if isinstance(given, Mapping):
        return [make_override(key, value, f"overrides[{key!r}]", Path.cwd()) for key, value in given.items()]
    if isinstance(given, str):
        raise TypeError("overrides is a mapping of keys to values or a list of 'KEY=VALUE' texts, not one text")
    return [parse_override(text) for text in given]


def _origins_for(value: Any, origin: Origin) -> dict[Key, Origin]:
    return {key: origin for key, _ in walk(value)}


def apply_override(doc: Document, override: Override) -> None:
    """Put an override's value into a document, creating missing mappings on the way.

    Raises
    ------
    ConfigError
        When the path runs through a value that is not a mapping or a list, or a list index is
        out of range.
    """
    node: Any = doc.data
    path: list[str | int] = []
    for depth, part in enumerate(override.key):
        last = depth == len(override.key) - 1
        here = format_key((*path, part))
        if isinstance(node, dict):
            name = str(part)
            path.append(name)
            if last:
                break
            if name not in node or node[name] is None:
                following = override.key[depth + 1]
                if isinstance(following, int):
                    raise ConfigError(
                        [
                            ConfigIssue(
                                override.source, here, f"is not set, so it has no item {following}; set the whole list"
                            )
                        ]
                    )
                node[name] = {}
                doc.origins[tuple(path)] = override.value.origins[()]
            node = node[name]
        elif isinstance(node, list):
            if not isinstance(part, int) or not 0 <= part < len(node):
                raise ConfigError(
                    [ConfigIssue(override.source, here, f"needs a list index from 0 to {len(node) - 1}, got {part!r}")]
                )
            path.append(part)
            if last:
                break
            node = node[part]
        else:
            parent = format_key(tuple(path)) or "the config"
            raise ConfigError(
                [ConfigIssue(override.source, here, f"cannot set a key inside {parent}, which is {node!r}")]
            )
    doc.graft(tuple(path), override.value)
