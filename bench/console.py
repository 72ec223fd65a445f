"""README's console examples, run as a user runs them: each into ``bench/results/console-NAME.md``.

Every example runs the installed ``pushcli`` in a scratch folder holding a copy of ``configs/``, so
its paths read as README's do; what it prints (stdout and stderr, as a terminal of 100 columns
shows them) is the example. ``make readme`` runs them and copies them into README.md. The real
pushes' example needs the dataset: ``make bench-real-console``.

Usage: ``python bench/console.py [NAME...]`` (default: all).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from tables import ROOT, Tables

# A config with two mistakes, for the validate example (README, Config files).
BAD_OBJECT = """\
name: bad
shape: {type: rectangle, size: [0.09, 0.09]}
height: 0.23
mass: -0.4
frction:
  table: {static: 0.3, kinetic: 0.27}
"""

# An object written in centimetres and grams: valid, and warned of (README, Config files).
CM_G_OBJECT = """\
name: box-cm
shape: {type: rectangle, size: [12, 8]}
height: 0.1
mass: 300
friction:
  table: {static: 0.3, kinetic: 0.27}
  finger: {static: 0.6, kinetic: 0.5}
"""

# A sweep's progress lines (one per finished trial without a terminal, and the bar): a terminal
# shows them in place, so the example leaves them out.
PROGRESS = re.compile(r"^sweep (\d+/\d+, \d+ failed, |━)")

EXAMPLES: dict[str, list[str]] = {
    "model": ["pushcli model configs/objects/icetea.yaml --contact -0.045 0.01 --push 0.02 0 --force 1.3 0"],
    "explore": ["pushcli explore configs/trials/explore-icetea.yaml -o logs/explore-icetea.mcap"],
    "validate": ["pushcli validate configs/objects/bad.yaml"],
    "validate-warn": ["pushcli validate box.yaml"],
    "sweep": ["pushcli sweep configs/sweeps/push-random.yaml --set trials=12 -o logs/sweeps/push-random-12"],
    "sweep-camera": [
        "pushcli sweep configs/sweeps/predict-camera.yaml -o logs/sweeps/predict-camera",
        "pushcli report logs/sweeps/predict-camera --by predictor.type",
    ],
    "sweep-beliefs": [
        "pushcli sweep configs/sweeps/push-beliefs.yaml -o logs/sweeps/push-beliefs",
        "pushcli report logs/sweeps/push-beliefs --metric time_to_goal_s",
    ],
}


def run(commands: list[str], work: Path, env: dict[str, str] | None = None, shorten: tuple[str, ...] = ()) -> str:
    """The commands' transcript, as a console block. ``env``: variables beside the environment's;
    a command that starts with one of ``shorten`` shows its first and last lines only."""
    exe = Path(sys.executable).parent / "pushcli"
    variables = {**os.environ, "COLUMNS": "100", "TERM": "dumb", **(env or {})}
    lines = []
    for command in commands:
        done = subprocess.run(
            command.replace("pushcli ", f"{exe} ", 1),
            shell=True,
            cwd=work,
            env=variables,
            capture_output=True,
            text=True,
        )
        out = [line for line in (done.stdout + done.stderr).rstrip().splitlines() if not PROGRESS.match(line)]
        if command.startswith(shorten) and len(out) > 3:
            out = [out[0], "...", out[-1]]
        lines += [f"$ {command}", *(line.rstrip().replace(f"{work}/", "") for line in out)]
        if done.returncode != 0:
            lines.append(f"(exit {done.returncode})")
    return "```console\n" + "\n".join(lines) + "\n```"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help=f"examples to run: {', '.join(EXAMPLES)} (default all)")
    args = parser.parse_args()
    unknown = sorted(set(args.names) - set(EXAMPLES))
    if unknown:
        parser.error(f"no example {', '.join(unknown)} (there are {', '.join(EXAMPLES)})")
    for name in args.names or EXAMPLES:
        with tempfile.TemporaryDirectory() as tmp:
            work = Path(tmp)
            shutil.copytree(ROOT / "configs", work / "configs")
            (work / "configs" / "objects" / "bad.yaml").write_text(BAD_OBJECT)
            (work / "box.yaml").write_text(CM_G_OBJECT)
            (work / "logs").mkdir()
            tables = Tables(f"console-{name}", "make readme")
            tables.text(run(EXAMPLES[name], work))
            tables.write()


if __name__ == "__main__":
    main()
