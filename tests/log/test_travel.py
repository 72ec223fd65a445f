"""Logs that travel: a log holds everything ``replay``, ``analyze`` and ``plot`` need, and no absolute
path of the machine it was written on (pushcli/paths.py). A push whose belief is an estimates file
is moved to another folder and the file deleted: replay and analyze give the original metrics, plot
draws it; neither it, nor an imported push, nor a sweep's trial logs hold the test's folder's path."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import pytest
from mcap.reader import make_reader
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import estimates_text, load_estimates, load_trial, load_trial_text, parse_override
from pushcli.log.reader import read_log
from pushcli.paths import portable, portable_text
from pushcli.runner.explore import explore
from pushcli.runner.offline import trial_of
from pushcli.runner.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]
TRIALS = ROOT / "configs" / "trials"
UNIX = 1_460_000_000.25  # the dataset's times are Unix seconds (as tests/log/test_import.py)
NAME = "motion_surface=abs_shape=icetea_a=0_v=20_i=3.000_s=0.389_t=0.000"  # the dataset's naming
runner = CliRunner()


def cli(*args: str | Path) -> dict:  # type: ignore[type-arg]
    """Run ``pushcli ARGS --json``; exit 0 expected; its JSON object."""
    result = runner.invoke(app, [*map(str, args), "--json"])
    assert result.exit_code == 0, result.output
    payload: dict = json.loads(result.stdout)  # type: ignore[type-arg]
    return payload


def texts(log: Path) -> list[str]:
    """Every text a log holds, decompressed: metadata, attachments (names and contents), channels,
    schemas and each message; and its raw bytes (metadata and attachments lie outside the
    compressed chunks)."""
    found = [log.read_bytes().decode("latin-1")]
    with open(log, "rb") as f:
        reader = make_reader(f)
        found += [json.dumps(m.metadata) for m in reader.iter_metadata()]
        found += [a.name + a.data.decode() for a in reader.iter_attachments()]
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            found += [channel.topic, schema.data.decode() if schema else "", message.data.decode()]
    data = read_log(log)  # and as pushcli reads it
    found += [json.dumps(data.metadata), json.dumps(data.messages)]
    return found


def assert_no_path(log: Path, *folders: Path) -> None:
    """No text of ``log`` names any of ``folders`` (as given or resolved)."""
    names = {str(p) for folder in folders for p in (folder, folder.resolve())}
    for text in texts(log):
        for name in names:
            assert name not in text, f"{log.name} holds {name}"


@pytest.fixture(scope="module")
def estimates(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An estimates file of a short exploration of the ice tea box (two repetitions)."""
    folder = tmp_path_factory.mktemp("explore")
    trial = load_trial(TRIALS / "explore-icetea.yaml", [parse_override("repetitions=2")])
    summary = explore(trial, folder / "explore.mcap", seed=0)
    assert summary.success is True
    return folder / "explore.estimates.yaml"


def test_a_push_with_a_belief_file_travels(tmp_path: Path, estimates: Path) -> None:
    here, there = tmp_path / "here", tmp_path / "there"
    here.mkdir()
    belief = shutil.copy(estimates, here / "icetea.estimates.yaml")
    log = here / "push.mcap"
    pushed = cli("push", TRIALS / "push-icetea.yaml", "--set", f"belief={belief}", "-o", log)
    recorded = read_log(log)
    # --json prints the object /summary holds; the log outside the working folder is named by its file.
    assert pushed == recorded.messages["/summary"][0]
    assert pushed["log"] == "push.mcap" == portable(log)
    analyzed = cli("analyze", log)["metrics"]
    replayed = cli("replay", log, "-o", here / "replay.mcap")["metrics"]
    assert analyzed == pushed["metrics"]

    there.mkdir()
    moved = shutil.move(log, there / "moved.mcap")
    shutil.rmtree(here)  # the estimates file and everything else of the run's folder
    assert cli("analyze", moved)["metrics"] == analyzed
    again = cli("replay", moved, "-o", there / "replay.mcap")
    assert again["metrics"] == replayed and again["source"] == "moved.mcap"
    plotted = cli("plot", moved, "-o", there / "moved.png")
    assert Path(plotted["png"]).stat().st_size > 0
    for each in (Path(moved), there / "replay.mcap"):
        assert_no_path(each, tmp_path, estimates.parent, ROOT)


