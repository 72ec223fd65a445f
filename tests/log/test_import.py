"""``pushcli import mcube``: a push in the MIT push dataset format
(docs/model.md#the-mit-push-dataset), made by the test from a simulated push, converts to a log
whose streams are the file's; repairs are counted; malformed or foreign files and outlines the probe
enters exit 2, among several after the others are converted; the importer reads no file of the
source tree."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import load_trial, load_trial_text
from pushcli.errors import InputError
from pushcli.log.reader import read_log
from pushcli.runner.import_mcube import import_mcube
from pushcli.runner.replay import replay
from pushcli.runner.simulate import simulate
from pushcli.summaries import ImportSummary

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
OBJECT = CONFIGS / "objects" / "icetea.yaml"
UNIX = 1_460_000_000.25  # the dataset's times are Unix seconds
NAME = "motion_surface=abs_shape=icetea_a=0_v=20_i=3.000_s=0.389_t=0.000"  # the dataset's naming
SHARED = ROOT.parent / "shared" / "data" / "mit-push"
runner = CliRunner()


@pytest.fixture(scope="module")
def mcube_file(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:  # type: ignore[type-arg]
    """A simulated push written out in the MCube format (as the dataset would have recorded it)."""
    folder = tmp_path_factory.mktemp("mcube")
    simulate(load_trial(CONFIGS / "trials" / "predict-icetea.yaml"), folder / "sim.mcap", 0)
    data = read_log(folder / "sim.mcap")
    finger = data.column("/truth/finger", "t", "x", "y")
    force = data.column("/sensors/fingertip", "t", "fx", "fy")
    obj = data.column("/truth/object", "t", "x", "y", "theta")
    content = {
        "tip_pose": [[UNIX + t / 1e9, x, y, 0.0] for t, x, y in finger],
        "ft_wrench": [[UNIX + t / 1e9, fx, fy, 0.0] for t, fx, fy in force],
        "object_pose": [[UNIX + t / 1e9, x, y, th] for t, x, y, th in obj],
    }
    path = folder / f"{NAME}.json"
    path.write_text(json.dumps(content))
    return path, content


def invoke(*args: str | Path) -> tuple[int, str]:
    """Exit code and output (stderr and stdout) of ``pushcli import mcube ARGS``; the last stdout in ``printed``."""
    result = runner.invoke(app, ["import", "mcube", *map(str, args)])
    printed.append(result.stdout)
    return result.exit_code, result.output


printed: list[str] = []


def last_json() -> dict:  # type: ignore[type-arg]
    """The JSON object the last command printed on stdout."""
    return json.loads(printed[-1])


def test_round_trip_of_an_mcube_file(tmp_path: Path, mcube_file: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    path, content = mcube_file
    (summary,) = import_mcube([path], OBJECT, tmp_path / "push.mcap", probe_radius=0.008)
    log = read_log(tmp_path / "push.mcap")
    assert log.metadata["command"] == "import"
    truth = log.column("/truth/object", "t", "x", "y", "theta")
    original = np.asarray(content["object_pose"])
    assert truth[:, 0] / 1e9 == pytest.approx(original[:, 0] - UNIX, abs=1e-6)  # shifted to start at 0
    assert truth[:, 1:] == pytest.approx(original[:, 1:], abs=1e-12)
    tips = log.column("/sensors/fingertip", "t", "x", "y", "fx", "fy")
    wrench = np.asarray(content["ft_wrench"])
    assert len(tips) == len(wrench) == summary.fingertip_samples
    # The simulator records the force the finger applies, with no rest to tare by: taken as is.
    assert summary.force == "applied" and summary.force_check["tare_samples"] == 0
    assert summary.force_check["agree_share"] == 1.0
    assert tips[:, 3:] == pytest.approx(wrench[:, 1:3], abs=1e-12)
    assert set(summary.repairs.values()) == {0}
    # The finger touches the box: its centre stays about its radius from the outline.
    assert summary.outline.median_distance_m == pytest.approx(0.008, abs=3e-4)
    assert summary.outline.deepest_depth_m < 5e-4
    # The object poses thinned to the 15 Hz camera: 15.7 s of them.
    camera = log.column("/sensors/camera", "t")
    assert len(camera) == summary.camera_poses and 230 <= len(camera) <= 240
    # A predictor runs on it, and is scored against the file's object poses.
    again = replay(tmp_path / "push.mcap", tmp_path / "replay.mcap", predictor="fused")
    assert again.metrics.position_rmse_m is not None and again.metrics.position_rmse_m < 2e-3


def test_the_imported_config_is_built_from_the_push(tmp_path: Path, mcube_file: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    path, content = mcube_file
    (summary,) = import_mcube([path], OBJECT, tmp_path / "push.mcap", probe_radius=0.008, camera_rate=5.0)
    log = read_log(tmp_path / "push.mcap")
    trial = load_trial_text(log.metadata["config"], "the log")
    assert trial.name == NAME and trial.task == "predict" and trial.object.name == "icetea"
    assert (trial.predictor.type, trial.predictor.contact) == ("paper", "geometry")  # force not trusted
    assert trial.robot.finger.radius == 0.008
    camera = trial.robot.sensors.camera
    assert (camera.rate, camera.latency, camera.position_noise, camera.angle_noise, camera.dropout) == (5.0, 0, 0, 0, 0)
    assert trial.start == pytest.approx(tuple(content["object_pose"][0][1:]))
    assert trial.finger_path[-1].speed == pytest.approx(0.020)  # v=20 mm/s in the name
    # The name's conditions: in the summary, and as comments heading the config the log carries.
    assert summary.meta == {"surface": "abs", "shape": "icetea", "a": 0.0, "v": 20.0, "i": 3.0, "s": 0.389, "t": 0.0}
    assert "# conditions: surface=abs shape=icetea a=0.0 v=20.0 i=3.0 s=0.389 t=0.0" in log.metadata["config"]
    assert log.messages["/summary"][0]["meta"] == summary.meta


def test_repairs_are_made_counted_and_said(tmp_path: Path, mcube_file: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    _, content = mcube_file
    poses = [list(row) for row in content["object_pose"]]
    for i in (100, 400, 401):
        poses[i][0] += 0.020  # stamped 20 ms late (2.4 periods): the next poses step back
    tips = [list(row) for row in content["tip_pose"]]
    tips.insert(51, [tips[50][0], 9.0, 9.0, 0.0])  # a repeated timestamp
    path = tmp_path / "jittered.json"
    path.write_text(json.dumps({**content, "object_pose": poses, "tip_pose": tips}))
    code, output = invoke(path, "--object", OBJECT, "--probe-radius", "0.008", "-o", tmp_path / "j.mcap", "--json")
    assert code == 0, output
    summary = last_json()
    assert summary["repairs"]["object_pose_out_of_order"] == 3 and summary["repairs"]["tip_pose_duplicates"] == 1
    assert "4 samples dropped (out of order or repeated)" in output
    assert (
        "repairs: tip_pose_duplicates 1, object_pose_out_of_order 3" in read_log(tmp_path / "j.mcap").metadata["config"]
    )
    assert summary["object_poses"] == len(poses) - 3


GOOD = [[0, 0, 0, 0], [1, 0, 0, 0]]


def push(tip: list) -> str:  # type: ignore[type-arg]
    """A file whose force and object streams are fine, with the given tip stream."""
    return json.dumps({"tip_pose": tip, "ft_wrench": GOOD, "object_pose": GOOD}, allow_nan=True)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("not json at all", "not a JSON or HDF5 file"),
        (json.dumps({"poses": []}), "not an MIT push dataset file"),
        (json.dumps([1, 2, 3]), "not an MIT push dataset file"),
        (push([[0, 0, 0, 0]]), "at least two"),
        (push([[0, 0, 0], [1, 0, 0]]), "tip_pose[0] must be four numbers"),
        (push([[1, 0, 0, 0], [0, 0, 0, 0]]), "tip_pose has 1 of 2 samples out of time order"),
        (push([[0, 0, 0, 0], [1, float("nan"), 0, 0]]), "not a finite number"),
    ],
)
def test_malformed_and_foreign_files_exit_2(tmp_path: Path, text: str, words: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(text)
    code, output = invoke(path, "--object", OBJECT, "-o", tmp_path / "b.mcap")
    assert code == 2, output
    assert words in output and "Traceback" not in output
    assert output.startswith(f"{path}: ") and len(output.strip().splitlines()) == 1
    assert not (tmp_path / "b.mcap").exists()


def moved_into_the_probe(content: dict, shift: float) -> str:  # type: ignore[type-arg]
    """The file with its object poses moved ``shift`` m along -x: onto the probe pushing its -x face."""
    poses = [[t, x - shift, y, th] for t, x, y, th in content["object_pose"]]
    return json.dumps({**content, "object_pose": poses})


def test_an_outline_the_probe_enters_exits_2_with_the_depth(tmp_path: Path, mcube_file: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    _, content = mcube_file
    path = tmp_path / "inside.json"
    path.write_text(moved_into_the_probe(content, 0.01))
    code, output = invoke(path, "--object", OBJECT, "--probe-radius", "0.008", "-o", tmp_path / "x.mcap")
    assert code == 2, output
    assert re.search(re.escape(f"{path}: the probe centre goes ") + r"10\.\d mm inside the object's outline", output)
    assert "(icetea, " in output and not (tmp_path / "x.mcap").exists()


def test_of_several_pushes_a_refused_one_is_reported_the_others_written(
    tmp_path: Path,
    mcube_file: tuple[Path, dict],  # type: ignore[type-arg]
) -> None:
    path, content = mcube_file
    pushes = tmp_path / "pushes"
    (pushes / "more").mkdir(parents=True)
    shutil.copy(path, pushes / "a.json")
    (pushes / "b.json").write_text(moved_into_the_probe(content, 0.01))
    (pushes / "c.json").write_text("not a push")
    shutil.copy(path, pushes / "more" / "a.json")  # the same name again
    out = tmp_path / "logs"
    code, output = invoke(pushes, "--object", OBJECT, "--probe-radius", "0.008", "-o", out, "--json")
    assert code == 2, output
    assert sorted(p.name for p in out.iterdir()) == ["a-2.mcap", "a.mcap"]  # nothing lost, nothing overwritten
    assert read_log(out / "a-2.mcap").column("/truth/object", "x").shape == (len(content["object_pose"]), 1)
    assert re.search(re.escape(f"refused  {pushes / 'b.json'}: the probe centre goes ") + r"10\.\d mm inside", output)
    assert f"refused  {pushes / 'c.json'}: not a JSON or HDF5 file" in output
    assert f"imported 2 of 4 pushes into {out}/, 2 refused" in output
    lines = [json.loads(line) for line in printed[-1].splitlines()]  # JSON Lines: a push a line, then the total
    assert len(lines) == 5 and all(line["command"] == "import" for line in lines)
    assert [r.get("error", "") == "" for r in lines[:4]] == [True, False, False, True]
    total = lines[4]["aggregate"]
    assert (total["pushes"], total["imported"], total["refused"], total["log"]) == (4, 2, 2, str(out))


def test_members_of_a_zip_archive_import(tmp_path: Path, mcube_file: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    path, _ = mcube_file
    archive = tmp_path / "icetea.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        zf.write(path, f"icetea/{path.name}")
    code, output = invoke(archive, "--object", OBJECT, "--probe-radius", "0.008", "-o", tmp_path / "out")
    assert code == 0, output
    log = read_log(tmp_path / "out" / f"{NAME}.mcap")
    # The archive lies outside the working folder: the log names it by its file name (pushcli/paths.py).
    assert log.messages["/summary"][0]["source"] == f"{archive.name}:icetea/{path.name}"
    assert log.messages["/summary"][0]["meta"]["v"] == 20.0


def test_several_pushes_go_to_a_timestamped_folder_by_default(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    mcube_file: tuple[Path, dict],  # type: ignore[type-arg]
) -> None:
    path, _ = mcube_file
    monkeypatch.chdir(tmp_path)
    code, output = invoke(path, path, "--object", OBJECT, "--probe-radius", "0.008")
    assert code == 0, output
    (folder,) = (tmp_path / "logs").glob("mcube-*")
    assert [p.name for p in folder.iterdir()] == [f"{NAME}.mcap"]  # the same file twice is one push
    code, output = invoke(path, path.parent, "--object", OBJECT, "-o", tmp_path / "one.mcap")
    assert code == 2 and "with several pushes -o is a folder" in output


def test_bad_settings_and_a_bad_object_config_exit_2(tmp_path: Path, mcube_file: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    path, _ = mcube_file
    assert invoke(path, "--object", OBJECT, "--probe-radius", "0")[0] == 2
    code, output = invoke(path, "--object", CONFIGS / "trials" / "predict-icetea.yaml")
    assert code == 2 and "expected an object config" in output
    code, output = invoke(tmp_path / "nowhere", tmp_path / "elsewhere", "--object", OBJECT)
    assert code == 2 and "nowhere: no such file or folder" in output


def test_the_import_reads_no_file_of_the_source_tree(tmp_path: Path, mcube_file: tuple[Path, dict]) -> None:  # type: ignore[type-arg]
    """Run from elsewhere with the object config copied out: no path under the repository's configs/
    is opened (a wheel install has none)."""
    path, _ = mcube_file
    shutil.copy(OBJECT, tmp_path / "object.yaml")
    code = f"""
