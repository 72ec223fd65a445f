"""pushcli/Push-v0 (docs/gym.md): the Gymnasium contract, what the agent sees, its rewards and endings,
domain randomisation, the expert, logs, rendering and vectorisation."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pushcli.gym
from pushcli.errors import InputError
from pushcli.gym.env import SUCCESS_BONUS, PushEnv
from pushcli.runner.push import SUCCESS

ROOT = Path(__file__).resolve().parents[2]
TRIAL = ROOT / "configs" / "trials" / "push-icetea.yaml"
SWEEP = ROOT / "configs" / "sweeps" / "push-random.yaml"


def run(env: PushEnv, actions: np.ndarray, seed: int) -> list[tuple]:
    obs, info = env.reset(seed=seed)
    out = [(obs, 0.0, False, False, info)]
    for a in actions:
        out.append(env.step(a))
        if out[-1][2] or out[-1][3]:
            break
    return out


def same(a: object, b: object) -> bool:
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)):
        return isinstance(b, (tuple, list)) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and np.array_equal(a, b)
    return a == b


def test_the_environment_passes_gymnasium_s_checker() -> None:
    env = gymnasium.make("pushcli/Push-v0", render_mode="rgb_array")
    check_env(env.unwrapped)
    env.close()


def test_registered_on_import_and_by_module_name_in_a_fresh_interpreter() -> None:
    assert pushcli.gym.ENV_ID in gymnasium.registry
    code = (
        "import gymnasium\n"
        "env = gymnasium.make('pushcli.gym:pushcli/Push-v0')\n"
        "print(type(env.unwrapped).__name__, sorted(env.observation_space.spaces))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split()[0] == "PushEnv"
    assert "['camera', 'camera_age', 'fingertip', 'goal']" in out


def test_the_same_seed_and_actions_give_the_same_episode_and_another_seed_other_noise() -> None:
    actions = np.random.default_rng(3).uniform(-1, 1, (25, 2)).astype(np.float32)
    env = PushEnv()
    first, again = run(env, actions, seed=7), run(env, actions, seed=7)
    assert same(first, again)
    other = run(PushEnv(), actions, seed=8)
    assert not np.array_equal(first[5][0]["camera"], other[5][0]["camera"])  # the sensors' noise differs
    env.close()


def test_the_agent_sees_the_sensors_and_the_truth_is_only_in_info() -> None:
    env = PushEnv()
    obs, info = env.reset(seed=0)
    trial = env.episode_trial
    assert set(obs) == {"fingertip", "camera", "camera_age", "goal"}
    # The first camera pose arrives after the camera's latency; the reset waits for it.
    latency = trial.robot.sensors.camera.latency
    assert latency <= info["time"] < latency + 1 / trial.robot.sensors.fingertip.rate + 1e-9
    assert obs["camera_age"][0] == pytest.approx(info["time"], abs=1e-6)
    np.testing.assert_allclose(obs["goal"], trial.goal, atol=1e-6)
    # The camera pose is noisy (2 mm): close to the truth, never equal to it.
    error = np.hypot(*(obs["camera"][:2] - info["object_pose"][:2]))
    assert 0 < error < 0.01
    assert obs["fingertip"][:2] == pytest.approx(info["finger"], abs=0.002)
    assert np.hypot(*obs["fingertip"][2:]) < 0.1  # a free finger feels only the sensor's noise (N)
    env.close()


def test_an_action_commands_the_fingertip_velocity_scaled_by_max_speed() -> None:
    env = PushEnv(max_speed=0.2)
    obs, _ = env.reset(seed=0)
    start = obs["fingertip"][:2].copy()
    for _ in range(5):  # 0.5 s at -0.2 m/s along y, away from the object (the arm's home is beside it)
        obs, *_ = env.step(np.array([0.0, -1.0], dtype=np.float32))
    moved = obs["fingertip"][:2] - start
    # 0.1 m less the impedance's lag (K 400 N/m, D 15 N s/m, 0.05 kg: under 4 cm at 0.2 m/s).
    assert moved[1] == pytest.approx(-0.1, abs=0.04)
    assert abs(moved[0]) < 0.01
    env.close()


def test_at_the_goal_the_episode_ends_in_success_with_the_bonus() -> None:
    trial = pushcli.load_trial(TRIAL)
    env = PushEnv(trial, overrides={"goal": list(trial.start)})
    _, info = env.reset(seed=0)
    assert info["position_error"] == 0 and info["angle_error"] == 0
    _, reward, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
    assert terminated and not truncated and info["is_success"]
    gap = 0.1 * (info["position_error"] / SUCCESS[0])  # no progress: the potential only changes with the gap
    assert reward == pytest.approx(SUCCESS_BONUS, abs=1.0 + gap)
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(np.zeros(2, dtype=np.float32))
    env.close()


def test_the_trial_s_time_limit_truncates() -> None:
    # 1 s at 120 Hz: samples 0..120; the reset takes samples 0..4 (the camera's 30 ms), each step 12.
    env = PushEnv(overrides={"time_limit": 1.0})
    env.reset(seed=0)
    for k in range(1, 11):
        _, _, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
        assert not terminated
        assert truncated == (k == 10)
    assert info["time"] == pytest.approx(1.0)
    env.close()


def test_a_reward_is_the_potential_s_decrease() -> None:
    env = PushEnv()
    env.reset(seed=0)
    rewards = [env.step(np.array([0.3, 0.0], dtype=np.float32))[1] for _ in range(5)]
    # The finger moves towards the object from its home: the gap term falls, nothing else changes.
    assert all(r > 0 for r in rewards)
    env.close()


def test_reset_draws_the_trial_from_a_sweep_s_vary_and_the_seed_fixes_the_draw() -> None:
    env = PushEnv(vary=SWEEP)
    drawn = []
    for seed in (0, 1, 0):
        env.reset(seed=seed)
        t = env.episode_trial
        drawn.append((t.object.name, t.start, t.goal))
    assert drawn[0] == drawn[2] and drawn[0] != drawn[1]
    env.reset(options={"overrides": {"goal": [0.6, 0.1, 0.0]}})
    assert env.episode_trial.goal == (0.6, 0.1, 0.0)
    env.close()


def test_bad_options_are_input_errors_naming_what_is_wrong(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="whole multiple"):
        PushEnv(control_rate=7.0)
    with pytest.raises(InputError, match="goal"):
        PushEnv(ROOT / "configs" / "trials" / "predict-icetea.yaml")
    with pytest.raises(InputError, match="render_mode"):
        PushEnv(render_mode="human")


def test_render_draws_the_object_goal_and_finger() -> None:
    env = PushEnv(render_mode="rgb_array", image_size=200)
    env.reset(seed=0)
    frame = env.render()
    assert frame is not None and frame.dtype == np.uint8 and frame.shape[1] == 200 and frame.shape[2] == 3
    colours = {tuple(c) for c in frame.reshape(-1, 3)}
    assert {(52, 101, 164), (78, 154, 6), (204, 0, 0)} <= colours  # object, goal outline, finger
    env.close()


def test_the_expert_pushes_the_box_to_the_goal_on_its_own_actions() -> None:
    env = PushEnv(expert=True)
    _, info = env.reset(seed=0)
    for _ in range(400):
        action = info["expert_action"]
        assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)
        _, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert terminated and info["is_success"]
    assert info["position_error"] <= SUCCESS[0] and info["angle_error"] <= SUCCESS[1]
    env.close()


def test_an_episode_log_only_when_asked(tmp_path: Path) -> None:
    env = PushEnv(log_dir=tmp_path / "logs", overrides={"time_limit": 1.0})
    for seed in (0, 1):
        env.reset(seed=seed)
        done = False
        while not done:
            *_, terminated, truncated, _ = env.step(np.zeros(2, dtype=np.float32))
            done = terminated or truncated
    env.close()
    logs = sorted((tmp_path / "logs").glob("*.mcap"))
    assert [p.name for p in logs] == ["episode-0000.mcap", "episode-0001.mcap"]
    run = pushcli.read_log(logs[1])
    assert run.complete and run.command == "gym"
    assert run.summary is not None and run.summary["success"] is False and run.summary["steps"] == 10
    assert len(run.stream("/sensors/fingertip")) == 121  # 1 s at 120 Hz, both ends


def test_environments_step_together_in_an_async_vector_env() -> None:
    envs = gymnasium.vector.AsyncVectorEnv([lambda: gymnasium.make("pushcli/Push-v0") for _ in range(2)])
    obs, _ = envs.reset(seed=[0, 1])
    assert obs["fingertip"].shape == (2, 4)
    for _ in range(3):
        obs, rewards, terminated, _, _ = envs.step(np.zeros((2, 2), dtype=np.float32))
    assert rewards.shape == (2,) and not terminated.any()
    assert not math.isclose(float(obs["camera"][0, 0]), float(obs["camera"][1, 0]))  # each its own noise
    envs.close()


def test_gym_record_writes_expert_episodes_and_their_description(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from pushcli.cli import app

    out = tmp_path / "episodes"
    args = ["gym", "record", str(TRIAL), "-n", "1", "-o", str(out), "--set", "time_limit=40", "--json"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    meta = json.loads((out / "meta.json").read_text())
    assert meta["format"] == "pushcli-gym-episodes" and meta["episodes"][0]["success"] is True
    data = np.load(out / "episode_000000.npz")
    steps = meta["episodes"][0]["steps"]
    assert set(meta["keys"]) | {"episode_index"} == set(data.files)
    for key, spec in meta["keys"].items():
        assert data[key].shape == (steps, *spec["shape"]), key
    assert data["next.success"][-1] and not data["next.success"][:-1].any()
    again = CliRunner().invoke(app, args)
    assert again.exit_code == 2 and "already holds recorded episodes" in again.output


def test_the_evaluation_example_runs_a_random_policy_and_the_expert() -> None:
    sys.path.insert(0, str(ROOT / "docs" / "examples"))
    try:
        import evaluate_gym
    finally:
        sys.path.pop(0)
    rates = evaluate_gym.main(["--episodes", "1", "--time-limit", "40"])
    assert rates["expert"][0] == 1.0 and rates["random"][0] == 0.0
