"""Import boundaries of docs/architecture.md#packages-and-their-boundaries, checked by parsing every module (ast)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "pushcli"
MODULES = sorted(PACKAGE.rglob("*.py"))

# third-party library -> the only place (file or folder inside pushcli/) allowed to import it
OWNERS = {
    "pydantic": "config",
    "yaml": "config",
    "typer": "cli",
    "click": "cli",
    "pymunk": "sim",
    "mcap": "log",
    "matplotlib": "analysis",
    "h5py": "data",
    "scipy": "robot",
    "rich": "cli",  # presentation: tables, progress
    "gymnasium": "gym",
    "PIL": "gym",  # the environment's rendered view
}
# pushcli subpackage -> pushcli subpackages it must not import (dependency direction)
FORBIDDEN = {
    "model": {"config", "robot", "sim", "analysis", "runner", "sweep", "log", "cli", "gym"},
    "robot": {"sim", "runner", "sweep", "log", "cli", "config", "gym"},
    "sim": {"robot", "runner", "sweep", "cli", "gym"},
    "analysis": {"runner", "sweep", "cli", "sim", "gym"},
    "log": {"runner", "sweep", "cli", "sim", "robot", "gym"},
    "data": {"runner", "sweep", "cli", "sim", "robot", "log", "config", "analysis", "gym"},
    "runner": {"sweep", "cli", "gym"},
    "sweep": {"cli", "gym"},
    "config": {"robot", "sim", "analysis", "runner", "sweep", "log", "data", "cli", "gym"},
    # The Gymnasium environment drives the trial loop (runner) and draws from sweeps' specs (sweep).
    "gym": {"cli"},
}


def imports(path: Path) -> set[str]:
    """Every module name a file imports, anywhere in it (lazy imports included)."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


def area(path: Path) -> str:
    rel = path.relative_to(PACKAGE)
    return rel.parts[0] if len(rel.parts) > 1 else rel.name


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_third_party_libraries_stay_in_their_package(path: Path) -> None:
    for name in imports(path):
        owner = OWNERS.get(name.split(".")[0])
        assert owner is None or area(path) == owner, f"{path.name} imports {name}; only pushcli/{owner} may"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_dependency_direction(path: Path) -> None:
    banned = FORBIDDEN.get(area(path), set())
    for name in imports(path):
        parts = name.split(".")
        if parts[0] == "pushcli" and len(parts) > 1:
            assert parts[1] not in banned, f"{path.relative_to(PACKAGE)} imports {name}"


@pytest.mark.parametrize("path", sorted((PACKAGE / "model").rglob("*.py")), ids=lambda p: p.name)
def test_model_is_numpy_and_stdlib_only(path: Path) -> None:
    for name in imports(path):
        top = name.split(".")[0]
        ok = top in sys.stdlib_module_names or top == "numpy" or name.startswith(("pushcli.model", "pushcli.errors"))
        assert ok, f"model/{path.name} imports {name}"


def test_the_checker_catches_a_violation(tmp_path: Path) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text("def f():\n    import pymunk\n    from pushcli.sim import world\n")
    assert {"pymunk", "pushcli.sim"} <= imports(bad)


HEAVY = ("pymunk", "mcap", "matplotlib")


@pytest.mark.parametrize("argv", [["--help"], ["validate", "configs"]])
def test_light_commands_do_not_import_heavy_libraries(argv: list[str]) -> None:
    code = (
        "import sys\n"
        "from pushcli.cli import app\n"
        f"try:\n    app({argv!r})\nexcept SystemExit:\n    pass\n"
        f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=PACKAGE.parent, capture_output=True, text=True, check=True
    ).stdout
    assert out.strip().splitlines()[-1] == "[]"


MAX_LINES = 500  # the One way through the house issue: no module much over 400-500 lines


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_modules_stay_readable(path: Path) -> None:
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"{path.relative_to(PACKAGE)} has {lines} lines (at most {MAX_LINES})"


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def pushcli_imports(path: Path, known: set[str]) -> set[str]:
    """The pushcli modules a file imports anywhere in it (lazy imports inside functions included):
    ``from package import module`` counts the module."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names if alias.name in known)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for alias in node.names:
                full = f"{node.module}.{alias.name}"
                found.add(full if full in known else node.module)
    return {name for name in found if name in known}


def cycle_in(graph: dict[str, set[str]]) -> list[str] | None:
    """A cycle of the directed graph, as a list of its nodes (the first repeated at the end), or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for child in sorted(graph.get(node, ())):
            if state.get(child) == 1:
                return [*path[path.index(child) :], child]
            if child not in state and (found := visit(child)) is not None:
                return found
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (found := visit(node)) is not None:
            return found
    return None


def test_no_module_imports_itself_through_others() -> None:
    # Lazy imports count too: a cycle broken only by importing inside a function is still one.
    known = {module_name(p) for p in MODULES}
    graph = {module_name(p): pushcli_imports(p, known) - {module_name(p)} for p in MODULES}
    # A package's __init__ is imported before any of its modules: an edge from a module to its own
    # package is not a cycle Python would run into.
    for name, targets in graph.items():
        graph[name] = {t for t in targets if not name.startswith(t + ".")}
    cycle = cycle_in(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle or [])


def test_the_cycle_finder_finds_one() -> None:
    assert cycle_in({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert cycle_in({"a": {"b"}, "b": {"c"}, "c": set()}) is None