import sys
opened = []
sys.addaudithook(lambda event, args: opened.append(str(args[0])) if event == "open" else None)
from pathlib import Path
from pushcli.runner.import_mcube import import_mcube
import_mcube([Path({str(path)!r})], Path("object.yaml"), Path("push.mcap"), probe_radius=0.008)
print("\\n".join(opened))
"""
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True)
    opened = [(tmp_path / p).resolve() for p in result.stdout.splitlines() if p and not p.isdigit()]
    assert (tmp_path / "object.yaml").resolve() in opened and (tmp_path / "push.mcap").exists()
    assert not [p for p in opened if p.is_relative_to(CONFIGS) or (p.is_relative_to(ROOT) and p.suffix == ".yaml")]


# --- the shared copies of the dataset -------------------------------------------------------------

CONFIG_OF = {"rect1": "mcube-rect1", "ellip1": "mcube-ellip1", "ellip3": "mcube-ellip3", "hex": "mcube-hex"}


@pytest.mark.skipif(not SHARED.is_dir(), reason=f"no shared copy of the dataset at {SHARED}")
def test_every_shared_push_imports(tmp_path: Path) -> None:
    """All 82: the 32 plywood JSON with mcube-rect1, the 50 ABS HDF5 with their shape's config."""
    pytest.importorskip("h5py")
    code, output = invoke(
        SHARED / "plywood-rect1", "--object", CONFIGS / "objects" / "mcube-rect1.yaml", "-o", tmp_path
    )
    assert code == 0 and "imported 32 of 32 pushes" in output, output
    abs_files = sorted((SHARED / "abs").rglob("*.h5"))
    for shape, config in CONFIG_OF.items():
        files = [p for p in abs_files if f"_shape={shape}_" in p.name]
        results = import_mcube(files, CONFIGS / "objects" / f"{config}.yaml", tmp_path / shape)
        assert [type(r) for r in results] == [ImportSummary] * len(files)
        imported = [r for r in results if isinstance(r, ImportSummary)]
        assert all(r.outline.deepest_depth_m < 0.003 and r.force != "applied" for r in imported)
    assert len(list(tmp_path.rglob("*.mcap"))) == 82


