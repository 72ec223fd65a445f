"""The MIT push dataset reader: synthetic files from a known motion for every repair and refusal,
and every push of the shared copies (skipped when they are absent)."""

from __future__ import annotations

import json
import math
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from mcube_files import FORCE, NAME, OFFSET, RADIUS, UNIX, direction, streams, write_h5, write_json

from pushcli.config import load_object, parse_override
from pushcli.data import check_outline, check_shape, find_pushes, parse_name, read_push
from pushcli.data.checks import PUSH_SPEED, running_median
from pushcli.data.glitches import KINDS
from pushcli.errors import InputError

CONFIGS = Path(__file__).resolve().parents[2] / "configs" / "objects"
RECT1 = load_object(CONFIGS / "mcube-rect1.yaml").shape
HEX = load_object(CONFIGS / "mcube-hex.yaml").shape
SHARED = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "mit-push"


@pytest.fixture
def json_push(tmp_path: Path) -> Path:
    return write_json(tmp_path / f"{NAME}.json", streams())


def pushing_force(push_wrench: np.ndarray) -> np.ndarray:
    """The force samples in the middle of the push (well inside its start and end)."""
    t = push_wrench[:, 0] - UNIX
    return push_wrench[(t > 0.4) & (t < 1.2), 1:]


# --- names ------------------------------------------------------------------------------------


def test_the_file_name_gives_the_conditions() -> None:
    name = "motion_surface=plywood_shape=rect1_a=0_v=100_i=3.000_s=0.700_t=-0.349"
    assert parse_name(name) == {
        "surface": "plywood",
        "shape": "rect1",
        "a": 0.0,
        "v": 100.0,
        "i": 3.0,
        "s": 0.7,
        "t": -0.349,
    }
    assert parse_name("motion_surface=abs_shape=hex_v=50") == {"surface": "abs", "shape": "hex", "v": 50.0}
    assert parse_name("push-0001") == {}


# --- a clean push -----------------------------------------------------------------------------


def test_a_clean_push_reads_back_as_written(json_push: Path) -> None:
    push = read_push(json_push)
    truth = streams()
    assert push.source == json_push
    assert push.meta == parse_name(NAME) and push.meta["v"] == 50.0
    order = [f"{s}_{r}" for s in ("tip_pose", "ft_wrench", "object_pose") for r in ("out_of_order", "duplicates")]
    implausible = [f"{s}_{kind}" for s, kinds in KINDS.items() for kind in kinds]
    assert push.repairs == dict.fromkeys(order + implausible, 0)
    np.testing.assert_array_equal(push.tip, truth["tip_pose"][:, :3])
    np.testing.assert_array_equal(push.obj, truth["object_pose"])
    assert push.force == "applied"
    # Tared by the rest's offset: nothing at rest, FORCE N along the motion while pushing.
    assert push.force_check["tare_fx"] == pytest.approx(OFFSET[0], abs=0.01)
    assert push.force_check["tare_fy"] == pytest.approx(OFFSET[1], abs=0.01)
    assert np.abs(push.wrench[push.wrench[:, 0] - UNIX < 0.25, 1:]).max() < 0.05
    np.testing.assert_allclose(pushing_force(push.wrench).mean(axis=0), FORCE * direction(), atol=0.01)
    assert push.force_check["agree_share"] == 1.0 and push.force_check["median_cosine"] > 0.99


def test_hdf5_reads_as_json_does(tmp_path: Path, json_push: Path) -> None:
    pytest.importorskip("h5py")
    from_json = read_push(json_push)
    from_h5 = read_push(write_h5(tmp_path / f"{NAME}.h5", streams()))
    assert from_h5.meta == from_json.meta and from_h5.force == from_json.force
    for name in ("tip", "wrench", "obj"):
        np.testing.assert_array_equal(getattr(from_h5, name), getattr(from_json, name))


# --- force conventions ------------------------------------------------------------------------


def test_a_reaction_on_the_probe_is_negated(tmp_path: Path, json_push: Path) -> None:
    push = read_push(write_json(tmp_path / "reaction.json", streams("reaction")))
    assert push.force == "reaction" and push.force_check["agree_share"] == 0.0
    np.testing.assert_allclose(pushing_force(push.wrench).mean(axis=0), FORCE * direction(), atol=0.01)
    np.testing.assert_allclose(push.wrench, read_push(json_push).wrench, atol=0.1)  # the noise, negated too


