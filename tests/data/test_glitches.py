"""Samples that cannot be physical (docs/import-checks.md): synthetic glitches of each kind on
copies of shared pushes (JSON and HDF5), each dropped and counted or refused with exit 2 through
``pushcli import mcube``; ``fit`` reads them as import does; the shared files read bit for bit
the same with the checks on and off wherever nothing was dropped."""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from mcube_files import RADIUS, direction, streams, write_h5, write_json
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import load_object
from pushcli.data import check_outline, drop_inside, find_pushes, read_push
from pushcli.data.files import load_streams
from pushcli.data.glitches import FORCE_CEILING, FROZEN_RUN, KINDS, SHARE, deviation, frozen
from pushcli.errors import InputError
from pushcli.log.reader import read_log

ROOT = Path(__file__).resolve().parents[2]
OBJECTS = ROOT / "configs" / "objects"
SHARED = ROOT.parent / "shared" / "data" / "mit-push"
JSON_PUSH = (
    SHARED / "plywood-rect1" / "val" / "motion_surface=plywood_shape=rect1_a=0_v=100_i=0.000_s=0.300_t=0.000.json"
)
H5_PUSH = SHARED / "abs" / "train" / "motion_surface=abs_shape=ellip1_a=0_v=100_i=0.000_s=0.075_t=0.349.h5"
OBJECT_OF = {JSON_PUSH: OBJECTS / "mcube-rect1.yaml", H5_PUSH: OBJECTS / "mcube-ellip1.yaml"}
needs_shared = pytest.mark.skipif(not SHARED.is_dir(), reason=f"no shared copy of the dataset at {SHARED}")
runner = CliRunner()

Edit = Callable[[dict[str, np.ndarray]], None]


def edited(source: Path, folder: Path, edit: Edit) -> Path:
    """A copy of ``source`` in ``folder``, in its format (JSON or HDF5), its streams changed by ``edit``."""
    data = {key: np.asarray(value, dtype=float) for key, value in load_streams(source).items()}
    edit(data)
    out = folder / source.name
    if source.suffix == ".h5":
        pytest.importorskip("h5py")
        return write_h5(out, data)
    return write_json(out, data)


def imported(path: Path, tmp_path: Path) -> tuple[int, str, dict | None]:  # type: ignore[type-arg]
    """Exit code, output and (when it succeeded) the ``--json`` summary of ``pushcli import mcube``."""
    log = tmp_path / "push.mcap"
    result = runner.invoke(
        app, ["import", "mcube", str(path), "--object", str(OBJECT_OF[_original(path)]), "-o", str(log), "--json"]
    )
    summary = json.loads(result.stdout) if result.exit_code == 0 else None
    return result.exit_code, result.output, summary


def _original(path: Path) -> Path:
    return JSON_PUSH if path.suffix == ".json" else H5_PUSH


def middle(data: dict[str, np.ndarray], key: str) -> int:
    return len(data[key]) // 2


def implausible(summary: dict) -> dict[str, int]:  # type: ignore[type-arg]
    """The summary's glitch counts that are not zero."""
    kinds = {f"{s}_{kind}" for s, names in KINDS.items() for kind in names}
    return {key: n for key, n in summary["repairs"].items() if key in kinds and n}


def y_1e308(d: dict[str, np.ndarray]) -> None:
    d["object_pose"][middle(d, "object_pose"), 2] = 1e308


def tip_teleport(d: dict[str, np.ndarray]) -> None:
    d["tip_pose"][middle(d, "tip_pose"), 1] += 1.0


def turn_3rad(d: dict[str, np.ndarray]) -> None:
    d["object_pose"][middle(d, "object_pose"), 3] += 3.0


def force_1e6(d: dict[str, np.ndarray]) -> None:
    d["ft_wrench"][middle(d, "ft_wrench"), 1] = 1e6


def force_spike(d: dict[str, np.ndarray]) -> None:
    d["ft_wrench"][middle(d, "ft_wrench"), 2] += 60.0  # within the range, far beyond this push's force


def object_short_run(d: dict[str, np.ndarray]) -> None:
    k = middle(d, "object_pose")
    d["object_pose"][k : k + 3, 1] += 0.02  # three poses 2 cm off (a marker swap) that come back