def test_an_imported_push_is_predicted_open_loop_and_fits_the_same_from_file_and_log(
    tmp_path: Path,
    mcube_file: tuple[Path, dict],  # type: ignore[type-arg]
) -> None:
    pytest.importorskip("scipy")
    from pushcli.runner.fit import read_pushes, run_fit

    path, content = mcube_file
    log = tmp_path / "push.mcap"
    assert invoke(path, "--object", OBJECT, "-o", log, "--probe-radius", "0.008")[0] == 0
    truth = np.array(content["object_pose"])[:, 1:4]
    moved = float(np.hypot(*(truth[-1, :2] - truth[0, :2])))
    assert moved > 0.05  # the simulated push moves the box (predict-icetea: 9 cm of finger travel)
    for kind in ("paper", "fused"):
        summary = replay(log, tmp_path / f"{kind}.mcap", kind, None, None, open_loop=True)
        assert summary.camera_poses == 1 and summary.contact == "geometry"
        m = summary.metrics
        # Predicted from the probe alone through the nominal model: the whole 9 cm followed to
        # within a fifth of it (the ellipsoid's known turning error, README Prediction), far from
        # the no-motion answer.
        assert m.final_position_error_m is not None and m.final_position_error_m < 0.2 * moved, (kind, m)
    # The fit reads the dataset file as the importer does: the same pushes, the same result.
    from_file, from_log = read_pushes([path]), read_pushes([log])
    np.testing.assert_allclose(from_file[0].tips, from_log[0].tips, atol=1e-8)
    np.testing.assert_allclose(from_file[0].poses, from_log[0].poses, atol=1e-8)
    a = run_fit([path], OBJECT, probe_radius=0.008)[1].parameters
    b = run_fit([log], OBJECT, probe_radius=0.008)[1].parameters
    assert a.m_max_scale == pytest.approx(b.m_max_scale, rel=1e-5) and a.finger_mu == pytest.approx(
        b.finger_mu, rel=1e-4
    )