def test_a_force_that_does_not_follow_the_push_is_flagged_and_kept(tmp_path: Path) -> None:
    push = read_push(write_json(tmp_path / "alternating.json", streams("alternating")))
    assert push.force == "contradicts" and push.force_check["agree_share"] == pytest.approx(0.5, abs=0.02)
    recorded = streams("alternating")["ft_wrench"][:, 1:3] - [push.force_check["tare_fx"], push.force_check["tare_fy"]]
    np.testing.assert_array_equal(push.wrench[:, 1:], recorded)  # tared, signed as recorded


def test_a_flat_force_is_flagged(tmp_path: Path) -> None:
    push = read_push(write_json(tmp_path / "flat.json", streams("flat")))
    assert push.force == "contradicts"
    assert push.force_check["force_samples"] == 0 and push.force_check["pushing_samples"] > 200


def test_a_contact_force_at_rest_is_not_taken_for_the_offset(tmp_path: Path) -> None:
    """The probe presses the plate before it moves (a preload): the rest after the push is the offset."""
    data = streams("reaction")
    t = data["ft_wrench"][:, 0] - UNIX
    data["ft_wrench"][t < 0.3, 1:3] -= 1.5 * FORCE * direction()  # the reaction of a 3 N preload
    push = read_push(write_json(tmp_path / "preload.json", data))
    assert push.force == "reaction" and push.force_check["tare_at_end"] == 1.0
    np.testing.assert_allclose(pushing_force(push.wrench).mean(axis=0), FORCE * direction(), atol=0.01)


# --- repairs ------------------------------------------------------------------------------------


def test_samples_out_of_time_order_are_dropped_and_counted(tmp_path: Path) -> None:
    """Late timestamps on poses that are in order (the dataset's motion capture): dropped, not sorted in."""
    data = streams()
    late = [100, 101, 250]
    data["object_pose"][late, 0] += 0.010  # stamped 10 ms late: the next poses then step back
    push = read_push(write_json(tmp_path / "jitter.json", data))
    assert push.repairs["object_pose_out_of_order"] == 3
    assert push.repairs["object_pose_duplicates"] == 0 and push.repairs["tip_pose_out_of_order"] == 0
    assert np.all(np.diff(push.obj[:, 0]) > 0) and len(push.obj) == len(data["object_pose"]) - 3
    np.testing.assert_array_equal(push.obj, np.delete(streams()["object_pose"], late, axis=0))


def test_repeated_timestamps_are_dropped_keeping_the_first(tmp_path: Path) -> None:
    data = streams()
    again = data["tip_pose"][[10, 20]] + [0.0, 0.001, 0.001, 0.0]  # same times, other values
    data["tip_pose"] = np.insert(data["tip_pose"], [11, 21], again, axis=0)
    push = read_push(write_json(tmp_path / "repeats.json", data))
    assert push.repairs["tip_pose_duplicates"] == 2 and push.repairs["tip_pose_out_of_order"] == 0
    np.testing.assert_array_equal(push.tip, streams()["tip_pose"][:, :3])


def test_a_stream_mostly_out_of_order_is_refused(tmp_path: Path) -> None:
    data = streams()
    data["object_pose"] = data["object_pose"][::-1]
    with pytest.raises(InputError, match=r"object_pose has \d+ of 400 samples out of time order"):
        read_push(write_json(tmp_path / "reversed.json", data))


# --- refusals -----------------------------------------------------------------------------------

GOOD = [[0, 0, 0, 0], [1, 0, 0, 0]]