def object_frozen(d: dict[str, np.ndarray]) -> None:
    obj = d["object_pose"]
    moving = np.flatnonzero(np.hypot(*np.diff(obj[:, 1:3], axis=0).T) > 2e-4)  # poses while the plate moves
    k = int(moving[len(moving) // 2])
    obj[k + 1 : k + 1 + 2 * FROZEN_RUN, 1:] = obj[k, 1:]  # the tracker holds its last pose for 20 poses


@needs_shared
@pytest.mark.parametrize("source", [JSON_PUSH, H5_PUSH], ids=["json", "hdf5"])
@pytest.mark.parametrize(
    ("edit", "kind", "count"),
    [
        (y_1e308, "object_pose_magnitude", 1),
        (tip_teleport, "tip_pose_speed", 1),
        (turn_3rad, "object_pose_angle", 1),
        (force_1e6, "ft_wrench_range", 1),
        (force_spike, "ft_wrench_spike", 1),
        (object_short_run, "object_pose_speed", 3),
        (object_frozen, "object_pose_frozen", None),
    ],
)
def test_a_lone_glitch_is_dropped_and_counted(
    tmp_path: Path, source: Path, edit: Edit, kind: str, count: int | None
) -> None:
    clean = read_push(source)
    path = edited(source, tmp_path, edit)
    if count is None:  # frozen: the repeats that are left once the poses out of time order are dropped
        unchecked = read_push(path, glitch_checks=False).obj
        held = np.all(unchecked[1:, 1:] == unchecked[:-1, 1:], axis=1)
        count = int(held.sum())
        assert count >= FROZEN_RUN
    code, output, summary = imported(path, tmp_path)
    assert code == 0, output
    assert summary is not None
    before = {key: n for key, n in clean.repairs.items() if key in implausible(summary)}
    assert {key: n - before.get(key, 0) for key, n in implausible(summary).items() if n - before.get(key, 0)} == {
        kind: count
    }
    assert f"{kind} {count + before.get(kind, 0)}" in output and "implausible" in output
    log = read_log(tmp_path / "push.mcap")
    assert f"{kind} {count + before.get(kind, 0)}" in log.metadata["config"]  # the log's metadata says it too
    assert log.messages["/summary"][0]["repairs"][kind] == count + before.get(kind, 0)
    # The log holds none of it: its streams are the clean file's, less the dropped samples.
    truth = log.column("/truth/object", "x", "y", "theta")
    tips = log.column("/sensors/fingertip", "x", "y", "fx", "fy")
    np.testing.assert_array_less(np.abs(truth[:, :2] - np.median(clean.obj[:, 1:3], axis=0)), 0.2)
    assert np.abs(np.diff(np.unwrap(truth[:, 2]))).max() < 0.2
    np.testing.assert_array_less(np.abs(tips[:, :2] - np.median(clean.tip[:, 1:3], axis=0)), 0.2)
    assert np.hypot(tips[:, 2], tips[:, 3]).max() < FORCE_CEILING
    if kind.startswith("ft_wrench"):
        assert summary["fingertip_samples"] <= len(clean.wrench) - count
    elif kind.startswith("object_pose"):
        assert summary["object_poses"] == len(clean.obj) - count


def tip_step(d: dict[str, np.ndarray]) -> None:
    d["tip_pose"][middle(d, "tip_pose") :, 1] += 0.05  # 5 cm, and stays there


def turn_step(d: dict[str, np.ndarray]) -> None:
    d["object_pose"][middle(d, "object_pose") :, 3] += 1.0  # 1 rad between two poses, and stays


def object_long_run(d: dict[str, np.ndarray]) -> None:
    k = middle(d, "object_pose")
    d["object_pose"][k : k + 6, 2] += 0.03  # six poses 3 cm off: too long to be told from a move


def many_spikes(d: dict[str, np.ndarray]) -> None:
    d["object_pose"][10::10, 2] += 0.05  # one pose in ten


@needs_shared
@pytest.mark.parametrize("source", [JSON_PUSH, H5_PUSH], ids=["json", "hdf5"])
@pytest.mark.parametrize(
    ("edit", "says"),
    [
        (tip_step, r"tip_pose\[(\d+)\] = \[[-\d., e+]+\] jumps to a position at [\d.]+ m/s .* does not come back"),
        (turn_step, r"object_pose\[(\d+)\] = \[[-\d., e+]+\] jumps in angle at [\d.]+ rad/s .* does not come back"),
        (object_long_run, r"object_pose\[(\d+)\] = \[[-\d., e+]+\] jumps to a position at"),
        (
            many_spikes,
            rf"object_pose has \d+ of \d+ samples that cannot be physical \(speed \d+; more than {SHARE:.0%}\), "
            r"the first object_pose\[(\d+)\]",
        ),
    ],
)
def test_a_step_or_too_many_glitches_is_refused_naming_the_sample(
    tmp_path: Path, source: Path, edit: Edit, says: str
) -> None:
    path = edited(source, tmp_path, edit)
    code, output, _ = imported(path, tmp_path)
    assert code == 2, output
    assert "Traceback" not in output and len(output.strip().splitlines()) == 1
    assert str(path) in output
    found = re.search(says, output)
    assert found, output
    stream = "tip_pose" if edit is tip_step else "object_pose"
    data = {key: np.asarray(v, dtype=float) for key, v in load_streams(path).items()}
    i = int(found.group(1))  # the index is the file's row, its value the file's
    assert f"{data[stream][i, 1]:.6g}" in output
    assert not (tmp_path / "push.mcap").exists()


@needs_shared
def test_fit_reads_a_glitched_file_as_import_does(tmp_path: Path) -> None:
    from pushcli.runner.fit import read_pushes

    obj = load_object(OBJECTS / "mcube-rect1.yaml")
    (clean,) = read_pushes([JSON_PUSH], obj)
    (glitched,) = read_pushes([edited(JSON_PUSH, tmp_path, tip_teleport)], obj)
    # The tip's sample is dropped: the probe interpolated at the force samples moves by less than its noise.
    assert glitched.tips.shape == clean.tips.shape
    assert np.abs(glitched.tips[:, 1:3] - clean.tips[:, 1:3]).max() < 1e-4
    (turned,) = read_pushes([edited(JSON_PUSH, tmp_path, turn_3rad)], obj)
    assert len(turned.poses) == len(clean.poses) - 1
    with pytest.raises(InputError, match="does not come back"):
        read_pushes([edited(JSON_PUSH, tmp_path, tip_step)], obj)


def test_the_probe_deep_inside_a_pose_is_dropped(tmp_path: Path) -> None:
    """A pose that puts the probe 12 mm inside the plate (beyond what late timestamps explain)."""
    rect1 = load_object(OBJECTS / "mcube-rect1.yaml").shape
    data = streams()
    data["object_pose"][200, 1:3] -= 0.012 * direction()
    push = read_push(
        write_json(tmp_path / "deep.json", data), glitch_checks=False
    )  # the speed check would drop it first
    kept = drop_inside(push, rect1, RADIUS)
    assert kept.repairs["object_pose_inside"] == 1 and len(kept.obj) == len(push.obj) - 1
    assert check_outline(kept, rect1, RADIUS).deepest_depth < 0.001
    data["object_pose"][150:250, 1:3] -= 0.012 * direction()  # a run: the outline check's refusal says why
    many = read_push(write_json(tmp_path / "many.json", data), glitch_checks=False)
    with pytest.raises(InputError, match="mm inside the object's outline"):
        drop_inside(many, rect1, RADIUS)


def test_poses_at_rest_may_repeat_a_tracker_holding_a_moving_pose_may_not() -> None:
    data = streams()
    obj, tip = data["object_pose"], data["tip_pose"]
    assert not frozen(obj, tip).any()  # exact poses at rest, before and after the push
    k = 200  # while the probe pushes
    obj[k + 1 : k + 16, 1:] = obj[k, 1:]
    np.testing.assert_array_equal(np.flatnonzero(frozen(obj, tip)), np.arange(k + 1, k + 16))


def test_a_run_of_three_is_a_glitch_a_run_of_four_moves_the_median() -> None:
    values = np.zeros((30, 1))
    values[10:13] = 1.0
    assert np.flatnonzero(deviation(values) > 0.5).tolist() == [10, 11, 12]
    values[20:24] = 1.0
    assert not (deviation(values)[18:26] > 0.5).any()  # four: the step check sees it


@needs_shared
def test_shared_files_read_the_same_with_and_without_the_checks_where_nothing_is_dropped() -> None:
    """Bit for bit, so their outline checks and fits are unchanged; where a sample is dropped
    (single force spikes in the ABS rect1 files: docs/import-checks.md), only that sample differs."""
    sources = find_pushes([SHARED / "plywood-rect1", SHARED / "abs"])
    assert len(sources) == 82
    untouched = 0
    for source in sources:
        on, off = read_push(source), read_push(source, glitch_checks=False)
        dropped = {key: n for key, n in on.repairs.items() if key not in off.repairs and n}
        assert set(dropped) <= {"ft_wrench_spike"}, (source, dropped)
        np.testing.assert_array_equal(on.tip, off.tip)
        np.testing.assert_array_equal(on.obj, off.obj)
        assert on.force == off.force
        if dropped:
            assert len(off.wrench) - len(on.wrench) == dropped["ft_wrench_spike"] <= 3
            assert np.isin(on.wrench[:, 0], off.wrench[:, 0]).all()
            continue
        untouched += 1
        np.testing.assert_array_equal(on.wrench, off.wrench)
        np.testing.assert_equal(on.force_check, off.force_check)  # nan where the force has no direction
        shape = "rect1" if "plywood" in str(source) else str(source).split("shape=")[1].split("_")[0]
        outline = load_object(OBJECTS / f"mcube-{shape}.yaml").shape
        assert drop_inside(on, outline, RADIUS) is on
        np.testing.assert_equal(vars(check_outline(on, outline, RADIUS)), vars(check_outline(off, outline, RADIUS)))
    assert untouched == 82 - 13


def test_a_pose_held_for_much_of_the_push_is_refused(tmp_path: Path) -> None:
    data = streams()
    obj = data["object_pose"]
    obj[101:250, 1:] = obj[100, 1:]  # held for 149 of 400 poses while the probe pushes on
    with pytest.raises(InputError, match=r"object_pose holds one pose for 149 of its 400 samples while it moves"):
        read_push(write_json(tmp_path / "held.json", data))
