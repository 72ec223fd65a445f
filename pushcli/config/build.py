"""Turn checked pydantic configs into the frozen dataclasses of :mod:`pushcli.config.types`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pushcli.config import types as t
from pushcli.config.checks import shape_of
from pushcli.config.schema import (
    BeliefConfig,
    ChoiceVary,
    CycleVary,
    EstimatesConfig,
    GridVary,
    ObjectConfig,
    RelativeVary,
    ResampleConfig,
    RobotConfig,
    SweepConfig,
    TrialConfig,
)
from pushcli.config.schema import Estimate as EstimateConfig
from pushcli.model.params import Estimate, FrictionPair
from pushcli.model.shapes import Rectangle, Shape


def _vec2(values: list[float]) -> t.Vec2:
    return (float(values[0]), float(values[1]))


def _pose(values: list[float]) -> t.Pose:
    return (float(values[0]), float(values[1]), float(values[2]))


def object_spec(c: ObjectConfig) -> t.ObjectSpec:
    """Build an :class:`~pushcli.config.types.ObjectSpec`."""
    return t.ObjectSpec(
        name=c.name,
        shape=shape_of(c.shape),
        height=c.height,
        mass=c.mass,
        com_offset=_vec2(c.com_offset),
        table=FrictionPair(c.friction.table.static, c.friction.table.kinetic),
        finger=FrictionPair(c.friction.finger.static, c.friction.finger.kinetic),
    )


def robot_spec(c: RobotConfig) -> t.RobotSpec:
    """Build a :class:`~pushcli.config.types.RobotSpec`."""
    arm, tip, cam = c.arm, c.sensors.fingertip, c.sensors.camera
    return t.RobotSpec(
        name=c.name,
        arm=t.ArmSpec(
            base=_pose(arm.base),
            links=tuple(arm.links),
            joint_limits=tuple(_vec2(limit) for limit in arm.joint_limits),
            joint_speed_limits=tuple(arm.joint_speed_limits),
            home=tuple(arm.home),
        ),
        finger=t.FingerSpec(c.finger.radius, c.finger.stiffness, c.finger.damping, c.finger.mass, c.finger.force_limit),
        sensors=t.SensorsSpec(
            fingertip=t.FingertipSensorSpec(tip.rate, tip.force_noise, tip.position_noise),
            camera=t.CameraSpec(
                cam.rate, cam.position_noise, cam.angle_noise, cam.latency, cam.dropout, _pose(cam.bias)
            ),
        ),
    )


def belief_spec(belief: str | BeliefConfig, estimates: t.EstimatesSpec | None = None) -> t.BeliefSpec:
    """Build a :class:`~pushcli.config.types.BeliefSpec` (a path is already absolute here)."""
    if isinstance(belief, BeliefConfig):
        return t.BeliefSpec("inline", None, **belief.model_dump())
    if belief == "nominal":
        return t.BeliefSpec("nominal")
    return t.BeliefSpec("file", Path(belief), estimates=estimates)


def estimates_spec(c: EstimatesConfig, source: Path | None) -> t.EstimatesSpec:
    """Build an :class:`~pushcli.config.types.EstimatesSpec`."""
    e = c.estimates

    def one(value: EstimateConfig | None) -> Estimate | None:
        return None if value is None else Estimate(value.value, value.std, value.n)

    return t.EstimatesSpec(
        object=c.object,
        shape=shape_of(c.shape),
        source=source,
        **{name: one(getattr(e, name)) for name in t.ESTIMATE_NAMES},
    )


def trial_spec(
    c: TrialConfig, source: Path | None, resolved_yaml: str, estimates: t.EstimatesSpec | None = None
) -> t.TrialSpec:
    """Build a :class:`~pushcli.config.types.TrialSpec` (with the belief's estimates, if a file)."""
    return t.TrialSpec(
        name=c.name,
        task=c.task,
        object=object_spec(c.object),
        robot=robot_spec(c.robot),
        belief=belief_spec(c.belief, estimates),
        table=t.TableSpec(_vec2(c.table.min), _vec2(c.table.max)),
        start=_pose(c.start),
        goal=None if c.goal is None else _pose(c.goal),
        seed=c.seed,
        time_limit=c.time_limit,
        sim=t.SimSpec(c.sim.rate, (c.sim.support_grid[0], c.sim.support_grid[1])),
        perturbations=tuple(t.PerturbationSpec(p.time, _vec2(p.impulse), _vec2(p.point)) for p in c.perturbations),
        controller=t.ControllerSpec(
            c.controller.s1,
            c.controller.s2,
            c.controller.b,
            c.controller.speed,
            c.controller.d_extra,
            c.controller.stop_distance,
            c.controller.max_slip_speed,
            c.controller.reapproaches,
            (c.controller.tolerance[0], c.controller.tolerance[1]),
        ),
        finger_path=tuple(t.WaypointSpec(_vec2(w.to), w.speed) for w in c.finger_path),
        # A push runs on the fused filter's state unless the trial says otherwise (Control issue).
        predictor=t.PredictorSpec(
            c.predictor.type if "predictor" in c.model_fields_set or c.task != "push" else "fused",
            c.predictor.contact,
        ),
        repetitions=c.repetitions,
        source=source,
        resolved_yaml=resolved_yaml,
    )


def _span(value: float | list[float]) -> tuple[t.Span, bool]:
    """A relative pose's span: ``[low, high]`` (drawn) or one number (fixed)."""
    if isinstance(value, list):
        return (float(value[0]), float(value[1])), True
    return (float(value), float(value)), False


def sweep_spec(
    c: SweepConfig, source: Path | None, origins: dict[str, tuple[str, Path]], resample_where: str = ""
) -> t.SweepSpec:
    """Build a :class:`~pushcli.config.types.SweepSpec` (the base path is already absolute).

    ``origins`` gives each varied key's ``file:line:col`` and the folder its relative paths resolve
    against; ``resample_where`` the position of ``resample``.
    """
    vary = []
    for key, v in c.vary.items():
        where, base_dir = origins[key]
        if isinstance(v, GridVary):
            vary.append(t.VarySpec(key, "grid", tuple(v.grid), where=where, base_dir=base_dir))
        elif isinstance(v, ChoiceVary):
            vary.append(t.VarySpec(key, "choice", tuple(v.choice), where=where, base_dir=base_dir))
        elif isinstance(v, CycleVary):
            vary.append(t.VarySpec(key, "cycle", tuple(v.cycle), where=where, base_dir=base_dir))
        elif isinstance(v, RelativeVary):
            r = v.relative
            (distance, d), (heading, h), (turn, u) = _span(r.distance), _span(r.heading), _span(r.turn)
            relative = t.RelativeSpec(r.to, distance, heading, turn, (d, h, u))
            vary.append(t.VarySpec(key, "relative", relative=relative, where=where, base_dir=base_dir))
        else:
            vary.append(
                t.VarySpec(key, "uniform", low=v.uniform.low, high=v.uniform.high, where=where, base_dir=base_dir)
            )
    resample = None
    if isinstance(c.resample, ResampleConfig):
        resample = t.ResampleSpec(c.resample.attempts, tuple(c.resample.reachable), resample_where)
    elif c.resample:
        resample = t.ResampleSpec(ResampleConfig().attempts, (), resample_where)
    return t.SweepSpec(Path(c.base), c.trials, c.seed, tuple(vary), source, resample, c.log)


def shape_config(shape: Shape) -> dict[str, Any]:
    """The config mapping of a footprint (the inverse of :func:`~pushcli.config.checks.shape_of`)."""
    if isinstance(shape, Rectangle):
        return {"type": "rectangle", "size": [shape.size[0], shape.size[1]]}
    return {"type": "polygon", "vertices": [[float(x), float(y)] for x, y in shape.vertices]}
