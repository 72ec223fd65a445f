"""Evaluate a random policy and the expert in pushcli's Gymnasium environment (docs/gym.md).

    python docs/examples/evaluate_gym.py --episodes 20
    python docs/examples/evaluate_gym.py --episodes 90 --vary bench/gym-heldout.yaml

Each policy runs ``--episodes`` episodes, seeded ``--seed``, ``--seed + 1``, ...; an episode ends at
success (the object rests within 1 cm and 5 deg of the goal), at a failure of the simulation, or at
the trial's time limit. Prints each policy's success rate and mean return. The expert is the paper's
pushing program acting on the same observations (``info["expert_action"]``); the random policy draws
uniform actions from the action space.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

import pushcli.gym  # noqa: F401  (registers pushcli/Push-v0)

Policy = Callable[[dict[str, np.ndarray], dict[str, Any]], np.ndarray]


def evaluate(env: gym.Env, policy: Policy, episodes: int, seed: int) -> tuple[float, float]:
    """Success rate and mean return of ``policy`` over ``episodes`` episodes."""
    successes, returns = 0, []
    for k in range(episodes):
        obs, info = env.reset(seed=seed + k)
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, info = env.step(policy(obs, info))
            total += float(reward)
            done = terminated or truncated
        successes += bool(info["is_success"])
        returns.append(total)
    return successes / episodes, float(np.mean(returns))


def main(argv: list[str] | None = None) -> dict[str, tuple[float, float]]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trial", help="a push trial (default: the shipped ice tea push)")
    parser.add_argument("--vary", help="a sweep file drawn at every reset (domain randomisation)")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--time-limit", type=float, help="s of simulated time per episode (default: the trial's)")
    args = parser.parse_args(argv)
    overrides = {} if args.time_limit is None else {"time_limit": args.time_limit}
    options: dict[str, Any] = {"trial": args.trial, "vary": args.vary, "overrides": overrides}

    rates = {}
    with gym.make("pushcli/Push-v0", **options) as env:
        env.action_space.seed(args.seed)
        rates["random"] = evaluate(env, lambda obs, info: env.action_space.sample(), args.episodes, args.seed)
    with gym.make("pushcli/Push-v0", expert=True, **options) as env:
        rates["expert"] = evaluate(env, lambda obs, info: info["expert_action"], args.episodes, args.seed)
    for name, (rate, mean_return) in rates.items():
        print(f"{name:>6}: success {100 * rate:5.1f} % of {args.episodes} episodes, mean return {mean_return:8.2f}")
    return rates


if __name__ == "__main__":
    main()
