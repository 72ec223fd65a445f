"""Includes, relative paths, inline mappings, --set overrides and trial/sweep checks."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from pushcli.config import load, load_sweep, load_trial, make_override, parse_override
from pushcli.config.types import RelativeSpec, TrialSpec
from pushcli.errors import ConfigError

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TRIAL = CONFIGS / "trials" / "push-icetea.yaml"


def issues(exc: pytest.ExceptionInfo[ConfigError]) -> list[str]:
    return [str(issue) for issue in exc.value.issues]


def trial_text(**replace: str) -> str:
    text = TRIAL.read_text(encoding="utf-8")
    text = text.replace("../objects/icetea.yaml", str(CONFIGS / "objects" / "icetea.yaml"))
    text = text.replace("../robots/rosie.yaml", str(CONFIGS / "robots" / "rosie.yaml"))
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new)
    return text


def test_includes_resolve_relative_to_the_trial_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # not the repository: paths must not depend on the working directory
    trial = load_trial(TRIAL)
    assert trial.object.name == "icetea"
    assert trial.robot.name == "rosie-arm"
    assert trial.source == TRIAL
    assert "name: icetea" in trial.resolved_yaml  # includes are inlined in the resolved config


def test_inline_mappings_work_in_place_of_paths(tmp_path: Path) -> None:
    obj = (CONFIGS / "objects" / "coffee.yaml").read_text(encoding="utf-8")
    inline = "\n".join("  " + line for line in obj.splitlines())
    path = tmp_path / "t.yaml"
    path.write_text(
        trial_text(**{f"object: {CONFIGS / 'objects' / 'icetea.yaml'}": "object:\n" + inline}), encoding="utf-8"
    )
    assert load_trial(path).object.name == "coffee"


def test_error_inside_an_included_file_names_that_file(tmp_path: Path) -> None:
    bad = tmp_path / "objects" / "bad.yaml"
    bad.parent.mkdir()
    bad.write_text((CONFIGS / "objects" / "icetea.yaml").read_text(encoding="utf-8").replace("mass: 0.400", "mass: -2"))
    trial = tmp_path / "trials" / "t.yaml"
    trial.parent.mkdir()
    trial.write_text(trial_text(**{str(CONFIGS / "objects" / "icetea.yaml"): "../objects/bad.yaml"}), encoding="utf-8")
    with pytest.raises(ConfigError) as exc:
        load_trial(trial)
    (line,) = issues(exc)
    assert line.startswith(f"{bad}:7:7: ")
    assert ": mass: " in line  # the key as written in the object file


def test_missing_and_wrong_kind_includes(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(trial_text(**{str(CONFIGS / "objects" / "icetea.yaml"): "nowhere.yaml"}), encoding="utf-8")
    with pytest.raises(ConfigError) as exc:
        load_trial(path)
    assert f"{path}:5:9: object: no object config at" in issues(exc)[0]
    path.write_text(trial_text(**{str(CONFIGS / "objects" / "icetea.yaml"): str(CONFIGS / "robots" / "rosie.yaml")}))
    with pytest.raises(ConfigError) as exc:
        load_trial(path)
    assert "is a robot config, expected an object config" in issues(exc)[0]


def test_wrong_kind_at_the_top(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="this is an object config, expected a trial config"):
        load_trial(CONFIGS / "objects" / "icetea.yaml")


def test_set_overrides_apply_before_validation() -> None:
    sets = [
        "object.mass=0.5",
        "goal=[0.65, -0.1, 0.2]",
        "robot.sensors.camera.rate=5",
        "robot.arm.home.2=0.9",
        "controller={s1: 900}",
        "perturbations=[{time: 4.0, impulse: [0.0, 0.05], point: [0.02, 0.0]}]",
    ]
    trial = load_trial(TRIAL, [parse_override(s) for s in sets])
    assert trial.object.mass == 0.5
    assert trial.goal == (0.65, -0.1, 0.2)
    assert trial.robot.sensors.camera.rate == 5.0
    assert trial.robot.arm.home[2] == 0.9
    assert (trial.controller.s1, trial.controller.s2) == (900.0, 45.0)  # unset keys keep defaults
    assert trial.perturbations[0].impulse == (0.0, 0.05)


def test_set_replaces_an_include_relative_to_the_working_directory(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(CONFIGS)
    trial = load_trial(TRIAL, [parse_override("object=objects/cereal.yaml"), parse_override("object.mass=0.3")])
    assert (trial.object.name, trial.object.mass) == ("cereal", 0.3)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("object.mass=-1", "--set object.mass=-1: object.mass: Input should be greater than 0 (got -1)"),
        (
            "object.friction.finger.kinetic=0.9",
            "--set object.friction.finger.kinetic=0.9: object.friction.finger.kinetic: kinetic 0.9 > static 0.693",
        ),
        ("controler.s1=3", "--set controler.s1=3: controler: unknown key (did you mean 'controller'?)"),
        ("robot.arm.home.7=0", "robot.arm.home.7: needs a list index from 0 to 2, got 7"),
        ("object.mass.x=1", "object.mass.x: cannot set a key inside object.mass, which is 0.4"),
        ("goal", "expected KEY.PATH=VALUE"),
        ("goal=[1, 2", "YAML syntax error"),
    ],
)
def test_bad_overrides_are_reported(text: str, words: str) -> None:
    with pytest.raises(ConfigError) as exc:
        load_trial(TRIAL, [parse_override(text)])
    assert any(words in line for line in issues(exc)), issues(exc)


@pytest.mark.parametrize(
    ("sets", "key", "words"),
    [
        (["goal=null"], "goal", "a push trial needs a goal"),
        (["goal=[3.0, 0.0, 0.0]"], "goal", "does not lie on the table"),
        (["start=[0.02, 0.0, 0.0]"], "start", "does not lie on the table"),
        (["start=[0.46, -0.29, 0.0]"], "start", "would stand on the fingertip"),
        (["task=predict"], "finger_path", "a predict trial needs a finger_path"),
        (["finger_path=[{to: [2.0, 0.0], speed: 0.02}]"], "finger_path.0.to", "off the table"),
        (
            ["perturbations=[{time: 1.0, impulse: [0, 1], point: [0.5, 0]}]"],
            "perturbations.0.point",
            "outside the object",
        ),
        (["table={min: [1, 0], max: [0, 1]}"], "table", "needs min < max"),
        (["robot.arm.home.1=3.0"], "robot.arm.home.1", "outside joint 1's limits [-2.6, 2.6]"),
        (["robot.arm.links=[0.4, 0.4]"], "arm.joint_limits", "one value per link: 2 links, got 3"),  # in rosie.yaml
        (["belief={table_kinetic: 0.5}"], "belief.table_kinetic", "believed kinetic 0.5 > static 0.298"),
        (["belief=7"], "belief", "expected 'nominal', a path to an estimates YAML"),
        (["belief=missing-estimates.yaml"], "belief", "no estimates file"),
        (["task=dance"], "task", "Input should be 'explore', 'predict' or 'push'"),
    ],
)
def test_trial_checks(sets: list[str], key: str, words: str) -> None:
    with pytest.raises(ConfigError) as exc:
        load_trial(TRIAL, [parse_override(s) for s in sets])
    assert any(f": {key}: " in line and words in line for line in issues(exc)), issues(exc)


def test_inline_belief_replaces_only_what_it_names() -> None:
    trial = load_trial(TRIAL, [parse_override("belief={mass: 0.5, m_max_scale: 1.2}")])
    assert trial.belief.kind == "inline"
    assert (trial.belief.mass, trial.belief.table_static, trial.belief.m_max_scale) == (0.5, None, 1.2)


def test_integers_are_numbers_but_text_is_not() -> None:
    assert load_trial(TRIAL, [parse_override("time_limit=30")]).time_limit == 30.0
    assert load_trial(TRIAL, [parse_override("object.mass=1e-1")]).object.mass == 0.1  # YAML 1.1 would read text
    with pytest.raises(ConfigError, match="valid number"):
        load_trial(TRIAL, [parse_override("time_limit='30'")])


def test_shipped_sweep_checks_its_base_and_values() -> None:
    sweep = load_sweep(CONFIGS / "sweeps" / "push-icetea.yaml")
    assert sweep.base == TRIAL
    assert [v.key for v in sweep.vary] == ["goal", "object", "robot.sensors.camera.rate"]
    assert sweep.vary[2].values == (1, 5, 15, 30)


def write_sweep(tmp_path: Path, vary: str) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(f"base: {TRIAL}\ntrials: 3\nvary:\n{vary}\n", encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("vary", "words"),
    [
        (
            "  controler.s1: {grid: [1, 2]}",
            "s.yaml:4:3 (vary controler.s1 = 1): controler: unknown key (did you mean 'controller'?)",
        ),
        ("  object.mass: {grid: [0.4, -1]}", "object.mass: Input should be greater than 0 (got -1)"),
        (
            "  goal: {uniform: {low: [0.6, 0], high: [0.8, 0.1, 0]}}",
            "vary.goal.uniform: low [0.6, 0.0] and high [0.8, 0.1, 0.0] differ in shape",
        ),
        ("  time_limit: {uniform: {low: 5, high: 1}}", "vary.time_limit.uniform.high: low 5.0 > high 1.0"),
        ("  seed: {grid: [1], choice: [2]}", "vary.seed: expected exactly one of grid, choice, uniform"),
        ("  seed: {gird: [1]}", "vary.seed: expected exactly one of grid, choice, uniform"),
        ("  object: {choice: [nowhere.yaml]}", "object: no object config at"),
    ],
)
def test_bad_sweeps(tmp_path: Path, vary: str, words: str) -> None:
    with pytest.raises(ConfigError) as exc:
        load_sweep(write_sweep(tmp_path, vary))
    assert any(words in line for line in issues(exc)), issues(exc)


def test_sweep_values_resolve_relative_to_the_sweep_file(tmp_path: Path) -> None:
    (tmp_path / "o.yaml").write_text((CONFIGS / "objects" / "coffee.yaml").read_text(encoding="utf-8"))
    assert load_sweep(write_sweep(tmp_path, "  object: {choice: [o.yaml]}")).vary[0].values == ("o.yaml",)
    override = make_override("object", "o.yaml", "sweep", tmp_path)
    trial = load_trial(TRIAL, [override])
    assert isinstance(trial, TrialSpec) and trial.object.name == "coffee"


def test_load_tells_kinds_apart() -> None:
    kinds = {type(load(p)).__name__ for p in sorted(CONFIGS.rglob("*.yaml"))}
    assert kinds == {"ObjectSpec", "RobotSpec", "TrialSpec", "SweepSpec"}


def test_sweep_keys_are_checked_together(tmp_path: Path) -> None:
    """A predict trial needs a finger_path: varying both at once is valid, either alone is not."""
    both = "  task: {choice: [predict]}\n  finger_path: {choice: [[{to: [0.6, 0.05], speed: 0.02}]]}"
    assert len(load_sweep(write_sweep(tmp_path, both)).vary) == 2
    with pytest.raises(ConfigError) as exc:
        load_sweep(write_sweep(tmp_path, "  task: {choice: [predict]}"))
    lines = issues(exc)
    assert lines[0].endswith("s.yaml:4:3: vary.task: task = 'predict' makes the trial invalid:")
    assert "a predict trial needs a finger_path" in lines[1]


def test_sweep_base_must_be_a_trial(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(f"base: {CONFIGS / 'objects' / 'icetea.yaml'}\nvary: {{}}\n", encoding="utf-8")
    with pytest.raises(ConfigError) as exc:
        load_sweep(path)
    assert issues(exc)[0] == f"{path}:1:7: base: the trial this sweep varies is not valid:"
    assert "this is an object config, expected a trial config" in issues(exc)[1]


def test_override_into_an_unset_list_is_refused() -> None:
    with pytest.raises(ConfigError, match="perturbations: is not set, so it has no item 0; set the whole list"):
        load_trial(CONFIGS / "trials" / "explore-icetea.yaml", [parse_override("perturbations.0.time=1")])


def test_yaml_merge_keys_may_override(tmp_path: Path) -> None:
    path = tmp_path / "o.yaml"
    text = (CONFIGS / "objects" / "icetea.yaml").read_text(encoding="utf-8")
    text = text.replace("table:  {static: 0.298, kinetic: 0.269}", "table: &t {static: 0.298, kinetic: 0.269}")
    text = text.replace("finger: {static: 0.693, kinetic: 0.567}", "finger: {<<: *t, static: 0.5}")
    path.write_text(text, encoding="utf-8")
    obj = load(path)
    assert (obj.finger.static, obj.finger.kinetic) == (0.5, 0.269)  # type: ignore[union-attr]


def test_sweep_kinds_build_their_specs(tmp_path: Path) -> None:
    vary = (
        "  object: {cycle: [../objects/icetea.yaml, ../objects/coffee.yaml]}\n"
        "  start: {uniform: {low: [0.5, 0.0, -0.1], high: [0.6, 0.1, 0.1]}}\n"
        "  goal: {relative: {to: start, distance: [0.1, 0.2], turn: 0.3}}\n"
    )
    path = tmp_path / "sweeps" / "s.yaml"
    path.parent.mkdir()
    (tmp_path / "objects").symlink_to(CONFIGS / "objects")
    path.write_text(f"base: {TRIAL}\ntrials: 3\nresample: {{reachable: [goal]}}\nvary:\n{vary}", encoding="utf-8")
    sweep = load_sweep(path)
    cycle, _, goal = sweep.vary
    assert cycle.kind == "cycle" and cycle.values == ("../objects/icetea.yaml", "../objects/coffee.yaml")
    assert cycle.base_dir == path.parent and cycle.where == f"{path}:5:3"
    assert goal.kind == "relative" and goal.relative is not None
    assert goal.relative.distance == (0.1, 0.2) and goal.relative.heading == (0.0, 0.0)
    assert goal.relative.turn == (0.3, 0.3) and goal.relative.drawn == (True, False, False)
    assert goal.relative.origin is None  # relative to a varied key
    assert sweep.resample is not None and sweep.resample.reachable == ("goal",) and sweep.resample.attempts == 1000
    assert sweep.resample.where == f"{path}:3:1"


def test_a_relative_pose_around_the_base_trials_pose_takes_its_value() -> None:
    sweep = load_sweep(CONFIGS / "sweeps" / "push-beliefs.yaml")
    goal = sweep.vary[1]
    assert goal.relative is not None and goal.relative.origin == (0.55, 0.05, 0.0)  # push-icetea's start


def test_relative_pose_math_wraps_the_angle() -> None:
    x, y, theta = RelativeSpec.pose((0.5, 0.1, 3.0), 0.2, math.pi / 2, 0.5)
    assert (x, y) == pytest.approx((0.5, 0.3))
    assert theta == pytest.approx(3.5 - 2 * math.pi)


def test_a_friction_order_problem_and_the_other_checks_are_reported_together() -> None:
    # Every check runs on the built objects: one problem does not hide another.
    sets = ["object.friction.table.kinetic=0.9", "start=[5.0, 0.0, 0.0]"]
    with pytest.raises(ConfigError) as exc:
        load_trial(TRIAL, [parse_override(s) for s in sets])
    found = issues(exc)
    assert any("object.friction.table.kinetic: kinetic 0.9 > static 0.298" in line for line in found), found
    assert any("start: the object at [5.0, 0.0, 0.0] does not lie on the table" in line for line in found), found


def test_the_resolved_config_records_the_predictor_that_runs() -> None:
    # A push trial without a predictor runs the fused filter (Control issue): its log's config must
    # say so, or a replay of the log (which reads that config) would run the paper predictor.
    from pushcli.config import load_trial_text

    trial = load_trial_text(trial_text(**{"predictor: {type: fused}": ""}), "push without a predictor")
    assert trial.predictor.type == "fused"
    assert load_trial_text(trial.resolved_yaml, "its resolved config").predictor.type == "fused"
