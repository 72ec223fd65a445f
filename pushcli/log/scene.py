"""Foxglove messages of a run: frame transforms, the 3D scene and event logs (docs/log.md#foxglove-messages).

They follow the official schemas vendored in ``foxglove/``: times as ``{sec, nsec}`` equal to
the log time, planar yaw as the quaternion ``(0, 0, sin(theta/2), cos(theta/2))``, and entity ids
fixed for the whole run so that entities update instead of piling up.

``/tf`` and ``/scene`` go out at 30 Hz and are only for viewing, so they are rendered straight
to JSON text from templates with 7 significant digits (0.1 um at a metre), which is several
times faster than building and encoding nested dictionaries.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Any

from pushcli.model.se2 import transform_points
from pushcli.streams import NS

INFO, WARNING, ERROR = 2, 3, 4  # foxglove.LogLevel
FORCE_ARROW_SCALE = 0.05  # m of arrow per N
ARM_HEIGHT = 0.3  # m above the table, where the arm is drawn

_EMPTY = ("arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models")


def stamp(t: int) -> dict[str, int]:
    """A foxglove time from nanoseconds."""
    return {"sec": t // NS, "nsec": t % NS}


def _stamp_json(t: int) -> str:
    return '{"sec":%d,"nsec":%d}' % (t // NS, t % NS)


def _yaw_json(theta: float) -> str:
    """The quaternion of a rotation by ``theta`` about z: (0, 0, sin(theta/2), cos(theta/2))."""
    return '{"x":0,"y":0,"z":%.9g,"w":%.9g}' % (math.sin(theta / 2.0), math.cos(theta / 2.0))


def _pose_json(x: float, y: float, z: float, theta: float) -> str:
    return '{"position":{"x":%.7g,"y":%.7g,"z":%.7g},"orientation":%s}' % (x, y, z, _yaw_json(theta))


def event(t: int, message: str, level: int = INFO) -> dict[str, Any]:
    """A ``foxglove.Log`` event."""
    return {"timestamp": stamp(t), "level": level, "message": message, "name": "pushcli", "file": "", "line": 0}


def transforms(t: int, frames: dict[str, tuple[float, float, float]]) -> str:
    """A ``foxglove.FrameTransforms`` (JSON text) from the table frame to each named planar pose."""
    when = _stamp_json(t)
    items = [
        '{"timestamp":%s,"parent_frame_id":"table","child_frame_id":%s,"translation":{"x":%.7g,"y":%.7g,"z":0},'
        '"rotation":%s}' % (when, json.dumps(name), x, y, _yaw_json(theta))
        for name, (x, y, theta) in frames.items()
    ]
    return '{"transforms":[' + ",".join(items) + "]}"


def _colour(r: float, g: float, b: float, a: float = 1.0) -> str:
    return f'{{"r":{r},"g":{g},"b":{b},"a":{a}}}'


def _entity(t: int, entity_id: str, **primitives: str) -> str:
    """One ``foxglove.SceneEntity``; every primitive list is present (empty unless given)."""
    lists = ",".join(f'"{kind}":[{primitives.get(kind, "")}]' for kind in _EMPTY)
    return (
        f'{{"timestamp":{_stamp_json(t)},"frame_id":"table","id":"{entity_id}",'
        f'"lifetime":{{"sec":0,"nsec":0}},"frame_locked":false,"metadata":[],{lists}}}'
    )


class SceneRenderer:
    """Renders ``foxglove.SceneUpdate`` messages of one run: object, goal ghost, finger, force, arm.

    Parameters
    ----------
    corners : sequence of (x, y)
        The object's footprint in its own frame (m).
    height : float
        Object height (m).
    box_size : (float, float) or None
        For a rectangle its sides (drawn as a cube); None draws the footprint as a prism outline.
    radius : float
        Fingertip radius (m).
    goal : (x, y, theta) or None
        Goal pose, drawn as a translucent ghost.
    """

    def __init__(
        self,
        corners: Sequence[tuple[float, float]],
        height: float,
        box_size: tuple[float, float] | None,
        radius: float,
        goal: tuple[float, float, float] | None,
    ) -> None:
        self._corners = list(corners)
        self._height = height
        self._box = box_size
        self._radius = radius
        self._goal = goal

    def _body(self, pose: tuple[float, float, float], colour: str) -> tuple[str, str]:
        """(primitive kind, JSON) of the object at a pose."""
        x, y, theta = pose
        h = self._height
        if self._box is not None:
            size = '{"x":%.7g,"y":%.7g,"z":%.7g}' % (self._box[0], self._box[1], h)
            return "cubes", f'{{"pose":{_pose_json(x, y, h / 2.0, theta)},"size":{size},"color":{colour}}}'
        ring = [(float(px), float(py)) for px, py in transform_points(pose, self._corners)]
        segments = []
        for (ax, ay), (bx, by) in zip(ring, ring[1:] + ring[:1], strict=True):
            segments += [(ax, ay, 0.0), (bx, by, 0.0), (ax, ay, h), (bx, by, h), (ax, ay, 0.0), (ax, ay, h)]
        points = ",".join('{"x":%.7g,"y":%.7g,"z":%.7g}' % p for p in segments)
        line = (
            f'{{"type":2,"pose":{_pose_json(0, 0, 0, 0)},"thickness":0.002,"scale_invariant":false,'
            f'"points":[{points}],"color":{colour},"colors":[],"indices":[]}}'
        )
        return "lines", line  # type 2: LINE_LIST, each pair of points a segment

    def render(
        self,
        t: int,
        pose: tuple[float, float, float],
        finger: tuple[float, float],
        force: tuple[float, float],
        arm_points: Sequence[tuple[float, float]],
    ) -> str:
        """The scene at time ``t`` (ns) as ``foxglove.SceneUpdate`` JSON text."""
        kind, body = self._body(pose, _colour(0.2, 0.4, 0.9, 0.8))
        entities = [_entity(t, "object", **{kind: body})]
        if self._goal is not None:
            kind, ghost = self._body(self._goal, _colour(0.2, 0.8, 0.3, 0.3))
            entities.append(_entity(t, "goal", **{kind: ghost}))
        fx, fy = finger
        r = self._radius
        size = f'{{"x":{2 * r},"y":{2 * r},"z":{2 * r}}}'
        sphere = f'{{"pose":{_pose_json(fx, fy, r, 0.0)},"size":{size},"color":{_colour(0.9, 0.2, 0.2)}}}'
        entities.append(_entity(t, "finger", spheres=sphere))
        magnitude = math.hypot(*force)
        arrow = ""
        if magnitude > 1e-6:
            length = magnitude * FORCE_ARROW_SCALE
            arrow = (
                f'{{"pose":{_pose_json(fx, fy, r, math.atan2(force[1], force[0]))},"shaft_length":{0.8 * length:.7g},'
                f'"shaft_diameter":0.003,"head_length":{0.2 * length:.7g},"head_diameter":0.008,'
                f'"color":{_colour(1.0, 0.6, 0.0)}}}'
            )
        entities.append(_entity(t, "force", arrows=arrow))
        points = ",".join('{"x":%.7g,"y":%.7g,"z":%.7g}' % (px, py, ARM_HEIGHT) for px, py in arm_points)
        line = (
            f'{{"type":0,"pose":{_pose_json(0, 0, 0, 0)},"thickness":0.01,"scale_invariant":false,'
            f'"points":[{points}],"color":{_colour(0.5, 0.5, 0.5)},"colors":[],"indices":[]}}'
        )  # type 0: LINE_STRIP through the base, the joints and the fingertip
        entities.append(_entity(t, "arm", lines=line))
        return '{"deletions":[],"entities":[' + ",".join(entities) + "]}"