def mapping(**changed: object) -> str:
    data: dict[str, object] = {"tip_pose": GOOD, "ft_wrench": GOOD, "object_pose": GOOD, **changed}
    return json.dumps(data, allow_nan=True)


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (b"\x00\x01binary junk", "not a JSON or HDF5 file"),
        ("not json at all", "not a JSON or HDF5 file"),
        (json.dumps([1, 2, 3]), "not an MIT push dataset file: needs tip_pose, ft_wrench, object_pose (found a list)"),
        (
            json.dumps({"poses": []}),
            "not an MIT push dataset file: needs tip_pose, ft_wrench, object_pose (found poses)",
        ),
        (mapping(ft_wrench={"t": 1}), "ft_wrench must be a list of [t, a, b, c] rows, got a dict"),
        (mapping(tip_pose=[[0, 0, 0, 0]]), "tip_pose must have at least two [t, a, b, c] rows, got 1"),
        (mapping(tip_pose=[[0, 0, 0], [1, 0, 0]]), "tip_pose[0] must be four numbers [t, a, b, c], got [0, 0, 0]"),
        (mapping(object_pose=[[0, 0, 0, 0], [1, "0.1", 0, 0]]), "object_pose[1] must be four numbers"),
        (mapping(object_pose=[[0, 0, 0, 0], [1, True, 0, 0]]), "object_pose[1] must be four numbers"),
        (mapping(tip_pose=[[0, 0, 0, 0], [1, float("nan"), 0, 0]]), "tip_pose[1] is not a finite number"),
        (mapping(ft_wrench=[[0, 0, 0, 0], [1, float("inf"), 0, 0]]), "ft_wrench[1] is not a finite number"),
        (mapping(tip_pose=[[0, 0, 0, 0], [0, 1, 0, 0]]), "tip_pose has fewer than two samples at distinct times"),
    ],
)
def test_malformed_and_foreign_files_are_refused_naming_file_and_fault(
    tmp_path: Path, content: str | bytes, words: str
) -> None:
    path = tmp_path / "bad.json"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(InputError) as caught:
        read_push(path)
    assert str(caught.value).startswith(f"{path}: ") and words in str(caught.value)


MISSING, GROUP = "missing", "group"


@pytest.mark.parametrize(
    ("key", "value", "words"),
    [
        (
            "object_pose",
            MISSING,
            "not an MIT push dataset file: needs tip_pose, ft_wrench, object_pose (found ft_wrench",
        ),
        ("tip_pose", np.zeros((5, 3)), "tip_pose must be rows of four numbers [t, a, b, c], got float64 (5, 3)"),
        ("object_pose", np.array([[b"x", b"y", b"z", b"w"]] * 3), "object_pose must be rows of four numbers"),
        ("object_pose", GROUP, "object_pose must be a dataset of [t, a, b, c] rows, found a group"),
    ],
)
def test_malformed_hdf5_files_are_refused(tmp_path: Path, key: str, value: object, words: str) -> None:
    h5py = pytest.importorskip("h5py")
    path = tmp_path / "bad.h5"
    with h5py.File(path, "w") as h5:
        for name, rows in streams().items():
            if name != key:
                h5.create_dataset(name, data=rows)
        if value is GROUP:
            h5.create_group(key)
        elif value is not MISSING:
            h5.create_dataset(key, data=value)
    with pytest.raises(InputError) as caught:
        read_push(path)
    assert str(caught.value).startswith(f"{path}: ") and words in str(caught.value)


def test_without_h5py_an_hdf5_file_says_what_to_install(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, json_push: Path
) -> None:
    pytest.importorskip("h5py")
    path = write_h5(tmp_path / "push.h5", streams())
    monkeypatch.setitem(sys.modules, "h5py", None)  # import h5py now raises ImportError
    with pytest.raises(InputError, match=r"push\.h5: reading HDF5 files needs h5py: pip install 'pushcli\[data\]'"):
        read_push(path)
    assert read_push(json_push).force == "applied"  # JSON needs nothing


# --- finding files: folders, archives -----------------------------------------------------------


