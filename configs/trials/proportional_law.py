"""A proportional push law, a baseline for eq. 23: push towards the goal's position, steer by the
heading error alone, ignore the goal's orientation (docs/plugins.md#a-controller-law)."""

import math

import numpy as np

from pushcli.robot.base import RobotSetup
from pushcli.robot.control.law import Command


class ProportionalLaw:
    """``v_lat = -k e v_for``: ``e`` the direction to the goal less the pushing axis (table frame)."""

    def __init__(self, setup: RobotSetup, gain: float = 1.5) -> None:
        self.speed, self.stop_distance = setup.gains.speed, setup.gains.stop_distance
        self.gain = gain  # lateral per forward speed, per rad of heading error

    def command(
        self,
        pose: tuple[float, float, float],
        goal: tuple[float, float, float],
        contact: tuple[float, float],
        normal: tuple[float, float],
    ) -> Command:
        x, y, theta = pose
        dx, dy = goal[0] - x, goal[1] - y
        d = math.hypot(dx, dy)
        axis = theta + math.atan2(-contact[1], -contact[0])  # from the contact through the centre
        ax, ay = math.cos(axis), math.sin(axis)
        e = math.remainder(math.atan2(dy, dx) - axis, math.tau)
        v_for = self.speed * min(1.0, max(d / 0.05, 0.2))  # slower over the last 5 cm
        v_lat = max(-v_for, min(v_for, -self.gain * e * v_for))  # a lateral push turns the axis back
        stop = None
        if d < self.stop_distance:
            stop = "at the goal"
        elif dx * ax + dy * ay < 0.0:
            stop = "the goal is behind the pushing face"
        velocity = np.array([v_for * ax - v_lat * ay, v_for * ay + v_lat * ax])
        return Command(v_for, v_lat, velocity, d, math.nan, e, math.nan, stop)
