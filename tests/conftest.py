"""Shared fixtures: the repository root and the shipped config folder; the synthetic MIT push files
(tests/data/mcube_files.py) importable from every test folder."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
sys.path.insert(0, str(ROOT / "tests" / "data"))


@pytest.fixture
def configs() -> Path:
    return CONFIGS


#: Each command's ``--json`` lines on short settings, and the log holding its ``/summary`` (None for
#: commands that write none): what tests/test_docs.py checks against docs/summaries.md and
#: tests/test_summaries.py against the typed summaries, run once for both.
Printed = dict[str, tuple[list[str], Path | None]]


@pytest.fixture(scope="session")
def every_command(tmp_path_factory: pytest.TempPathFactory) -> Printed:
    """Every command run once on short settings (a 5 cm scripted push, two repetitions, ...), with
    the variants whose summaries hold optional keys (a failed exploration, a warned prediction)."""
    import mcube_files as files
    from typer.testing import CliRunner

    from pushcli.cli import app

    runner = CliRunner()
    out = tmp_path_factory.mktemp("commands")
    trials, objects = CONFIGS / "trials", CONFIGS / "objects"
    found: Printed = {}

    def run(name: str, *args: object, log: Path | None = None, code: int = 0) -> None:
        result = runner.invoke(app, [*map(str, args), "--json"])
        assert result.exit_code == code, result.output
        found[name] = [line for line in result.stdout.splitlines() if line.startswith("{")], log

    short = "finger_path=[{to: [0.50, 0.05], speed: 0.03}]"
    run("validate", "validate", objects / "icetea.yaml", objects / "coffee.yaml")
    for name, trial, setting in (
        ("simulate", "predict-icetea.yaml", short),
        ("predict", "predict-icetea.yaml", short),
        ("push", "push-icetea.yaml", "goal=[0.60, 0.05, 0.0]"),
        ("explore", "explore-icetea.yaml", "repetitions=2"),
    ):
        log = out / f"{name}.mcap"
        run(name, name, trials / trial, "--set", setting, "-o", log, log=log)
    # Too short to explore: the run fails (exit 1) with a failure and no estimates file.
    cut = out / "explore-cut.mcap"
    run(
        "explore, failed",
        "explore",
        trials / "explore-icetea.yaml",
        "--set",
        "time_limit=2.0",
        "-o",
        cut,
        log=cut,
        code=1,
    )
    # A finger path that misses the object: predict's summary then has warnings.
    missed, far = out / "missed.mcap", "finger_path=[{to: [0.30, -0.20], speed: 0.05}]"
    run("predict, warned", "predict", trials / "predict-icetea.yaml", "--set", far, "-o", missed, log=missed)
    run("examples", "examples", out / "examples")
    run(
        "model",
        "model",
        objects / "icetea.yaml",
        "--contact",
        "-0.045",
        "0.01",
        "--push",
        "0.02",
        "0",
        "--force",
        "1.3",
        "0",
    )
    replayed = out / "predict.replay.mcap"
    run("replay", "replay", out / "predict.mcap", "--camera-rate", "5", "-o", replayed, log=replayed)
    run("info", "info", out / "simulate.mcap")
    run("analyze", "analyze", out / "push.mcap")
    run("plot", "plot", out / "simulate.mcap", "-o", out / "simulate.png")
    (out / "cut.mcap.part").write_bytes((out / "simulate.mcap").read_bytes()[:-2000])
    run("recover", "recover", out / "cut.mcap.part")
    rect1 = objects / "mcube-rect1.yaml"
    one = files.write_json(out / f"{files.NAME}.json", files.streams("reaction"))
    run(
        "import mcube, one file",
        "import",
        "mcube",
        one,
        "--object",
        rect1,
        "-o",
        out / "one.mcap",
        log=out / "one.mcap",
    )
    (out / "many").mkdir()
    files.write_json(out / "many" / f"{files.NAME}.json", files.streams("applied"))
    files.write_json(out / "many" / "flat.json", files.streams("flat"))
    run("import mcube, several files", "import", "mcube", out / "many", "--object", rect1, "-o", out / "m")
    run("replay, several logs", "replay", out / "simulate.mcap", out / "predict.mcap", "-o", out / "replays")
    run("fit", "fit", out / "one.mcap", "--object", rect1, "-o", out / "fit.yaml")
    sweep = out / "tiny.yaml"
    sweep.write_text(
        f"base: {trials / 'predict-icetea.yaml'}\ntrials: 2\nseed: 0\nvary:\n"
        f"  finger_path: {{grid: [[{{to: [0.50, 0.05], speed: 0.03}}]]}}\n"
        "  robot.sensors.camera.rate: {choice: [5, 15]}\n"
    )
    run("sweep", "sweep", sweep, "--workers", "1", "-o", out / "sweep")
    run("report", "report", out / "sweep", "-o", out / "report.png")
    return found
