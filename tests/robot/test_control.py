"""Pushing to a goal (Sec. VII): the initial pushing point, the controller's signs and frames, and
end-to-end pushes in the simulator (nominal and explored beliefs, a poke, goals refused)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.analysis.metrics import PushMetrics
from pushcli.cli import app
from pushcli.config import load_trial, parse_override
from pushcli.config.types import TrialSpec
from pushcli.model.kinematics import object_twist
from pushcli.model.shapes import Polygon, Rectangle
from pushcli.robot.control.law import push_command, slow_down
from pushcli.robot.control.pushing_point import corner_limits, pushing_point
from pushcli.runner.push import push
from pushcli.runner.stacks import gains_for

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TRIAL = CONFIGS / "trials" / "push-icetea.yaml"
COFFEE = (f"object={CONFIGS}/objects/coffee.yaml", "start=[0.60, 0.10, 0.5]", "goal=[0.66, -0.10, -0.3]")
CEREAL = (f"object={CONFIGS}/objects/cereal.yaml", "start=[0.55, -0.15, 1.2]", "goal=[0.62, 0.08, 1.6]")
HEXAGON = Polygon(tuple((0.06 * math.cos(k * math.pi / 3), 0.06 * math.sin(k * math.pi / 3)) for k in range(6)))


def trial_with(*overrides: str) -> TrialSpec:
    return load_trial(TRIAL, [parse_override(o) for o in overrides])


# Initial pushing point (Fig. 7) ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("goal", "face_normal"),
    [((1.0, 0.2), (-1, 0)), ((-0.2, 1.0), (0, -1)), ((-1.0, -0.3), (1, 0)), ((0.1, -1.0), (0, 1))],
    ids=["ahead", "left", "behind", "right"],
)
def test_the_pushing_point_is_where_the_line_from_the_goal_through_the_centre_leaves(
    goal: tuple[float, float], face_normal: tuple[int, int]
) -> None:
    box = Rectangle((0.09, 0.06))
    p = pushing_point(box, [0.0, 0.0, 0.0], [*goal, 0.0])
    # On the face away from the goal, and on the line: the push direction points at the goal.
    assert box.faces.normal[p.face] == pytest.approx(np.array(face_normal, dtype=float))
    assert p.direction == pytest.approx(np.array(goal) / math.hypot(*goal))
    assert float(box.closest_boundary_point(p.point).distance) == pytest.approx(0.0, abs=1e-12)


def test_the_pushing_point_in_the_table_frame_turns_with_the_object() -> None:
    box = Rectangle((0.09, 0.06))
    # The object turned 90 deg: a goal ahead along +y of the table is ahead along its own +x.
    p = pushing_point(box, [0.5, 0.0, math.pi / 2], [0.5, 0.3, math.pi / 2])
    assert p.point == pytest.approx([-0.045, 0.0], abs=1e-12)


def test_the_pushing_point_keeps_off_the_corners() -> None:
    box = Rectangle((0.09, 0.09))
    # A goal along the diagonal puts the line through a corner: the point moves in along the face,
    # to 0.8 of the angle to the corner (docs/model.md#the-push-controllers-constants): 0.045 tan(0.8 x 45 deg)
    # from the face's middle.
    p = pushing_point(box, [0.0, 0.0, 0.0], [1.0, 1.0, 0.0])
    offset = 0.045 * math.tan(math.radians(36.0))
    assert max(abs(p.point[0]), abs(p.point[1])) == pytest.approx(0.045)
    assert min(abs(p.point[0]), abs(p.point[1])) == pytest.approx(offset)
    lo, hi = corner_limits(box, p.face)
    assert (lo, hi) == pytest.approx((0.045 - offset, 0.045 + offset))


def test_a_push_through_the_centre_stays_inside_the_finger_friction_cone() -> None:
    # The cereal box's long face: the corner rule allows contacts up to 60 deg off the normal (seen
    # from the centre), but a push through the centre from there slides the finger off. A goal 50 deg
    # up: the paper's line leaves the -x face 50 deg off its normal; with the cone of friction 0.75
    # the contact moves in to atan(0.75) = 36.9 deg (the short faces would be 28 deg off the goal).
    box = Rectangle((0.052, 0.192))
    goal = [math.cos(math.radians(50.0)), math.sin(math.radians(50.0)), 0.0]
    free = pushing_point(box, [0.0, 0.0, 0.0], goal)
    kept = pushing_point(box, [0.0, 0.0, 0.0], goal, cone=0.75)
    assert free.face == kept.face and box.faces.normal[free.face] == pytest.approx([-1.0, 0.0])
    assert free.point[1] == pytest.approx(-0.026 * math.tan(math.radians(50.0)))
    assert kept.point[1] == pytest.approx(-0.026 * 0.75)


def test_the_face_whose_allowed_points_push_nearest_the_goal_wins() -> None:
    # A goal 72 deg up: the -x face's line point is beyond its corner limit (60 deg), which would push
    # 12 deg off; the -y short face's limit (90 - 12 deg) comes within 6.6 deg and wins.
    box = Rectangle((0.052, 0.192))
    p = pushing_point(box, [0.0, 0.0, 0.0], [0.1, 0.3, 0.0])
    assert box.faces.normal[p.face] == pytest.approx([0.0, -1.0])
    corner = 0.8 * math.degrees(math.atan(0.026 / 0.096))
    assert math.degrees(math.atan2(p.direction[1], p.direction[0])) == pytest.approx(90.0 - corner)


@pytest.mark.parametrize("angle", [10.0, 100.0, 190.0, 280.0])
def test_the_pushing_point_of_a_polygon(angle: float) -> None:
    a = math.radians(angle)
    p = pushing_point(HEXAGON, [0.0, 0.0, 0.0], [math.cos(a), math.sin(a), 0.0])
    # On the hexagon's boundary, on the face opposite the goal, pushing straight at it (no corner near).
    assert float(HEXAGON.closest_boundary_point(p.point).distance) == pytest.approx(0.0, abs=1e-12)
    assert float(HEXAGON.faces.normal[p.face] @ np.array([math.cos(a), math.sin(a)])) < -0.8
    assert p.direction == pytest.approx([math.cos(a), math.sin(a)], abs=1e-9)


def test_a_lead_turns_the_pushing_line_against_the_turn_to_make() -> None:
    box = Rectangle((0.09, 0.09))
    p = pushing_point(box, [0.0, 0.0, 0.0], [1.0, 0.0, 0.4], lead=0.5)
    assert math.atan2(p.direction[1], p.direction[0]) == pytest.approx(-0.2)


# The controller (eq. 23) -----------------------------------------------------------------------------


def _command(goal: tuple[float, float, float], contact: tuple[float, float] = (-0.045, 0.0)) -> tuple[float, float]:
    trial = trial_with()
    model = trial.belief.model(trial.object)
    c = push_command(model, [0.0, 0.0, 0.0], goal, contact, [-1.0, 0.0], gains_for(trial), (0.09, 0.09))
    omega = float(object_twist(np.asarray(contact), np.array([c.v_for, c.v_lat]), model.rho)[2])
    return c.v_lat, omega


def test_a_goal_straight_ahead_is_pushed_straight() -> None:
    v_lat, omega = _command((0.2, 0.0, 0.0))
    assert v_lat == pytest.approx(0.0, abs=1e-12)
    assert omega == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("side", [1.0, -1.0], ids=["left", "right"])
def test_a_goal_to_one_side_turns_the_object_towards_it(side: float) -> None:
    v_lat, omega = _command((0.2, side * 0.05, 0.0))
    assert math.copysign(1.0, omega) == side  # left: counter-clockwise
    assert math.copysign(1.0, v_lat) == -side  # the finger moves the other way (t2 < 0)


def test_near_the_goal_the_orientation_error_drives_the_turn() -> None:
    # At 5 mm straight behind a goal turned +0.2 rad: r_phi dominates and turns the object towards it.
    _, omega = _command((0.005, 0.0, 0.2))
    assert omega > 0.0


def test_the_lateral_speed_stays_in_the_finger_friction_cone() -> None:
    trial = trial_with()
    model = trial.belief.model(trial.object)
    gains = replace(gains_for(trial), max_slip_speed=0.0)
    c = push_command(model, [0.0, 0.0, 0.0], [0.3, 0.25, 0.0], [-0.045, 0.0], [-1.0, 0.0], gains, (0.09, 0.09))
    from pushcli.model.contact import ContactState, finger_contact

    motion = finger_contact(
        np.array([-0.045, 0.0]), np.array([-1.0, 0.0]), np.array([c.v_for, c.v_lat]), model.rho, model.finger.static
    )
    assert int(motion.state) == ContactState.STICK
    assert abs(c.v_lat) > 0.5 * c.v_for  # it is saturated, not small


def test_the_push_stops_once_the_goal_is_behind_the_face() -> None:
    trial = trial_with()
    model = trial.belief.model(trial.object)
    goal = [-0.01, 0.02, 0.0]
    c = push_command(model, [0.0, 0.0, 0.0], goal, [-0.045, 0.0], [-1.0, 0.0], gains_for(trial), (0.09, 0.09))
    assert c.stop == "the goal is behind the pushing face"
    assert slow_down(0.001, (0.09, 0.09)) < slow_down(0.03, (0.09, 0.09)) < slow_down(0.2, (0.09, 0.09)) == 1.0


# End to end ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "overrides",
    [
        (),
        COFFEE,
        CEREAL,
    ],
    ids=["icetea", "coffee", "cereal"],
)
def test_the_paper_objects_reach_their_goals_with_nominal_beliefs(tmp_path: Path, overrides: tuple[str, ...]) -> None:
    summary = push(trial_with(*overrides), tmp_path / "push.mcap", 0)
    m = summary.metrics
    assert summary.success, summary
    assert m.final_position_error_m is not None and m.final_angle_error_rad is not None
    assert m.final_position_error_m < 0.01 and m.final_angle_error_rad < math.radians(5.0)
    assert m.time_to_goal_s is not None and m.path_length_m is not None and m.path_length_m > 0.15


@pytest.mark.parametrize("name", ["icetea", "coffee", "cereal"])
def test_the_paper_objects_reach_their_goals_with_explored_beliefs(tmp_path: Path, name: str) -> None:
    from pushcli.runner.explore import explore

    estimates = tmp_path / f"{name}.estimates.yaml"
    explored = load_trial(CONFIGS / "trials" / f"explore-{name}.yaml")
    assert explore(explored, tmp_path / "explore.mcap", 0, estimates).success
    where = {"icetea": (), "coffee": COFFEE, "cereal": CEREAL}[name]
    summary = push(trial_with(*where, f"belief={estimates}"), tmp_path / "push.mcap", 0)
    assert summary.success, summary


def test_a_poke_in_mid_push_is_recovered(tmp_path: Path) -> None:
    # Fig. 11d: a hand knocks the box sideways (8 cm/s) while it is being pushed.
    summary = push(
        trial_with("perturbations=[{time: 9.0, impulse: [0.0, 0.035], point: [0.01, 0.0]}]"), tmp_path / "p.mcap", 0
    )
    assert summary.success, summary


def test_push_command_logs_and_summary(tmp_path: Path) -> None:
    import json

    from pushcli.log.reader import read_log
    from pushcli.runner.offline import analyze_log

    result = CliRunner().invoke(app, ["push", str(TRIAL), "-o", str(tmp_path / "p.mcap"), "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert set(summary["metrics"]) == {
        "final_position_error_m",
        "final_angle_error_rad",
        "time_to_goal_s",
        "path_length_m",
        "max_slip_m",
        "contact_losses",
    }
    assert summary["stop_reason"].startswith("at the goal")
    data = read_log(tmp_path / "p.mcap")
    phases = {m["phase"] for m in data.messages["/control/command"]}
    assert {"look", "approach", "touch", "start", "push", "back off"} <= phases
    pushing = [m for m in data.messages["/control/command"] if m["phase"] == "push"]
    assert max(abs(m["v_for"]) for m in pushing) == pytest.approx(0.015)
    assert analyze_log(tmp_path / "p.mcap").metrics == PushMetrics(**summary["metrics"])
    # analyze says it as the push did: mm, deg, the verdict, the path; the figure's title too.
    analysed = CliRunner().invoke(app, ["analyze", str(tmp_path / "p.mcap")])
    assert analysed.exit_code == 0, analysed.output
    m = summary["metrics"]
    final = f"{1000 * m['final_position_error_m']:.1f} mm, {math.degrees(m['final_angle_error_rad']):.2f} deg"
    assert f"final      {final} from the goal (truth): success" in analysed.output
    assert f"time to goal {m['time_to_goal_s']:.1f} s" in analysed.output and "_rad" not in analysed.output
    from pushcli.runner.offline import figure_inputs

    scene, _, _ = figure_inputs(tmp_path / "p.mcap")
    assert scene.outcome == (
        f"success: {1000 * m['final_position_error_m']:.1f} mm, {math.degrees(m['final_angle_error_rad']):.1f} deg "
        f"from the goal at {m['time_to_goal_s']:.1f} s"
    )


@pytest.mark.parametrize(
    ("goal", "why"),
    [("goal=[0.3, -0.58, 0.0]", "does not lie on the table"), ("goal=[0.95, 0.30, 0.0]", "cannot reach")],
)
def test_goals_off_the_table_or_out_of_reach_are_refused(tmp_path: Path, goal: str, why: str) -> None:
    result = CliRunner().invoke(app, ["push", str(TRIAL), "--set", goal, "-o", str(tmp_path / "p.mcap")])
    assert result.exit_code == 2, result.output
    assert why in result.output and "goal" in result.output
    assert not (tmp_path / "p.mcap").exists()


def test_a_push_trial_runs_on_the_fused_filter_unless_it_says_otherwise(tmp_path: Path) -> None:
    text = TRIAL.read_text().replace("predictor: {type: fused}\n", "").replace("../", f"{CONFIGS}/")
    (tmp_path / "push.yaml").write_text(text)
    assert load_trial(tmp_path / "push.yaml").predictor.type == "fused"
    assert load_trial(tmp_path / "push.yaml", [parse_override("predictor.type=paper")]).predictor.type == "paper"
