"""Copy the benchmarks' result files into README.md (and docs/) between their markers.

A block is::

    <!-- bench/results/NAME.md -->
    ...the file's text, as the benchmark wrote it...
    <!-- end bench/results/NAME.md -->

Run ``make readme`` after a benchmark wrote its file; ``tests/test_readme.py`` fails while a
block and its file disagree, so a number in README is always the latest run's.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BLOCK = re.compile(r"(<!-- (bench/results/[\w.-]+\.md) -->\n)(.*?)(<!-- end \2 -->)", re.DOTALL)


def documents() -> list[Path]:
    """The files whose blocks are kept: README.md and docs/*.md."""
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def filled(text: str) -> str:
    """``text`` with every block's body replaced by its results file."""

    def body(match: re.Match[str]) -> str:
        source = ROOT / match.group(2)
        if not source.is_file():
            raise SystemExit(f"{match.group(2)}: no such results file (run its benchmark)")
        return match.group(1) + source.read_text() + match.group(4)

    return BLOCK.sub(body, text)


def main() -> None:
    changed = 0
    for path in documents():
        if not path.is_file():
            continue
        text = path.read_text()
        new = filled(text)
        if new != text:
            path.write_text(new)
            changed += 1
            print(f"updated {path.relative_to(ROOT)}", file=sys.stderr)
    print(f"{changed} file(s) updated", file=sys.stderr)


if __name__ == "__main__":
    main()
