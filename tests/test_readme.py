"""README's measured tables are the benchmarks' latest output (bench/results/, copied in by
``make readme``): a benchmark re-run without updating README, or a table edited by hand, fails here.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MARKER = re.compile(r"<!-- (end )?(bench/results/[\w.-]+\.md) -->")


def _readme_tool():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("bench_readme", ROOT / "bench" / "readme.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_results_block_holds_its_file() -> None:
    tool = _readme_tool()
    for path in tool.documents():
        if path.is_file():
            text = path.read_text()
            assert tool.filled(text) == text, f"{path.name}: a results block differs from its file; run make readme"


def test_markers_pair_up_and_name_existing_files() -> None:
    tool = _readme_tool()
    for path in tool.documents():
        if not path.is_file():
            continue
        open_: list[str] = []
        for match in MARKER.finditer(path.read_text()):
            name = match.group(2)
            if match.group(1):
                assert open_ and open_.pop() == name, f"{path.name}: 'end {name}' without its start"
            else:
                assert (ROOT / name).is_file(), f"{path.name}: {name} does not exist"
                open_.append(name)
        assert not open_, f"{path.name}: {open_} not closed"


def test_every_results_file_is_shown_and_names_its_run() -> None:
    tool = _readme_tool()
    shown = "".join(p.read_text() for p in tool.documents() if p.is_file())
    for result in sorted((ROOT / "bench" / "results").glob("*.md")):
        name = f"bench/results/{result.name}"
        assert f"<!-- {name} -->" in shown, f"{name} is shown nowhere (README or docs/)"
        first = result.read_text().splitlines()[0]
        assert re.match(r"Measured by `make [\w-]+.*` at commit [0-9a-f]{7} on ", first), (
            f"{name}: not from a clean commit: {first}"
        )
