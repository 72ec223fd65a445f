"""The Gymnasium environment's expert on held-out episodes, and a random policy. Prints figures; asserts nothing.

Run with ``make bench-gym-expert``. Each episode is drawn by ``pushcli/Push-v0``'s reset from
bench/gym-heldout.yaml (an object of bench/objects/, none shipped or used in tuning; a random start
and a goal 5-30 cm away, turned by up to +-60 deg, where the arm reaches every face), seeded by its
index; the expert (``info["expert_action"]``, the pushing program on the same observations, at the
environment's 10 Hz) is followed until the episode ends: success (the object rests within 1 cm and
5 deg of the goal), a failure of the simulation, or the trial's time limit. The random policy runs
the same episodes with uniform actions. The issue's bar: the expert succeeds on >= 90 % of them.
Episodes run on ``--workers`` processes; each figure is from this run. ``--results`` writes the
table to a file (``make bench-gym-expert`` writes bench/results/gym-expert.md).
"""

from __future__ import annotations

import argparse
import collections
import os
import statistics
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SWEEP = ROOT / "bench" / "gym-heldout.yaml"


def episode(args: tuple[int, str, float | None]) -> dict[str, Any]:
    """One episode, seeded ``index``, with the expert or a random policy."""
    import pushcli.gym

    index, policy, physics_rate = args
    kwargs: dict[str, Any] = {} if physics_rate is None else {"physics_rate": physics_rate}
    env = pushcli.gym.PushEnv(vary=SWEEP, expert=policy == "expert", **kwargs)
    _, info = env.reset(seed=index)
    env.action_space.seed(index)
    trial = env.episode_trial
    steps, total, done = 0, 0.0, False
    started = time.perf_counter()
    while not done:
        action = info["expert_action"] if policy == "expert" else env.action_space.sample()
        _, reward, terminated, truncated, info = env.step(action)
        steps, total, done = steps + 1, total + float(reward), terminated or truncated
    wall = time.perf_counter() - started
    env.close()
    return {
        "index": index,
        "policy": policy,
        "object": trial.object.name,
        "success": bool(info["is_success"]),
        "failure": info.get("failure", ""),
        "position_mm": 1000.0 * info["position_error"],
        "angle_deg": float(np.degrees(info["angle_error"])),
        "steps": steps,
        "sim_s": info["time"],
        "wall_s": wall,
        "return": total,
    }


def table(rows: list[dict[str, Any]], policy: str) -> list[str]:
    mine = [r for r in rows if r["policy"] == policy]
    by_object = collections.defaultdict(list)
    for r in mine:
        by_object[r["object"]].append(r)
    lines = ["| object | episodes | success | median final error (mm / deg) | failures |", "|---|---|---|---|---|"]
    for name in sorted(by_object):
        group = by_object[name]
        won = sum(r["success"] for r in group)
        failures = sum(bool(r["failure"]) for r in group)
        pos = statistics.median(r["position_mm"] for r in group)
        ang = statistics.median(r["angle_deg"] for r in group)
        lines.append(f"| {name} | {len(group)} | {won} | {pos:.1f} / {ang:.1f} | {failures} |")
    won = sum(r["success"] for r in mine)
    pos = statistics.median(r["position_mm"] for r in mine)
    ang = statistics.median(r["angle_deg"] for r in mine)
    failures = sum(bool(r["failure"]) for r in mine)
    lines.append(
        f"| **all** | {len(mine)} | **{won} ({100 * won / len(mine):.1f} %)** | {pos:.1f} / {ang:.1f} | {failures} |"
    )
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=90)
    parser.add_argument("--random", type=int, default=20, help="episodes of the random policy (the first ones)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--physics-rate", type=float, help="Hz (default: the environment's)")
    parser.add_argument("--results", type=Path, help="write the tables (markdown) here")
    args = parser.parse_args()

    jobs = [(k, "expert", args.physics_rate) for k in range(args.episodes)]
    jobs += [(k, "random", args.physics_rate) for k in range(args.random)]
    started = time.perf_counter()
    rows = []
    with ProcessPoolExecutor(args.workers) as pool:
        for n, row in enumerate(pool.map(episode, jobs), 1):
            rows.append(row)
            if n % 10 == 0:
                print(f"{n} / {len(jobs)} episodes", file=sys.stderr, flush=True)
    wall = time.perf_counter() - started
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout
    expert = [r for r in rows if r["policy"] == "expert"]
    out = [
        "# The Gymnasium environment's expert on held-out episodes",
        "",
        f"`make bench-gym-expert` (bench/gym_expert.py) at commit {commit.strip()}, {len(expert)} expert and "
        f"{args.random} random-policy episodes drawn from bench/gym-heldout.yaml, physics "
        f"{args.physics_rate or 'default'} Hz, {wall / 60:.1f} min on {args.workers} workers "
        f"(load average {os.getloadavg()[0]:.2f} at the end).",
        "",
        "## The expert (the pushing program at 10 Hz, on the observations)",
        "",
        *table(rows, "expert"),
        "",
        f"Mean episode: {statistics.mean(r['steps'] for r in expert):.0f} env steps, "
        f"{statistics.mean(r['sim_s'] for r in expert):.1f} s simulated. Failures: "
        + ("; ".join(f"{r['object']} #{r['index']}: {r['failure']}" for r in expert if r["failure"]) or "none")
        + ". Not reached: "
        + (
            ", ".join(
                f"{r['object']} #{r['index']} ({r['position_mm']:.1f} mm, {r['angle_deg']:.1f} deg)"
                for r in expert
                if not r["success"]
            )
            or "none"
        )
        + ".",
        "",
        "## A random policy (uniform actions), the same first episodes",
        "",
        *table(rows, "random"),
        "",
    ]
    text = "\n".join(out)
    print(text)
    if args.results is not None:
        args.results.write_text(text, encoding="utf-8")


if __name__ == "__main__":
    main()