def test_folders_are_searched_recursively_and_archives_give_their_members(tmp_path: Path) -> None:
    pytest.importorskip("h5py")
    (tmp_path / "b" / "deep").mkdir(parents=True)
    write_json(tmp_path / "b" / "deep" / "two.json", streams())
    write_json(tmp_path / "one.json", streams())
    (tmp_path / "notes.txt").write_text("not a push")
    archive = tmp_path / "b" / "pushes.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        zf.write(write_h5(tmp_path / "z.h5", streams()), "rect1/z.h5")
        zf.write(tmp_path / "one.json", "rect1/a.json")
        zf.writestr("rect1/README", "text")
    (tmp_path / "z.h5").unlink()
    found = find_pushes([tmp_path])
    assert found == [
        tmp_path / "b" / "deep" / "two.json",
        (archive, "rect1/a.json"),
        (archive, "rect1/z.h5"),
        tmp_path / "one.json",
    ]
    assert find_pushes([archive, tmp_path / "one.json", archive]) == [*found[1:3], tmp_path / "one.json"]
    member = read_push((archive, "rect1/z.h5"))
    assert member.source == Path(f"{archive}:rect1/z.h5") and member.meta == {}
    np.testing.assert_array_equal(member.obj, read_push(tmp_path / "one.json").obj)


def test_missing_paths_and_empty_folders_are_refused(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="nowhere: no such file or folder"):
        find_pushes([tmp_path / "nowhere"])
    with pytest.raises(InputError, match="no push files in it"):
        find_pushes([tmp_path])
    (tmp_path / "bad.zip").write_text("not a zip")
    with pytest.raises(InputError, match=r"bad\.zip: not a readable zip archive"):
        find_pushes([tmp_path / "bad.zip"])
    with pytest.raises(InputError, match=r"gone\.json: no such file"):
        read_push(tmp_path / "gone.json")


# --- the outline check --------------------------------------------------------------------------


def test_the_right_outline_fits_with_the_probe_touching_it(json_push: Path) -> None:
    fit = check_outline(read_push(json_push), RECT1, RADIUS)
    assert fit.median_distance == pytest.approx(RADIUS, abs=1e-8)  # the probe touches the face
    assert abs(fit.deepest_depth) < 1e-8
    # Every pose but the last (after the probe's last sample); pushing: 1 s at 250 Hz, and the 20 ms
    # either side that the speeds are measured over.
    assert fit.poses == 399 and 250 <= fit.pushing_poses <= 260


def test_an_outline_the_probe_enters_is_refused_with_the_depth(json_push: Path) -> None:
    # The hexagon's corner (60.5 mm out along -x) reaches past the probe centre (49.75 mm): the
    # nearest faces are 52.395 - 49.75 cos 30deg = 9.31 mm away, so the depth is 4.75 + 9.31 mm.
    with pytest.raises(InputError, match=r"json: the probe centre goes 14\.1 mm inside .* at t = 0\.\d{3} s"):
        check_outline(read_push(json_push), HEX, RADIUS)
    # A probe radius 4 mm too large is refused too; 2 mm passes within the 3 mm allowed.
    with pytest.raises(InputError, match=r"goes 4\.0 mm inside"):
        check_outline(read_push(json_push), RECT1, RADIUS + 0.004)
    assert check_outline(read_push(json_push), RECT1, RADIUS + 0.002).deepest_depth == pytest.approx(0.002)


def test_an_outline_the_probe_never_touches_is_refused_with_the_gap(json_push: Path) -> None:
    # A 70 mm square where the push moves the 90 mm rect1: the probe centre, one radius off the
    # pushed face at 45 mm, stays 10 mm outside the smaller outline grown by the radius.
    small = load_object(CONFIGS / "mcube-rect1.yaml", [parse_override("shape.size=[0.07, 0.07]")]).shape
    with pytest.raises(InputError, match=r"never comes within 10\.0 mm of the object's outline"):
        check_outline(read_push(json_push), small, RADIUS)
    # 2 mm smaller passes within the 3 mm allowed, and says how close it came.
    near = load_object(CONFIGS / "mcube-rect1.yaml", [parse_override("shape.size=[0.086, 0.086]")]).shape
    assert check_outline(read_push(json_push), near, RADIUS).closest_gap == pytest.approx(0.002, abs=1e-6)
    assert check_outline(read_push(json_push), RECT1, RADIUS).closest_gap == pytest.approx(0.0, abs=1e-6)


