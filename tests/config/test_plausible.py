"""Valid but implausible values: a warning at the file, line and key with the SI unit expected (and the
unit the number looks written in), exit 0; none for the shipped configs; every range of the table
can fire."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import estimates_text, load, load_object, parse_override
from pushcli.config.document import display_path
from pushcli.config.plausible import RANGES
from pushcli.errors import ConfigWarning
from pushcli.model.params import Estimate

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
SHIPPED = sorted(CONFIGS.rglob("*.yaml"))
runner = CliRunner()

# The issue's example: an object written in cm and g.
CM_OBJECT = """\
name: box-cm
shape: {type: rectangle, size: [12, 8]}
height: 0.1
mass: 300
friction:
  table: {static: 0.4, kinetic: 0.35}
  finger: {static: 0.7, kinetic: 0.6}
"""


def cm_lines(path: Path) -> list[str]:
    """The two warnings of CM_OBJECT: size at line 2 (its key, column 26), mass at line 4 (its value)."""
    return [
        f"{path}:2:26: warning: shape.size: 12 m and 8 m are not plausible for a tabletop object's side "
        "(expected metres, about 0.01 to 1 m; cm?)",
        f"{path}:4:7: warning: mass: 300 kg is not plausible for a tabletop object's mass "
        "(expected kilograms, about 0.01 to 5 kg; g?)",
    ]


def test_an_object_in_cm_and_g_validates_with_a_warning_per_key(tmp_path: Path) -> None:
    path = tmp_path / "box.yaml"
    path.write_text(CM_OBJECT)
    result = runner.invoke(app, ["validate", str(path), "--json"])
    assert result.exit_code == 0, result.output
    assert [line for line in result.stderr.splitlines() if ": warning: " in line] == cm_lines(path)
    assert "1 of 1 config files valid, 2 warnings" in result.stderr
    (line,) = result.stdout.splitlines()  # one file: one JSON line
    assert json.loads(line)["warnings"] == cm_lines(path) and json.loads(line)["ok"] is True


def test_the_model_still_answers_but_says_what_looks_wrong(tmp_path: Path) -> None:
    path = tmp_path / "box.yaml"
    path.write_text(CM_OBJECT)
    result = runner.invoke(app, ["model", str(path), "--contact", "-6", "0", "--push", "0.02", "0", "--json"])
    assert result.exit_code == 0, result.output
    assert [line for line in result.stderr.splitlines() if ": warning: " in line] == cm_lines(path)
    # f_max = mu m g = 0.4 x 300 x 9.80665 N (eq. 2b): the model's answer is unchanged.
    assert json.loads(result.stdout)["f_max_n"]["static"] == pytest.approx(0.4 * 300 * 9.80665)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(CONFIGS)))
def test_no_shipped_config_gets_a_warning(path: Path) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConfigWarning)
        load(path)  # a sweep loads its base trial with each varied value


# Per range of the table: (config, --set (several: ;-separated), key warned of, the value as shown,
# the unit suggested).
CASES = {
    "object.size": ("objects/icetea.yaml", "shape.size=[12, 8]", "shape.size", "12 m and 8 m", "cm"),
    "object.height": ("objects/icetea.yaml", "height=23", "height", "23 m", "cm"),
    "object.mass": ("objects/icetea.yaml", "mass=400", "mass", "400 kg", "g"),
    # On a footprint 2 m wide (warned of too), so that the offset is inside it (else an error).
    "object.com_offset": ("objects/icetea.yaml", "shape.size=[2, 2];com_offset=[0.8, 0]", "com_offset", "0.8 m", "cm"),
    "friction.table": ("objects/icetea.yaml", "friction.table.static=3", "friction.table.static", "3", None),
    "friction.finger": ("objects/icetea.yaml", "friction.finger.kinetic=0.01", "friction.finger.kinetic", "0.01", None),
    "arm.links": ("robots/rosie.yaml", "arm.links=[45, 40, 15]", "arm.links", "45 m, 40 m and 15 m", "cm"),
    "arm.joint_limits": (
        "robots/rosie.yaml",
        "arm.joint_limits=[[-166, 166], [-2.6, 2.6], [-2.6, 2.6]]",
        "arm.joint_limits",
        "-166 rad and 166 rad",
        "deg",
    ),
    "arm.joint_speed_limits": (
        "robots/rosie.yaml",
        "arm.joint_speed_limits=[86, 86, 115]",
        "arm.joint_speed_limits",
        "86 rad/s, 86 rad/s and 115 rad/s",
        "deg",
    ),
    "finger.radius": ("robots/rosie.yaml", "finger.radius=8", "finger.radius", "8 m", "mm"),
    "finger.stiffness": ("robots/rosie.yaml", "finger.stiffness=400000", "finger.stiffness", "400000 N/m", None),
    "finger.damping": ("robots/rosie.yaml", "finger.damping=15000", "finger.damping", "15000 N s/m", None),
    "fingertip.rate": ("robots/rosie.yaml", "sensors.fingertip.rate=5", "sensors.fingertip.rate", "5 Hz", None),
    "fingertip.force_noise": (
        "robots/rosie.yaml",
        "sensors.fingertip.force_noise=20",
        "sensors.fingertip.force_noise",
        "20 N",
        "mN",
    ),
    "fingertip.position_noise": (
        "robots/rosie.yaml",
        "sensors.fingertip.position_noise=0.2",
        "sensors.fingertip.position_noise",
        "0.2 m",
        "mm",
    ),
    "camera.rate": ("robots/rosie.yaml", "sensors.camera.rate=0.05", "sensors.camera.rate", "0.05 Hz", None),
    "camera.position_noise": (
        "robots/rosie.yaml",
        "sensors.camera.position_noise=2",
        "sensors.camera.position_noise",
        "2 m",
        "mm",
    ),
    "camera.angle_noise": (
        "robots/rosie.yaml",
        "sensors.camera.angle_noise=1",
        "sensors.camera.angle_noise",
        "1 rad",
        "deg",
    ),
    "camera.latency": ("robots/rosie.yaml", "sensors.camera.latency=30", "sensors.camera.latency", "30 s", "ms"),
    "camera.bias_position": ("robots/rosie.yaml", "sensors.camera.bias=[2, 0, 0]", "sensors.camera.bias", "2 m", "mm"),
    "camera.bias_angle": ("robots/rosie.yaml", "sensors.camera.bias=[0, 0, 3]", "sensors.camera.bias", "3 rad", "deg"),
    "trial.time_limit": ("trials/predict-icetea.yaml", "time_limit=30000", "time_limit", "30000 s", "ms"),
    "trial.speed": ("trials/predict-icetea.yaml", "finger_path.1.speed=20", "finger_path.1.speed", "20 m/s", "mm/s"),
    "controller.s1": ("trials/push-icetea.yaml", "controller.s1=5", "controller.s1", "5", None),
    "controller.s2": ("trials/push-icetea.yaml", "controller.s2=5000", "controller.s2", "5000", None),
    "controller.b": ("trials/push-icetea.yaml", "controller.b=0.5", "controller.b", "0.5", None),
}


def test_every_range_of_the_table_has_a_case() -> None:
    assert set(CASES) == set(RANGES)
    assert all(entry.low < entry.high for entry in RANGES.values())


def caught(path: Path, sets: list[str]) -> list[ConfigWarning]:
    with warnings.catch_warnings(record=True) as found:
        warnings.simplefilter("always")
        load(path, [parse_override(text) for text in sets])
    return [w.message for w in found if isinstance(w.message, ConfigWarning)]


@pytest.mark.parametrize("name", CASES)
def test_each_range_warns_at_its_key_with_the_unit(name: str) -> None:
    config, setting, key, shown, hint = CASES[name]
    entry = RANGES[name]
    sets = setting.split(";")
    (warning,) = [w for w in caught(CONFIGS / config, sets) if w.issue.key == key]
    unit = f" {entry.unit}" if entry.unit else ""
    expected = f"(expected {entry.expect}, about {entry.low:g} to {entry.high:g}{unit}" + (
        f"; {hint}?)" if hint else ")"
    )
    assert warning.issue.message.startswith(f"{shown} ") and warning.issue.message.endswith(expected), warning
    assert warning.issue.where == f"--set {sets[-1]}"  # the value's origin: here the override


def test_a_polygon_is_judged_by_its_extent(tmp_path: Path) -> None:
    path = tmp_path / "square.yaml"
    text = CM_OBJECT.replace(
        "{type: rectangle, size: [12, 8]}", "{type: polygon, vertices: [[-5, -5], [5, -5], [5, 5], [-5, 5]]}"
    )
    path.write_text(text.replace("mass: 300", "mass: 0.3"))
    (warning,) = caught(path, [])
    assert str(warning) == (
        f"{path}:2:24: warning: shape.vertices: 10 m and 10 m are not plausible for a tabletop object's width "
        "along x or y (expected metres, about 0.01 to 1 m; cm?)"
    )


def test_beliefs_and_estimates_are_in_the_same_units(tmp_path: Path) -> None:
    (warning,) = caught(CONFIGS / "trials" / "push-icetea.yaml", ["belief={mass: 400}"])
    assert warning.issue.key == "belief.mass" and warning.issue.message.endswith("; g?)")
    obj = load_object(CONFIGS / "objects" / "icetea.yaml")
    path = tmp_path / "fit.yaml"
    path.write_text(estimates_text(obj, {"finger_radius": Estimate(4.75, 0.1, 20)}, {"command": "fit"}, by="fit"))
    (warning,) = caught(path, [])
    assert warning.issue.key == "estimates.finger_radius.value" and "4.75 m" in warning.issue.message
    assert warning.issue.message.endswith("; mm?)")


def test_a_warning_of_a_value_a_check_refuses_is_left_out(tmp_path: Path) -> None:
    """A negative probe radius in an estimates file is an error; it is not also warned of."""
    obj = load_object(CONFIGS / "objects" / "icetea.yaml")
    path = tmp_path / "fit.yaml"
    path.write_text(estimates_text(obj, {"finger_radius": Estimate(-0.001, 0.1, 20)}, {"command": "fit"}, by="fit"))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2 and "estimates.finger_radius.value: must be > 0 m" in result.output
    assert ": warning: " not in result.output


def test_a_sweep_warns_once_of_its_base_trial(tmp_path: Path) -> None:
    """The base trial is loaded with each varied value; its warning is given once."""
    trial = tmp_path / "trial.yaml"
    text = (CONFIGS / "trials" / "predict-icetea.yaml").read_text()
    text = text.replace("../objects/", f"{CONFIGS}/objects/").replace("../robots/", f"{CONFIGS}/robots/")
    trial.write_text(text.replace("time_limit: 30.0", "time_limit: 30000"))
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("base: trial.yaml\ntrials: 1\nvary:\n  robot.sensors.camera.rate: {grid: [5, 15, 30]}\n")
    result = runner.invoke(app, ["validate", str(sweep)])
    assert result.exit_code == 0, result.output
    lines = [line for line in result.stderr.splitlines() if ": warning: " in line]
    row = 1 + [line.split(":")[0] for line in text.splitlines()].index("time_limit")
    assert len(lines) == 1 and lines[0].startswith(f"{trial}:{row}:13: warning: time_limit: 30000 s "), lines


def test_a_warning_of_an_override_says_which_file_it_was_applied_to() -> None:
    path = CONFIGS / "objects" / "icetea.yaml"
    result = runner.invoke(app, ["validate", str(path), "--set", "mass=400"])
    assert result.exit_code == 0
    warned = [line for line in result.stderr.splitlines() if ": warning: " in line]
    assert warned == [
        "--set mass=400: warning: mass: 400 kg is not plausible for a tabletop object's mass "
        f"(expected kilograms, about 0.01 to 5 kg; g?) (in {display_path(path)})"
    ]
    assert "1 of 1 config files valid, 1 warning" in result.stderr