# --- a file of another shape than the object config's ---------------------------------------------


def test_a_push_named_for_another_shape_is_refused_though_its_outline_fits(tmp_path: Path) -> None:
    """A rect1 push (tests/data/mcube_files.py: its -x face pushed) read with mcube-rect2, whose
    x extent (0.08991 m) is rect1's (0.090 m) to 0.1 mm: the outline check passes it, the name
    does not. A file without shape= in its name is judged by its outline alone."""
    from mcube_files import NAME as RECT1_NAME
    from mcube_files import streams, write_json

    from pushcli.config import load_object
    from pushcli.runner.fit import read_pushes

    named = write_json(tmp_path / f"{RECT1_NAME}.json", streams())
    rect2 = CONFIGS / "objects" / "mcube-rect2.yaml"
    code, output = invoke(named, "--object", rect2, "-o", tmp_path / "x.mcap")
    assert code == 2 and not (tmp_path / "x.mcap").exists(), output
    assert output.startswith(f"{named}: a push of shape rect1 (its name says shape=rect1), but the object config ")
    assert f"{rect2} is 'mcube-rect2', of shape rect2: give the rect1 object" in output
    unnamed = write_json(tmp_path / "by-hand.json", streams())
    assert invoke(unnamed, "--object", rect2, "-o", tmp_path / "y.mcap")[0] == 0  # the outline fits
    code, output = invoke(named, "--object", CONFIGS / "objects" / "mcube-rect1.yaml", "-o", tmp_path / "z.mcap")
    assert code == 0, output
    with pytest.raises(InputError, match="a push of shape rect1"):  # fit reads dataset files the same way
        read_pushes([named], load_object(rect2), rect2)
    assert len(read_pushes([named, unnamed], load_object(CONFIGS / "objects" / "mcube-rect1.yaml"))) == 2


