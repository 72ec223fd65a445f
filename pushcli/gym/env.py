"""``pushcli/Push-v0``: push an object to a goal pose on a table with Coulomb friction, one fingertip
on an impedance, seen through a noisy 120 Hz fingertip sensor and a 15 Hz camera with latency
(docs/gym.md).

The environment drives the trial loop every command runs (:class:`~pushcli.runner.trial.TrialLoop`)
with a robot stack of its own (:class:`~pushcli.gym.stack.ActionStack`): an action sets the
fingertip velocity the stack commands at each fingertip sample until the next control step. What
the agent observes is what the robot sees; the simulator's truth is only in ``info``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any, SupportsFloat

import gymnasium
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from pushcli.config.loader import load_trial, load_trial_text
from pushcli.config.overrides import Override, make_override, overrides_of
from pushcli.config.sweeps import load_sweep
from pushcli.config.types import SweepSpec, TrialSpec
from pushcli.errors import InputError, SimulationError
from pushcli.gym.render import TopView
from pushcli.gym.stack import ActionStack
from pushcli.log.writer import Keep, LogWriter
from pushcli.model._ops import ScalarOps
from pushcli.model.se2 import rotate_xy, wrap_angle
from pushcli.model.shapes import closest_face
from pushcli.runner.push import SUCCESS
from pushcli.runner.record import Recorder
from pushcli.runner.stacks import pusher_for, setup_for
from pushcli.runner.trial import TrialLoop
from pushcli.streams import NS
from pushcli.sweep.plan import draw_trial

Obs = dict[str, NDArray[np.float32]]

#: The shipped trial an environment made without one pushes (``pushcli examples``' trials/push-icetea.yaml).
DEFAULT_TRIAL = ("examples", "trials", "push-icetea.yaml")
#: Physics steps per second unless ``physics_rate`` says otherwise: the lowest rate whose pushes stay
#: within the simulator's oracle tolerance (docs/gym-rates.md).
DEFAULT_PHYSICS_RATE = 360.0
#: Agent actions per second (Push-T's 10 Hz).
DEFAULT_CONTROL_RATE = 10.0
#: m/s of fingertip speed an action of norm 1 per axis commands: the pushing program's travel speed.
DEFAULT_MAX_SPEED = 0.7
#: The shaped reward's scales: an error of one success tolerance (1 cm, 5 deg) is worth 1; the
#: finger's gap to the object 0.1 per cm; reaching the goal (at rest) earns the bonus.
REACH_WEIGHT = 0.1
SUCCESS_BONUS = 10.0
#: N: the observed force's bound (a reading is clipped to it; the finger's force limit is far below).
FORCE_BOUND = 100.0
#: m the observed positions may lie beyond the table (camera poses) or the arm's reach (the fingertip).
POSITION_MARGIN = 0.1
#: s an episode's reset waits at most for the first camera pose.
FIRST_POSE_WAIT = 1.0


def _shipped_trial() -> Path:
    return Path(str(resources.files("pushcli").joinpath(*DEFAULT_TRIAL)))


def _overrides(given: Mapping[str, Any] | Sequence[str] | None, rate: float | None) -> list[Override]:
    """Overrides as ``pushcli.load_trial`` takes them, with the physics rate last."""
    made = overrides_of(given)
    if rate is not None:
        made.append(make_override("sim.rate", rate, "physics_rate", Path.cwd()))
    return made


class PushEnv(gymnasium.Env[Obs, NDArray[np.float32]]):
    """Push the trial's object to its goal with one fingertip (docs/gym.md).

    Parameters
    ----------
    trial : str, Path or TrialSpec, optional
        A push trial (its file, or loaded); by default the shipped ice tea push.
    overrides : mapping or sequence of str, optional
        Overrides of the trial as ``pushcli.load_trial`` takes them: dotted keys to values
        (``{"goal": [0.6, 0.1, 0.0]}``) or ``--set`` texts (``["goal=[0.6, 0.1, 0.0]"]``).
    vary : str, Path or SweepSpec, optional
        A sweep file whose ``vary`` and ``resample`` are drawn at every reset (domain randomisation:
        start, goal, object, sensor noise, ...), applied to ``trial``; ``reset(options={"vary": ...})``
        for one episode.
    control_rate : float
        Actions per second (Hz); the fingertip sensor's rate must be a multiple of it.
    physics_rate : float or None
        Physics steps per second (Hz); None keeps the trial's ``sim.rate``.
    max_speed : float
        The fingertip speed (m/s) per axis of an action of 1.
    expert : bool
        ``info["expert_action"]``: the pushing program's action, on the same observations.
    render_mode : {"rgb_array"} or None
        ``render()`` returns a top view of the table (H x W x 3, uint8).
    log_dir : str or Path, optional
        Write each episode's MCAP log there (``episode-0000.mcap``, ...); none by default.
    log_keep : {"full", "lean", "summary"}
        What an episode's log keeps.
    image_size : int
        The rendered view's width (px).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": DEFAULT_CONTROL_RATE}  # noqa: RUF012

    def __init__(
        self,
        trial: str | Path | TrialSpec | None = None,
        *,
        overrides: Mapping[str, Any] | Sequence[str] | None = None,
        vary: str | Path | SweepSpec | None = None,
        control_rate: float = DEFAULT_CONTROL_RATE,
        physics_rate: float | None = DEFAULT_PHYSICS_RATE,
        max_speed: float = DEFAULT_MAX_SPEED,
        expert: bool = False,
        render_mode: str | None = None,
        log_dir: str | Path | None = None,
        log_keep: Keep = "lean",
        image_size: int = 320,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InputError(f"render_mode {render_mode!r}: the environment renders 'rgb_array' or nothing")
        if not (max_speed > 0 and control_rate > 0):
            raise InputError("max_speed and control_rate must be positive")
        self._extra = _overrides(overrides, physics_rate)
        self._trial_path, self.trial = self._load(trial)
        self._vary = self._sweep(vary)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": control_rate}
        self.control_rate, self.max_speed, self.expert = float(control_rate), float(max_speed), expert
        samples = self.trial.robot.sensors.fingertip.rate / self.control_rate
        if abs(samples - round(samples)) > 1e-9 or round(samples) < 1:
            raise InputError(
                f"control_rate {control_rate:g} Hz: the fingertip sensor's rate "
                f"({self.trial.robot.sensors.fingertip.rate:g} Hz) must be a whole multiple of it"
            )
        self._per_step = round(samples)
        self._log_dir = None if log_dir is None else Path(log_dir)
        self._log_keep: Keep = log_keep
        self._image_size = image_size
        self._episodes = 0
        self._draws = 0  # draws from ``vary`` since the last seeded reset (a ``cycle``'s index)
        self._loop: TrialLoop | None = None
        self._ticks: Any = None
        self._writer: LogWriter | None = None
        self._view: TopView | None = None
        self._potential = 0.0
        self._return = 0.0
        self._t = 0
        self._noise = 0
        self._obs_space = self._spaces(self.trial)
        self.observation_space = self._obs_space  # type: ignore[assignment]
        self._bounds = {
            k: (b.low.astype(float).tolist(), b.high.astype(float).tolist())
            for k, b in self._obs_space.spaces.items()
            if isinstance(b, spaces.Box)
        }
        self.action_space = spaces.Box(np.float32(-1.0), np.float32(1.0), (2,), np.float32)

    # --- set-up ---------------------------------------------------------------------------------

    @staticmethod
    def _spaces(trial: TrialSpec) -> spaces.Dict:
        """The observation space: bounds from the table, the arm's reach and the force bound."""
        lo, hi = np.asarray(trial.table.min) - POSITION_MARGIN, np.asarray(trial.table.max) + POSITION_MARGIN
        arm, finger = trial.robot.arm.geometry, trial.robot.finger
        reach = arm.reach + finger.force_limit / finger.stiffness + POSITION_MARGIN  # the spring's stretch
        base = np.asarray(arm.base[:2])
        tip_lo, tip_hi = base - reach, base + reach
        pi = math.pi

        def box(low: list[float], high: list[float]) -> spaces.Box:
            return spaces.Box(np.array(low, dtype=np.float32), np.array(high, dtype=np.float32), dtype=np.float32)

        force = FORCE_BOUND
        pose = box([lo[0], lo[1], -pi], [hi[0], hi[1], pi])
        return spaces.Dict(
            {
                "fingertip": box([tip_lo[0], tip_lo[1], -force, -force], [tip_hi[0], tip_hi[1], force, force]),
                "camera": pose,
                "camera_age": box([0.0], [trial.time_limit]),
                "goal": pose,
            }
        )

    def _load(self, trial: str | Path | TrialSpec | None) -> tuple[Path | None, TrialSpec]:
        if trial is None:
            trial = _shipped_trial()
        if isinstance(trial, TrialSpec):
            where = str(trial.source) if trial.source is not None else trial.name
            spec = load_trial_text(trial.resolved_yaml, where, self._extra) if self._extra else trial
            path = trial.source
        else:
            path = Path(trial)
            spec = load_trial(path, self._extra)
        if spec.goal is None:
            where = str(spec.source) if spec.source is not None else spec.name
            raise InputError(f"{where}: goal: the environment pushes to a trial's goal; this trial has none")
        return path, spec

    def _sweep(self, vary: str | Path | SweepSpec | None) -> SweepSpec | None:
        spec = vary if vary is None or isinstance(vary, SweepSpec) else load_sweep(Path(vary))
        if spec is not None and self._trial_path is not None:
            spec = dataclasses.replace(spec, base=self._trial_path)  # the sweep's vary, this env's trial
        return spec

    def _episode_trial(self, options: Mapping[str, Any]) -> TrialSpec:
        extra = _overrides(options.get("overrides"), None)
        vary = self._sweep(options["vary"]) if "vary" in options else self._vary
        if vary is not None:  # the episode's overrides apply to the drawn trial
            trial = draw_trial(vary, self._draws, self.np_random, [*self._extra, *extra])
            self._draws += 1
            return trial
        if extra:
            return load_trial_text(self.trial.resolved_yaml, str(self.trial.source or self.trial.name), extra)
        return self.trial

    # --- the episode ----------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Obs, dict[str, Any]]:
        """Start an episode: the trial (drawn, with ``vary``), the sensors' noise seeded from the
        environment's generator; the robot waits at its home until the first camera pose arrives.

        ``options``: ``vary`` (a sweep file, drawn for this episode), ``overrides`` (a mapping of
        ``--set`` keys for this episode)."""
        super().reset(seed=seed)
        if seed is not None:
            self._draws = 0  # a seeded reset draws as a new environment's first reset does
        self._end_episode()
        trial = self._episode_trial(options or {})
        noise = self._noise = int(self.np_random.integers(2**63))
        expert = None
        if self.expert:
            expert = pusher_for(trial, dataclasses.replace(setup_for(trial), period=1.0 / self.control_rate))
        self._stack = ActionStack(expert)
        if self._log_dir is not None:
            self._log_dir.mkdir(parents=True, exist_ok=True)
            out = self._log_dir / f"episode-{self._episodes:04d}.mcap"
            self._writer = LogWriter(out, "gym", noise, trial.resolved_yaml, keep=self._log_keep)
        self._record = Recorder(self._writer)
        self._loop = TrialLoop(trial, self._stack, self._record, noise)
        self._loop.event(0, f"start: gym episode {self._episodes} of trial {trial.name}")
        self._episode_trial_spec = trial
        self._episodes += 1
        self._ticks = self._loop.samples()
        self._t = next(self._ticks)
        while self._stack.pose is None:  # the camera's latency: its first pose arrives after t = 0
            if self._t > FIRST_POSE_WAIT * NS:
                raise SimulationError(f"no camera pose arrived in the first {FIRST_POSE_WAIT:g} s")
            self._t = next(self._ticks)
        self._steps, self._return = 0, 0.0
        truth = self._truth()
        self._potential = truth["potential"]
        return self._observation(), self._info(truth, None)

    def step(self, action: NDArray[np.float32]) -> tuple[Obs, SupportsFloat, bool, bool, dict[str, Any]]:
        """Command the fingertip velocity ``action * max_speed`` (m/s, table frame) for one control period."""
        if self._ticks is None or self._loop is None:
            raise gymnasium.error.ResetNeeded("call reset() before step(), and after an episode ends")
        a = np.clip(np.asarray(action, dtype=float).reshape(2), -1.0, 1.0)
        self._stack.velocity = (float(a[0]) * self.max_speed, float(a[1]) * self.max_speed)
        terminated = truncated = False
        failure = None
        try:
            for _ in range(self._per_step):
                self._t = next(self._ticks)
        except StopIteration:
            truncated = True  # the trial's time limit
        except SimulationError as exc:
            terminated, failure = True, str(exc)
        self._steps += 1
        truth = self._truth()
        reward = self._potential - truth["potential"]
        self._potential = truth["potential"]
        if truth["success"] and failure is None:
            terminated = True
            reward += SUCCESS_BONUS
        self._return += reward
        info = self._info(truth, failure)
        if terminated or truncated:
            self._end_episode(info)
        return self._observation(), reward, terminated, truncated, info

    def _truth(self) -> dict[str, Any]:
        assert self._loop is not None
        world, trial = self._loop.world, self._episode_trial_spec
        assert trial.goal is not None
        x, y, theta = world.object_pose
        finger = world.finger_position
        goal = trial.goal
        position = math.hypot(x - goal[0], y - goal[1])
        angle = abs(float(wrap_angle(theta - goal[2])))
        c, s = math.cos(theta), math.sin(theta)
        px, py = rotate_xy(c, -s, finger[0] - x, finger[1] - y)  # the finger in the object's frame
        outline = closest_face(ScalarOps, trial.object.shape.face_table, px, py)
        gap = max(outline.distance - trial.robot.finger.radius, 0.0)
        potential = position / SUCCESS[0] + angle / SUCCESS[1] + REACH_WEIGHT * gap / 0.01
        success = position <= SUCCESS[0] and angle <= SUCCESS[1] and world.object_at_rest
        return {
            "pose": (x, y, theta),
            "finger": finger,
            "position": position,
            "angle": angle,
            "gap": gap,
            "potential": potential,
            "success": success,
            "touching": world.contact.touching,
        }

    def _observation(self) -> Obs:
        stack, trial = self._stack, self._episode_trial_spec
        assert stack.tip is not None and stack.pose is not None and trial.goal is not None
        tip, pose = stack.tip, stack.pose
        age = max(self._t - pose.t, 0) / NS
        space = self._bounds
        values = {
            "fingertip": (tip.x, tip.y, tip.fx, tip.fy),
            "camera": (pose.x, pose.y, float(wrap_angle(pose.theta))),
            "camera_age": (age,),
            "goal": (trial.goal[0], trial.goal[1], float(wrap_angle(trial.goal[2]))),
        }
        # Within the bounds: a reading beyond them (many noise deviations) is clipped to them.
        return {
            k: np.array([min(max(x, lo), hi) for x, lo, hi in zip(v, *space[k], strict=True)], dtype=np.float32)
            for k, v in values.items()
        }

    def _info(self, truth: dict[str, Any], failure: str | None) -> dict[str, Any]:
        info: dict[str, Any] = {
            "is_success": bool(truth["success"]),
            "position_error": truth["position"],
            "angle_error": truth["angle"],
            "object_pose": np.array(truth["pose"]),
            "finger": np.array(truth["finger"]),
            "touching": bool(truth["touching"]),
            "time": self._t / NS,
        }
        if failure is not None:
            info["failure"] = failure
        elif self._stack.expert is not None:
            info["expert_action"] = self.expert_action()
        return info

    def expert_action(self) -> NDArray[np.float32]:
        """The pushing program's next action (normalised like the agent's), asked once per control step."""
        expert = self._stack.expert
        assert expert is not None
        command = expert.command(self._t)
        v = np.array([command.vx, command.vy]) / self.max_speed
        largest = float(np.abs(v).max())
        if largest > 1.0:  # faster than the action space: the same direction, slower
            v = v / largest
        action: NDArray[np.float32] = v.astype(np.float32)
        return action

    @property
    def episode_trial(self) -> TrialSpec:
        """The trial of the current episode (drawn by ``vary``, if any)."""
        return self._episode_trial_spec

    @property
    def expert_done(self) -> bool:
        """Whether the expert has ended its program (at the goal by its estimate, or given up)."""
        return self._stack.expert is not None and self._stack.expert.done

    def _end_episode(self, info: dict[str, Any] | None = None) -> None:
        if self._ticks is not None:
            self._ticks.close()
            self._ticks = None
        if self._writer is not None and self._loop is not None:
            summary = {
                "command": "gym",
                "trial": self._episode_trial_spec.name,
                "seed": self._noise,
                "log": str(self._writer.path),
                "steps": self._steps,
                "return": self._return,
                "success": None if info is None else info["is_success"],
                "sim_time_s": self._t / NS,
            }
            self._record.summary(self._t, summary)
            self._writer.close()
        self._writer = None

    # --- rendering and closing ------------------------------------------------------------------

    def render(self) -> NDArray[np.uint8] | None:
        """A top view (rgb_array): table, object, goal, finger and arm, as the truth has them."""
        if self.render_mode is None or self._loop is None:
            return None
        if self._view is None:
            self._view = TopView(self._episode_trial_spec, self._image_size)
        world = self._loop.world
        return self._view.draw(self._episode_trial_spec, world.object_pose, world.finger_position, world.arm)

    def close(self) -> None:
        self._end_episode()
        super().close()
