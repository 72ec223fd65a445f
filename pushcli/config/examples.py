"""The shipped example configs (objects, robots, trials, sweeps): package data of pushcli, written
into a folder of the user's by ``pushcli examples DIR``.

In the repository they are ``configs/``; ``pushcli/examples`` is a link to it, so the wheel carries
the same files (``pyproject.toml``'s package data). Their relative references (a trial's
``object: ../objects/icetea.yaml``, a sweep's ``base: ../trials/push-icetea.yaml``) hold in the
folder they are written to, which keeps their layout.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path

from pushcli.errors import InputError, PushcliError

#: The folders of the shipped configs, each of one kind.
FOLDERS = ("objects", "robots", "trials", "sweeps")
#: The shipped files: configs, and the example plug-ins the trials name.
SUFFIXES = (".yaml", ".py")


def shipped() -> dict[str, Traversable]:
    """The shipped configs by their path below the examples' root (``trials/push-icetea.yaml``),
    in sorted order.

    Raises
    ------
    PushcliError
        When this installation holds none (a broken install, or a checkout without symlinks).
    """
    root = resources.files("pushcli") / "examples"
    found: dict[str, Traversable] = {}
    for folder in FOLDERS:
        place = root / folder
        if not place.is_dir():
            raise PushcliError(f"this installation of pushcli has no shipped configs ({root}/{folder} is missing)")
        # A trial's plug-ins (docs/plugins.md) sit beside it as Python modules.
        found.update({f"{folder}/{f.name}": f for f in place.iterdir() if f.is_file() and f.name.endswith(SUFFIXES)})
    return dict(sorted(found.items()))


@dataclass(frozen=True)
class Written:
    """What :func:`write_examples` did: each file's path below the folder, and which it replaced."""

    folder: Path
    files: tuple[str, ...]
    overwritten: tuple[str, ...]


def write_examples(folder: Path, force: bool = False) -> Written:
    """Write the shipped configs into ``folder`` (created if need be), in their layout.

    Nothing is written if any of the files exists already, unless ``force``.

    Raises
    ------
    InputError
        For a ``folder`` that is a file, a file that exists (without ``force``) or is a folder, or
        a file that cannot be written; the message names it.
    """
    if folder.exists() and not folder.is_dir():
        raise InputError(f"{folder}: is a file; give a folder for the examples")
    files = shipped()
    targets = {name: folder / name for name in files}
    existing = [name for name, target in targets.items() if target.exists() or target.is_symlink()]
    for name in existing:
        if targets[name].is_dir():
            raise InputError(f"{targets[name]}: is a folder, where the shipped {name} goes")
    if existing and not force:
        more = f" (and {len(existing) - 1} more of the shipped files)" if len(existing) > 1 else ""
        raise InputError(f"{targets[existing[0]]}: exists{more}; --force overwrites the shipped files")
    for name, source in files.items():
        target = targets[name]
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            if target.is_symlink():  # replaced, not written through
                target.unlink()
            target.write_bytes(source.read_bytes())
        except OSError as exc:
            raise InputError(f"{target}: cannot write it ({exc.strerror or exc})") from None
    return Written(folder, tuple(files), tuple(existing))