def test_of_several_pushes_those_of_another_shape_are_refused_the_others_imported(tmp_path: Path) -> None:
    from mcube_files import NAME as RECT1_NAME
    from mcube_files import streams, write_json

    folder = tmp_path / "pushes"
    folder.mkdir()
    write_json(folder / f"{RECT1_NAME}.json", streams())
    write_json(folder / f"{RECT1_NAME.replace('shape=rect1', 'shape=rect2')}.json", streams())
    out = tmp_path / "logs"
    code, output = invoke(folder, "--object", CONFIGS / "objects" / "mcube-rect2.yaml", "-o", out)
    assert code == 2, output
    assert f"refused  {folder / RECT1_NAME}.json: a push of shape rect1" in output
    assert f"imported 1 of 2 pushes into {out}/, 1 refused" in output


def test_a_real_push_replayed_shows_the_probe_and_the_predicted_outline(
    tmp_path: Path,
    mcube_file: tuple[Path, dict],  # type: ignore[type-arg]
) -> None:
    """An imported push replayed open loop (as `pushcli replay --open-loop` then `pushcli plot`): its
    figure draws the probe's measured path (the data has no finger truth) and the prediction's
    outlines, and its title gives the prediction's final error."""
    import matplotlib.pyplot as plt

    from pushcli.analysis.plots import draw_run
    from pushcli.runner.offline import figure_inputs

    import_mcube([mcube_file[0]], OBJECT, tmp_path / "push.mcap", probe_radius=0.008)
    summary = replay(tmp_path / "push.mcap", tmp_path / "push.replay.mcap", open_loop=True)
    scene, streams, _ = figure_inputs(tmp_path / "push.replay.mcap")
    fingertip = read_log(tmp_path / "push.mcap").messages["/sensors/fingertip"]
    assert streams.finger_measured and len(streams.finger_path) == len(fingertip)
    error = summary.metrics.final_position_error_m
    assert error is not None
    assert scene.outcome.startswith(f"prediction's final error {1000 * error:.1f} mm")
    fig = draw_run(scene, streams)
    legend = fig.axes[0].get_legend()
    names = [text.get_text() for text in legend.get_texts()]
    assert {"finger path (measured)", "object (prediction)", "object (truth)"} <= set(names)
    assert not {"table edge", "arm reach", "arm base"} & set(names)  # the imported table and arm lie outside
    plt.close(fig)