def test_a_logs_config_holds_the_beliefs_estimates(tmp_path: Path, estimates: Path) -> None:
    """The resolved config carries the estimates themselves (value, std, n, spread) and where they came
    from by the file's name: loading it offline reads no file."""
    belief = shutil.copy(estimates, tmp_path / "mine.yaml")
    log = tmp_path / "p.mcap"
    short = "time_limit=1"  # 1 s of the push: its config, not its outcome, is tested here
    cli("push", TRIALS / "push-icetea.yaml", "--set", f"belief={belief}", "--set", short, "-o", log)
    Path(belief).unlink()
    data = read_log(log)
    offline = trial_of(log, data, nominal=False)
    written = load_estimates(estimates)
    assert offline.belief.kind == "file" and offline.belief.path is None
    assert offline.belief.estimates == dataclasses.replace(written, source=None)
    assert offline.belief.model(offline.object) == written.model(offline.object)
    config = data.metadata["config"]
    assert "file: mine.yaml" in config and "log: explore.mcap" in config  # explore.py's source, portable
    assert load_trial_text(config, "log").resolved_yaml == config  # the recorded form is a fixed point


def test_a_trial_may_hold_an_estimates_files_contents(tmp_path: Path, estimates: Path) -> None:
    """``belief:`` takes what an estimates file holds, inline; its problems are located at its keys."""
    header = (
        "name: inline\ntask: push\n"
        f"object: {ROOT}/configs/objects/icetea.yaml\nrobot: {ROOT}/configs/robots/rosie.yaml\n"
        "start: [0.55, 0.05, 0.0]\ngoal: [0.70, -0.12, 0.0]\nbelief:\n"
    )
    lines = [line for line in estimates.read_text().splitlines() if not line.startswith("#")]
    trial = tmp_path / "inline.yaml"
    trial.write_text(header + "".join(f"  {line}\n" for line in lines))
    loaded = load_trial(trial)
    assert loaded.belief.kind == "file"
    assert loaded.belief.estimates == dataclasses.replace(load_estimates(estimates), source=None)
    # A kinetic coefficient above the static one (config/checks.py, check_estimates), at its line.
    at = next(i for i, line in enumerate(lines) if "finger_kinetic" in line)
    lines[at] = "  finger_kinetic: {value: 2.0, std: 0.01, n: 2}"
    trial.write_text(header + "".join(f"  {line}\n" for line in lines))
    result = runner.invoke(app, ["validate", str(trial)])
    assert result.exit_code == 2
    line = header.count("\n") + at + 1
    assert f"{trial}:{line}:" in result.output
    assert "belief.estimates.finger_kinetic.value: kinetic 2.0 > static" in result.output


