"""The Push-T peer (gym-pusht): its speed, measured the way pushcli's is. Prints one JSON object.

Runs in the peer's own virtualenv (``make bench`` makes ``.venv-pusht``: gym-pusht pins pymunk 6,
pushcli needs 7), never imported by pushcli. One round: ``reset`` with a seed, then ``steps``
environment steps with actions drawn from a seeded ``numpy.random.Generator`` inside the action
space; the environment steps pymunk ``1 / (dt control_hz)`` times per step (10 at its 100 Hz and
10 Hz), with no table friction, sensors or log. The figures are the best of ``--rounds``.
"""

from __future__ import annotations

import argparse
import json
import time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000, help="environment steps per round")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()

    import gym_pusht  # noqa: F401  (registers the environment)
    import gymnasium as gym
    import numpy as np

    env = gym.make("gym_pusht/PushT-v0", obs_type="state")
    inner = env.unwrapped
    substeps = int(1 / (inner.dt * inner.control_hz))
    low, high = env.action_space.low, env.action_space.high
    best = float("inf")
    for r in range(args.rounds):
        rng = np.random.default_rng(r)
        env.reset(seed=r)
        actions = rng.uniform(low, high, size=(args.steps, len(low)))
        start = time.perf_counter()
        for action in actions:
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset(seed=r)
        best = min(best, time.perf_counter() - start)
    simulated = args.steps / inner.control_hz
    print(
        json.dumps(
            {
                "peer": "gym-pusht PushT-v0",
                "steps": args.steps,
                "physics_steps": args.steps * substeps,
                "simulated_s": simulated,
                "wall_s": best,
                "realtime_factor": simulated / best,
                "physics_steps_per_s": args.steps * substeps / best,
            }
        )
    )


if __name__ == "__main__":
    main()
