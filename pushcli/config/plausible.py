"""Values that are valid but do not look like a tabletop push: warnings, not errors.

A config in cm and g (``size: [12, 8]``, ``mass: 300``) passes every check of the schema and of
:mod:`pushcli.config.checks`, and the model then answers for a 12 m, 300 kg block. :data:`RANGES`
is the one table of what is plausible for each quantity a config gives, each bound with its
reason; a value outside gets a warning at its file, line and key naming the SI unit expected and,
where dividing by a common unit's factor brings it into range, that unit (``cm?``). The loader
gives them as :class:`~pushcli.errors.ConfigWarning` (Python warnings); the command line prints
them on stderr and keeps exit 0. The functions return ``(key path, message)`` pairs, as the
checks do.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pushcli.config.document import Key
from pushcli.config.types import BeliefSpec, EstimatesSpec, ObjectSpec, RobotSpec, TrialSpec
from pushcli.model.params import Estimate
from pushcli.model.shapes import Rectangle

Problems = list[tuple[Key, str]]


@dataclass(frozen=True)
class Plausible:
    """The plausible range of a quantity (SI), what it is, and the units it is mistaken for.

    ``hints``: ``(unit, factor)``, the factor that unit's number is multiplied by to be SI (cm:
    0.01); the first that brings every offending value into the range is suggested.
    """

    low: float
    high: float
    unit: str  # the SI unit's symbol ("" for a plain number)
    expect: str  # the SI unit's name, as the warning says what was expected
    what: str  # "is not plausible for <what>"
    hints: tuple[tuple[str, float], ...] = ()

    def fits(self, value: float) -> bool:
        """Whether ``value`` lies inside the range (bounds included)."""
        return self.low <= value <= self.high

    def hint(self, values: Sequence[float]) -> str | None:
        """The unit the offending ``values`` were probably written in, if one fits them all."""
        for unit, factor in self.hints:
            if all(self.fits(v * factor) for v in values):
                return unit
        return None


LENGTH = (("cm", 0.01), ("mm", 0.001))
SMALL_LENGTH = (("mm", 0.001), ("cm", 0.01))  # for what is usually written in mm
SPEED = (("mm/s", 0.001), ("cm/s", 0.01))
DEGREES = (("deg", math.pi / 180.0),)
MILLI = (("ms", 0.001),)
GRAMS = (("g", 0.001),)
FRICTION_WHAT = "a friction coefficient between dry solids"

#: Plausible values of a tabletop push, by quantity. Each bound's reason is given beside it. The
#: paper's boxes (configs/objects/icetea.yaml, coffee.yaml, cereal.yaml) and the MIT push dataset's
#: steel plates (configs/objects/mcube-*.yaml), the shipped arm (configs/robots/rosie.yaml) and
#: finger, and the shipped trials all lie well inside: tests/config/test_shipped.py holds them to it.
RANGES: dict[str, Plausible] = {
    # Low: about a fingertip's width (the shipped finger is 16 mm across, the MIT probe 9.5 mm): a
    # shorter side leaves no face to push. High: the default table is 1.2 m across and the shipped
    # arm reaches 1.0 m. The paper's boxes are 0.05-0.19 m, the MIT plates 0.09-0.16 m.
    "object.size": Plausible(0.01, 1.0, "m", "metres", "a tabletop object's side", LENGTH),
    # Low: a 3 mm sheet, still a side for the finger to touch (the MIT plates are 13 mm high).
    # High: taller than the arm's 1 m reach (the paper's boxes are 0.18-0.26 m).
    "object.height": Plausible(0.003, 1.0, "m", "metres", "a tabletop object's height", LENGTH),
    # Low: 10 g slides at 0.03 N on a table of friction 0.3, no more than the fingertip sensor's
    # noise (0.02 N std). High: 5 kg needs 20 N to slide at table friction 0.4, the finger's
    # default force limit. The paper's boxes are 0.27-0.52 kg, the MIT plates 0.84-1.33 kg.
    "object.mass": Plausible(0.01, 5.0, "kg", "kilograms", "a tabletop object's mass", GRAMS),
    # Each coordinate at most half the largest plausible side (the offset must also lie inside
    # the footprint, which the checks require).
    "object.com_offset": Plausible(-0.5, 0.5, "m", "metres", "a centre of pressure on a tabletop object", LENGTH),
    # Dry friction between solids: about 0.04 for PTFE on steel, the least of common materials;
    # up to about 1.5 for rubber on a dry surface (more is sticky, not sliding). The paper's
    # boxes on its table 0.24-0.34; steel on plywood about 0.25.
    "friction.table": Plausible(0.03, 1.5, "", "a plain number", FRICTION_WHAT),
    # As the table's, but a soft silicone fingertip reaches about 2 (the paper's finger 0.57-0.94).
    "friction.finger": Plausible(0.03, 2.0, "", "a plain number", FRICTION_WHAT),
    # Upper arms and forearms of tabletop manipulators are 0.3-0.6 m (UR5 0.425 and 0.392 m,
    # UR10 0.612 m, KUKA LWR 4 0.40 m); above 1 m there is none. Low: 2 cm, a wrist offset.
    "arm.links": Plausible(0.02, 1.0, "m", "metres", "a tabletop arm's link length", LENGTH),
    # A joint turns at most one turn either way; a limit in degrees read as radians exceeds it
    # (170 deg reads 170 rad).
    "arm.joint_limits": Plausible(-2 * math.pi, 2 * math.pi, "rad", "radians", "a joint limit", DEGREES),
    # Arms move their joints at 1.7-3.2 rad/s at most (KUKA LWR 4 1.7-3.1, Franka Panda 2.2-2.6,
    # UR5 3.14); 10 rad/s is beyond any. Low: a push's 1.5 cm/s, 0.3 m from a joint, takes 0.05.
    "arm.joint_speed_limits": Plausible(0.05, 10.0, "rad/s", "radians per second", "a joint speed limit", DEGREES),
    # Low: 1 mm is a needle's point, not a pushing finger (the MIT probe's radius is 4.75 mm, the
    # shipped finger's 8 mm). High: 5 cm is a fist, wider than the paper's narrowest face (5.2 cm).
    "finger.radius": Plausible(0.001, 0.05, "m", "metres", "a fingertip's radius", SMALL_LENGTH),
    # Cartesian impedance. Low: at 10 N/m the 1.2 N that slides a paper box deflects the finger
    # 12 cm, longer than the push. High: torque-controlled arms offer up to about 5000 N/m (KUKA
    # LWR 4; Franka Panda about 3000); 10^4 N/m is beyond them (the shipped finger 400 N/m).
    "finger.stiffness": Plausible(10.0, 1e4, "N/m", "newtons per metre", "a fingertip's stiffness"),
    # Low: none (undamped is allowed). High: at the push's 1.5 cm/s, 1000 N s/m resists with 15 N,
    # most of the finger's default 20 N force limit (the shipped finger 15 N s/m).
    "finger.damping": Plausible(0.0, 1000.0, "N s/m", "newton seconds per metre", "a fingertip's damping"),
    # Force-torque sensors stream at 100 Hz to a few kHz (the MIT data about 250 Hz, the shipped
    # fingertip 120 Hz); 1 kHz is above the simulator's default 600 Hz, which no stream may exceed.
    # Low: at 10 Hz a 1.5 cm/s push moves 1.5 mm between samples, the contact geometry's scale.
    "fingertip.rate": Plausible(10.0, 1000.0, "Hz", "hertz", "a fingertip sensor's rate"),
    # A miniature force-torque sensor resolves about 0.003 N (ATI Nano17); a noise of 1 N std is
    # as large as the 1.2 N that slides a paper box: nothing could be measured.
    "fingertip.force_noise": Plausible(0.0, 1.0, "N", "newtons (std)", "a force sensor's noise", (("mN", 0.001),)),
    # Joint encoders give the fingertip to well under a millimetre; 5 mm std is more than half the
    # shipped finger's radius.
    "fingertip.position_noise": Plausible(
        0.0, 0.005, "m", "metres (std)", "a fingertip's position noise", SMALL_LENGTH
    ),
    # Low: 0.1 Hz, one pose in 10 s, fewer than one per push (the shipped sweeps go down to 1 Hz).
    # High: 1 kHz, beyond motion capture (the MIT data's 250 Hz; the paper's camera 15 Hz).
    "camera.rate": Plausible(0.1, 1000.0, "Hz", "hertz", "a camera's rate"),
    # 5 cm std is half a paper box: the camera would not tell where it is (the shipped 2 mm).
    "camera.position_noise": Plausible(0.0, 0.05, "m", "metres (std)", "a camera's position noise", SMALL_LENGTH),
    # 0.5 rad (29 deg) std: the box's orientation unknown (the shipped 0.01 rad).
    "camera.angle_noise": Plausible(0.0, 0.5, "rad", "radians (std)", "a camera's angle noise", DEGREES),
    # Vision pipelines deliver in 10-200 ms (the shipped 30 ms); a second late, a push at 1.5 cm/s
    # has moved the box 1.5 cm.
    "camera.latency": Plausible(0.0, 1.0, "s", "seconds", "a camera's latency", MILLI),
    # A constant error as large as the noises' bounds above.
    "camera.bias_position": Plausible(-0.05, 0.05, "m", "metres", "a camera's position bias", SMALL_LENGTH),
    "camera.bias_angle": Plausible(-0.5, 0.5, "rad", "radians", "a camera's angle bias", DEGREES),
    # Low: 1 s, what a 1.5 cm push at the default 1.5 cm/s takes. High: an hour, longer than any
    # tabletop push (an exploration of 10 repetitions takes about 100 s).
    "trial.time_limit": Plausible(1.0, 3600.0, "s", "seconds of simulated time", "a trial's time limit", MILLI),
    # The finger's speeds, scripted or the controller's v_ref. Low: at 1 mm/s a 10 cm push takes
    # 100 s, past the default 60 s time limit. High: at 0.3 m/s the object slides on 2 cm after the
    # finger stops (v^2 / (2 mu g) at table friction 0.25): not the quasi-static pushing the model
    # describes (the paper's v_ref 1.5 cm/s, the MIT pushes 1-15 cm/s).
    "trial.speed": Plausible(0.001, 0.3, "m/s", "metres per second", "a pushing finger's speed", SPEED),
    # Eq. (23c) r_e = s1 e v_for d^2 (d up to d_extra): at s1 = 10^5 a heading error of 0.01 rad
    # 10 cm from the goal asks for 10 v_for sideways, near the 15.8 v_for limit (bang-bang); at 10
    # a 0.5 rad error there gets 0.05 v_for (hardly corrected). The paper's s1 = 830.
    "controller.s1": Plausible(10.0, 1e5, "", "a plain number (1/m^2)", "a heading gain s1 of eq. (23c)"),
    # Eq. (23d) r_phi = s2 phi v_for at the goal: from s2 = 1600 on, 0.01 rad of orientation error
    # asks for the whole 15.8 v_for; at 0.1 a 0.5 rad error gets 0.05 v_for. The paper's s2 = 45.
    "controller.s2": Plausible(0.1, 1600.0, "", "a plain number", "an orientation gain s2 of eq. (23d)"),
    # phi_a = b eta: b = 1 heads straight at the goal, b > 1 curves the path onto the goal's axis
    # (the paper's 1.5); from b = 5 on, a bearing of 33 deg already meets the 0.9 pi clamp.
    "controller.b": Plausible(1.0, 5.0, "", "a plain number", "a path-curving factor b (Fig. 8)"),
}


def _out_of_range(name: str, key: Key, values: Sequence[float], what: str | None = None) -> Problems:
    """A warning at ``key`` when any of ``values`` lies outside :data:`RANGES` ``[name]`` (``what``:
    another wording of the quantity)."""
    entry = RANGES[name]
    off = [float(v) for v in values if not entry.fits(float(v))]
    if not off:
        return []
    unit = f" {entry.unit}" if entry.unit else ""
    shown = [f"{v:g}{unit}" for v in off]
    text = shown[0] if len(shown) == 1 else ", ".join(shown[:-1]) + " and " + shown[-1]
    verb = "is" if len(off) == 1 else "are"
    span = f"about {entry.low:g} to {entry.high:g}{unit}"
    hint = entry.hint(off)
    expected = f"{entry.expect}, {span}" + (f"; {hint}?" if hint else "")
    return [(key, f"{text} {verb} not plausible for {what or entry.what} (expected {expected})")]


def _friction(pairs: Sequence[tuple[str, float | None]], name: str, key: Key) -> Problems:
    problems: Problems = []
    for field, value in pairs:
        if value is not None:
            problems += _out_of_range(name, (*key, field), [value])
    return problems


def plausible_object(obj: ObjectSpec, key: Key = ()) -> Problems:
    """Size (or a polygon's extent), height, mass, centre of pressure and friction of an object."""
    shape = obj.shape
    if isinstance(shape, Rectangle):
        problems = _out_of_range("object.size", (*key, "shape", "size"), shape.size)
    else:
        extent = [float(e) for e in np.ptp(shape.vertices, axis=0)]
        width = "a tabletop object's width along x or y"
        problems = _out_of_range("object.size", (*key, "shape", "vertices"), extent, width)
    problems += _out_of_range("object.height", (*key, "height"), [obj.height])
    problems += _out_of_range("object.mass", (*key, "mass"), [obj.mass])
    problems += _out_of_range("object.com_offset", (*key, "com_offset"), obj.com_offset)
    for surface in ("table", "finger"):
        pair = getattr(obj.friction, surface)
        pairs = (("static", pair.static), ("kinetic", pair.kinetic))
        problems += _friction(pairs, f"friction.{surface}", (*key, "friction", surface))
    return problems


def plausible_robot(robot: RobotSpec, key: Key = ()) -> Problems:
    """Links, joint limits and speeds, the finger, and the sensors' rates, noises and latency."""
    arm, finger, tip, camera = robot.arm, robot.finger, robot.sensors.fingertip, robot.sensors.camera
    problems = _out_of_range("arm.links", (*key, "arm", "links"), arm.links)
    limits = [q for pair in arm.joint_limits for q in pair]
    problems += _out_of_range("arm.joint_limits", (*key, "arm", "joint_limits"), limits)
    problems += _out_of_range("arm.joint_speed_limits", (*key, "arm", "joint_speed_limits"), arm.joint_speed_limits)
    for name in ("radius", "stiffness", "damping"):
        problems += _out_of_range(f"finger.{name}", (*key, "finger", name), [getattr(finger, name)])
    sensors = (*key, "sensors")
    for name in ("rate", "force_noise", "position_noise"):
        problems += _out_of_range(f"fingertip.{name}", (*sensors, "fingertip", name), [getattr(tip, name)])
    for name in ("rate", "position_noise", "angle_noise", "latency"):
        problems += _out_of_range(f"camera.{name}", (*sensors, "camera", name), [getattr(camera, name)])
    bias = (*sensors, "camera", "bias")
    problems += _out_of_range("camera.bias_position", bias, camera.bias[:2])
    problems += _out_of_range("camera.bias_angle", bias, camera.bias[2:])
    return problems


def _belief(belief: BeliefSpec) -> Problems:
    """An inline belief's mass and friction (a deliberately wrong belief is still in kg)."""
    key: Key = ("belief",)
    problems: Problems = []
    if belief.mass is not None:
        problems += _out_of_range("object.mass", (*key, "mass"), [belief.mass])
    for surface in ("table", "finger"):
        pairs = [(f"{surface}_{kind}", getattr(belief, f"{surface}_{kind}")) for kind in ("static", "kinetic")]
        problems += _friction(pairs, f"friction.{surface}", key)
    return problems


def plausible_trial(trial: TrialSpec) -> Problems:
    """The object's and the robot's values, an inline belief's, the time limit and the speeds and
    gains of the finger's path and the controller."""
    problems = plausible_object(trial.object, ("object",)) + plausible_robot(trial.robot, ("robot",))
    if trial.belief.kind == "inline":
        problems += _belief(trial.belief)
    problems += _out_of_range("trial.time_limit", ("time_limit",), [trial.time_limit])
    for i, waypoint in enumerate(trial.finger_path):
        problems += _out_of_range("trial.speed", ("finger_path", i, "speed"), [waypoint.speed])
    controller = trial.controller
    problems += _out_of_range("trial.speed", ("controller", "speed"), [controller.speed])
    for name in ("s1", "s2", "b"):
        problems += _out_of_range(f"controller.{name}", ("controller", name), [getattr(controller, name)])
    return problems


def plausible_estimates(values: EstimatesSpec) -> Problems:
    """Measured mass, friction and probe radius, against the object's and the finger's ranges."""
    names = {"mass": "object.mass", "finger_radius": "finger.radius"}
    names.update({f"{s}_{k}": f"friction.{s}" for s in ("table", "finger") for k in ("static", "kinetic")})
    problems: Problems = []
    for field, name in names.items():
        estimate: Estimate | None = getattr(values, field)
        if estimate is not None:
            problems += _out_of_range(name, ("estimates", field, "value"), [estimate.value])
    return problems