def test_a_pose_or_two_off_does_not_refuse_but_a_run_of_them_does(tmp_path: Path) -> None:
    data = streams()
    u = direction()
    glitch = data["object_pose"].copy()
    glitch[[200, 201], 1:3] -= 0.004 * u  # two poses 4 mm back into the probe (late timestamps)
    # The outline check on its own: the glitch checks would drop these poses, or refuse the run
    # (tests/data/test_glitches.py).
    g = write_json(tmp_path / "g.json", {**data, "object_pose": glitch})
    assert check_outline(read_push(g, glitch_checks=False), RECT1, RADIUS)
    glitch[200:205, 1:3] -= 0.004 * u
    r = write_json(tmp_path / "r.json", {**data, "object_pose": glitch})
    with pytest.raises(InputError, match=r"goes [4-9]\.\d mm inside"):
        check_outline(read_push(r, glitch_checks=False), RECT1, RADIUS)


def test_running_median_removes_spikes_and_keeps_steps() -> None:
    values = np.array([0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    np.testing.assert_array_equal(running_median(values), [0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1])


def test_streams_that_do_not_overlap_cannot_be_checked(tmp_path: Path) -> None:
    data = streams()
    data["object_pose"][:, 0] += 10.0
    with pytest.raises(InputError, match="no object pose falls in the probe's time span"):
        check_outline(read_push(write_json(tmp_path / "apart.json", data)), RECT1, RADIUS)


# --- the shared copies of the dataset -------------------------------------------------------------

needs_shared = pytest.mark.skipif(not SHARED.is_dir(), reason=f"no shared copy of the dataset at {SHARED}")
CONFIG_OF = {"rect1": "mcube-rect1", "ellip1": "mcube-ellip1", "ellip3": "mcube-ellip3", "hex": "mcube-hex"}


@needs_shared
def test_every_shared_push_reads_and_fits_its_outline() -> None:
    """The 32 plywood JSON and 50 ABS HDF5 pushes (../data/mit-push/README.md); numbers in README.md."""
    pytest.importorskip("h5py")
    sources = find_pushes([SHARED])
    assert len(sources) == 82
    shapes = {key: load_object(CONFIGS / f"{name}.yaml").shape for key, name in CONFIG_OF.items()}
    found: dict[tuple[str | float, str], int] = {}
    for source in sources:
        push = read_push(source)
        fit = check_outline(push, shapes[str(push.meta["shape"])], RADIUS)
        assert fit.deepest_depth < 0.003
        if not math.isnan(fit.median_distance):
            assert 0.003 < fit.median_distance < 0.015, push.source
        key = (push.meta["surface"], push.force)
        found[key] = found.get(key, 0) + 1
        # Pushing means the object moves; its force never points along the motion in these copies.
        assert push.force != "applied", push.source
    assert found[("abs", "reaction")] >= 30 and found[("plywood", "reaction")] >= 25
    assert PUSH_SPEED == 0.005  # the README's figures were measured with this threshold


# --- a file's shape against the object config's -----------------------------------------------------


@pytest.mark.parametrize(
    ("name", "object_name"),
    [
        (NAME, "mcube-rect1"),  # the dataset's name, the shipped config (configs/objects/mcube-rect1.yaml)
        (NAME, "mcube-rect1-plywood"),  # a variant of it
        (NAME, "rect1"),
        ("pushed-by-hand", "mcube-rect3"),  # no shape= in the name: nothing to compare
    ],
)
def test_a_file_of_the_object_configs_shape_passes(name: str, object_name: str) -> None:
    check_shape(Path(f"{name}.json"), object_name, "object.yaml")


@pytest.mark.parametrize("object_name", ["mcube-rect3", "mcube-rect", "mcube-rect10", "icetea"])
def test_a_file_of_another_shape_is_refused_naming_both(object_name: str) -> None:
    with pytest.raises(InputError) as refused:
        check_shape(Path(f"{NAME}.json"), object_name, "object.yaml")
    own = object_name.removeprefix("mcube-")
    assert str(refused.value).startswith(f"{NAME}.json: a push of shape rect1 (its name says shape=rect1), ")
    assert f"the object config object.yaml is {object_name!r}, of shape {own}: give the rect1 object" in str(
        refused.value
    )


def test_a_member_of_an_archive_is_named_by_its_own_file_name() -> None:
    with pytest.raises(InputError, match="shape rect1"):
        check_shape((Path("abs.zip"), f"abs/{NAME}.h5"), "mcube-hex", "hex.yaml")
