"""Expert episodes for imitation learning: ``pushcli gym record`` (docs/gym.md#recording-expert-episodes).

Each episode of ``pushcli/Push-v0`` is run with the expert's action taken at every step and written
as one ``episode_NNNNNN.npz`` in LeRobot's naming (``observation.*``, ``action``, ``next.*``,
``timestamp``, ``frame_index``, ``episode_index``), with the simulator's truth as ``truth.*``;
``meta.json`` beside them describes every key (shape, unit) and lists the episodes.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from pushcli.errors import InputError
from pushcli.gym.env import DEFAULT_PHYSICS_RATE, PushEnv

#: Steps the expert may stay done before the episode is cut (it ended off the goal, or gave up).
IDLE_STEPS = 10
FORMAT = "pushcli-gym-episodes"
VERSION = 1

#: What each array holds: per step t (the observation before action t and what followed it).
KEYS: dict[str, dict[str, Any]] = {
    "observation.fingertip": {"shape": [4], "unit": "m, m, N, N", "meaning": "fingertip centre x, y and force fx, fy"},
    "observation.camera": {"shape": [3], "unit": "m, m, rad", "meaning": "latest camera pose of the object"},
    "observation.camera_age": {"shape": [1], "unit": "s", "meaning": "time since that pose's capture"},
    "observation.goal": {"shape": [3], "unit": "m, m, rad", "meaning": "the goal pose"},
    "action": {"shape": [2], "unit": "1 (x max_speed m/s)", "meaning": "the expert's fingertip velocity, normalised"},
    "next.reward": {"shape": [], "unit": "1", "meaning": "the reward of the step"},
    "next.terminated": {"shape": [], "unit": "bool", "meaning": "the episode ended at success or a failure"},
    "next.truncated": {"shape": [], "unit": "bool", "meaning": "the episode was cut (time limit, idle expert)"},
    "next.success": {"shape": [], "unit": "bool", "meaning": "the object rests within 1 cm and 5 deg of the goal"},
    "timestamp": {"shape": [], "unit": "s", "meaning": "simulated time of the observation"},
    "frame_index": {"shape": [], "unit": "1", "meaning": "the step's index in its episode"},
    "truth.object_pose": {"shape": [3], "unit": "m, m, rad", "meaning": "the object's true pose (simulator)"},
    "truth.finger": {"shape": [2], "unit": "m", "meaning": "the finger centre's true position (simulator)"},
}


@dataclass
class Recorded:
    """What :func:`record` wrote: the folder and each episode's entry of ``meta.json``."""

    folder: Path
    episodes: list[dict[str, Any]] = field(default_factory=list)

    @property
    def success_rate(self) -> float:
        return sum(e["success"] for e in self.episodes) / max(len(self.episodes), 1)


def _episode(env: PushEnv, index: int, seed: int) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """One expert episode; its arrays and its entry."""
    obs, info = env.reset(seed=seed)
    rows: dict[str, list[Any]] = {key: [] for key in KEYS}
    idle, total, step = 0, 0.0, 0
    while True:
        action = info["expert_action"]
        for name, value in obs.items():
            rows[f"observation.{name}"].append(value)
        rows["action"].append(action)
        rows["timestamp"].append(info["time"])
        rows["frame_index"].append(step)
        rows["truth.object_pose"].append(info["object_pose"])
        rows["truth.finger"].append(info["finger"])
        obs, reward, terminated, truncated, info = env.step(action)
        idle = idle + 1 if env.expert_done else 0
        if idle >= IDLE_STEPS and not terminated:
            truncated = True
        total += float(reward)
        rows["next.reward"].append(float(reward))
        rows["next.terminated"].append(terminated)
        rows["next.truncated"].append(truncated)
        rows["next.success"].append(bool(info["is_success"]))
        step += 1
        if terminated or truncated:
            break
    arrays = {key: np.asarray(values) for key, values in rows.items()}
    for key in ("observation.fingertip", "observation.camera", "observation.camera_age", "observation.goal", "action"):
        arrays[key] = arrays[key].astype(np.float32)
    arrays["episode_index"] = np.asarray(index)
    trial = env.episode_trial
    entry = {
        "episode_index": index,
        "file": f"episode_{index:06d}.npz",
        "seed": seed,
        "trial": trial.name,
        "object": trial.object.name,
        "steps": step,
        "success": bool(info["is_success"]),
        "failure": info.get("failure"),
        "return": total,
        "final_position_error_m": float(info["position_error"]),
        "final_angle_error_rad": float(info["angle_error"]),
    }
    return arrays, entry


def record(
    trial: str | Path,
    episodes: int,
    folder: Path,
    *,
    seed: int = 0,
    vary: str | Path | None = None,
    overrides: Mapping[str, Any] | Sequence[str] | None = None,
    physics_rate: float = DEFAULT_PHYSICS_RATE,
    log: bool = False,
    progress: Callable[[dict[str, Any]], None] | None = None,
) -> Recorded:
    """Run ``episodes`` expert episodes (seeded ``seed``, ``seed + 1``, ...) and write them to ``folder``.

    Raises
    ------
    InputError
        For a folder that already holds recorded episodes (nothing is overwritten), or a bad trial.
    """
    if (folder / "meta.json").exists():
        raise InputError(f"{folder}: already holds recorded episodes (meta.json); give a new folder")
    folder.mkdir(parents=True, exist_ok=True)
    env = PushEnv(
        trial,
        overrides=overrides,
        vary=vary,
        physics_rate=physics_rate,
        expert=True,
        log_dir=folder / "logs" if log else None,
    )
    done = Recorded(folder)
    try:
        for k in range(episodes):
            arrays, entry = _episode(env, k, seed + k)
            np.savez_compressed(folder / entry["file"], **arrays)  # type: ignore[arg-type]
            done.episodes.append(entry)
            if progress is not None:
                progress(entry)
    finally:
        env.close()
    meta = {
        "format": FORMAT,
        "version": VERSION,
        "env": "pushcli/Push-v0",
        "trial": str(trial),
        "vary": None if vary is None else str(vary),
        "overrides": dict(overrides) if isinstance(overrides, Mapping) else list(overrides or []),
        "physics_rate_hz": physics_rate,
        "control_rate_hz": env.control_rate,
        "max_speed_m_s": env.max_speed,
        "keys": KEYS,
        "episodes": done.episodes,
        "success_rate": done.success_rate,
    }
    (folder / "meta.json").write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    return done