def test_the_api_imports_and_fits_as_the_commands_do(
    tmp_path: Path,
    mcube_file: tuple[Path, dict],  # type: ignore[type-arg]
) -> None:
    """``pushcli.import_mcube`` and ``pushcli.fit`` (docs/api.md#fit-and-import_mcube) give the
    commands' summaries and files, to the last bit but the clock."""
    pytest.importorskip("scipy")
    import pushcli

    path, _ = mcube_file
    [imported] = pushcli.import_mcube([path], OBJECT, tmp_path / "api.mcap", probe_radius=0.008)
    assert isinstance(imported, ImportSummary)
    assert invoke(path, "--object", OBJECT, "-o", tmp_path / "cli.mcap", "--probe-radius", "0.008", "--json")[0] == 0
    cli = last_json()
    assert {**imported.to_json(), "log": None, "wall_time_s": 0} == {**cli, "log": None, "wall_time_s": 0}
    fitted = pushcli.fit([tmp_path / "api.mcap"], OBJECT, fit=["scale"], probe_radius=0.008, out=tmp_path / "a.yaml")
    args = ["fit", str(tmp_path / "api.mcap"), "--object", str(OBJECT), "--fit", "scale", "--probe-radius", "0.008"]
    result = runner.invoke(app, [*args, "-o", str(tmp_path / "b.yaml"), "--json"])
    assert result.exit_code == 0, result.stderr
    by_cli = json.loads(result.stdout)
    ours = fitted.summary
    for summary in (ours, by_cli):
        del summary["wall_time_s"], summary["belief"]
    assert ours == by_cli and list(fitted.estimates) == ["m_max_scale"]
    assert fitted.belief == tmp_path / "a.yaml"
    assert (tmp_path / "a.yaml").read_text() == (tmp_path / "b.yaml").read_text()