def test_portable_paths(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    work, outside = tmp_path / "work", tmp_path / "outside"
    work.mkdir()
    monkeypatch.chdir(work)
    assert portable("logs/run.mcap") == "logs/run.mcap"  # relative: as given
    assert portable("../outside/run.mcap") == "../outside/run.mcap"
    assert portable(work / "logs" / "run.mcap") == str(Path("logs") / "run.mcap")  # inside: relative
    assert portable(outside / "run.mcap") == "run.mcap"  # outside: the name
    assert portable_text(f"a.mcap, {outside}/b.mcap,{work}/c.mcap") == "a.mcap, b.mcap,c.mcap"
    assert portable_text("fit, 3 pushes") == "fit, 3 pushes"


def test_a_belief_files_source_is_recorded_without_paths(tmp_path: Path, estimates: Path) -> None:
    """What an estimates file says of where it came from (a fit's ``from``: the paths it was given)
    goes into the log's config with each absolute path made portable."""
    written = load_estimates(estimates)
    obj = load_trial(TRIALS / "push-icetea.yaml").object
    values = {name: getattr(written, name) for name in ("mass", "table_static", "table_kinetic")}
    source = {"command": "fit", "from": f"{tmp_path}/a.mcap, {tmp_path}/b.mcap", "pushes": 2}
    fitted = tmp_path / "fitted.yaml"
    fitted.write_text(estimates_text(obj, values, source, by="fit"))
    trial = load_trial(TRIALS / "push-icetea.yaml", [parse_override(f"belief={fitted}")])
    assert "source: {file: fitted.yaml, command: fit, from: 'a.mcap, b.mcap', pushes: 2}" in trial.resolved_yaml
    assert str(tmp_path) not in trial.resolved_yaml


def test_an_imported_push_travels(tmp_path: Path) -> None:
    """``import mcube`` of a file given by its absolute path, with an absolute object config and -o."""
    sim = tmp_path / "sim.mcap"
    simulate(load_trial(TRIALS / "predict-icetea.yaml"), sim, 0)
    data = read_log(sim)
    content = {
        "tip_pose": [[UNIX + t / 1e9, x, y, 0.0] for t, x, y in data.column("/truth/finger", "t", "x", "y")],
        "ft_wrench": [
            [UNIX + t / 1e9, fx, fy, 0.0] for t, fx, fy in data.column("/sensors/fingertip", "t", "fx", "fy")
        ],
        "object_pose": [[UNIX + t / 1e9, *p] for t, *p in data.column("/truth/object", "t", "x", "y", "theta")],
    }
    source = tmp_path / "data" / f"{NAME}.json"
    source.parent.mkdir()
    source.write_text(json.dumps(content))
    obj = tmp_path / "icetea.yaml"
    shutil.copy(ROOT / "configs" / "objects" / "icetea.yaml", obj)
    log = tmp_path / "imported.mcap"
    radius = "0.008"  # the simulated finger's (configs/robots/rosie.yaml)
    imported = runner.invoke(
        app, ["import", "mcube", str(source), "--object", str(obj), "--probe-radius", radius, "-o", str(log)]
    )
    assert imported.exit_code == 0, imported.output
    summary = read_log(log).messages["/summary"][0]
    assert summary["log"] == "imported.mcap" and summary["source"] == source.name
    moved = tmp_path / "elsewhere" / "moved.mcap"
    moved.parent.mkdir()
    shutil.move(log, moved)
    shutil.rmtree(source.parent)
    obj.unlink()
    first = cli("replay", moved, "-o", tmp_path / "elsewhere" / "replay.mcap", "--open-loop")
    assert first["metrics"]["position_rmse_m"] >= 0.0 and first["source"] == "moved.mcap"
    for each in (moved, tmp_path / "elsewhere" / "replay.mcap"):
        assert_no_path(each, tmp_path, ROOT)


def test_a_sweeps_trial_logs_travel(tmp_path: Path, estimates: Path) -> None:
    """A sweep of the shipped configs written into the test's folder, its trials' belief an estimates
    file: their logs name neither the folder nor the estimates file's path."""
    examples = tmp_path / "ex"
    cli("examples", examples)
    shutil.copy(estimates, examples / "trials" / "icetea.estimates.yaml")
    sweep = examples / "sweeps" / "tiny.yaml"
    sweep.write_text(
        "base: ../trials/push-icetea.yaml\n"
        "trials: 2\n"
        "vary:\n"
        "  time_limit: {grid: [0.5]}\n"  # s: short trials; their logs, not their pushes, are tested
        "  belief: {cycle: [nominal, ../trials/icetea.estimates.yaml]}\n"
    )
    folder = tmp_path / "sweep"
    done = cli("sweep", sweep, "-o", folder, "--workers", "1")
    assert done["completed"] == 2
    logs = sorted((folder / "logs").glob("*.mcap"))
    assert len(logs) == 2
    beliefs = []
    for log in logs:
        assert_no_path(log, tmp_path, estimates.parent, ROOT)
        data = read_log(log)
        assert data.messages["/summary"][0]["log"] == log.name
        beliefs.append(trial_of(log, data, nominal=False).belief.kind)
    assert sorted(beliefs) == ["file", "nominal"]
