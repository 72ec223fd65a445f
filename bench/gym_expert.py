"""The Gymnasium environment's expert on held-out episodes, and a random policy. Prints figures; asserts nothing.

Run with ``make bench-gym-expert``. Each episode is drawn by ``pushcli/Push-v0``'s reset from
bench/gym-heldout.yaml (an object of bench/objects/, none shipped or used in tuning; a random start
and a goal 5-30 cm away, turned by up to +-60 deg, where the arm reaches every face), seeded by its
index; the expert (``info["expert_action"]``, the pushing program on the same observations, at the
environment's 10 Hz) is followed until the episode ends: success (the object rests within 1 cm and
5 deg of the goal), a failure of the simulation, or the trial's time limit. The random policy runs
the same episodes with uniform actions. The issue's bar: the expert succeeds on >= 90 % of them.
Episodes run on ``--workers`` processes. ``--results`` writes the tables (``make bench-gym-expert``
writes bench/results/gym-expert.md).
"""

from __future__ import annotations

import argparse
import collections
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SWEEP = ROOT / "bench" / "gym-heldout.yaml"


def episode(args: tuple[int, str]) -> dict[str, Any]:
    """One episode, seeded ``index``, with the expert or a random policy."""
    import pushcli.gym

    index, policy = args
    env = pushcli.gym.PushEnv(vary=SWEEP, expert=policy == "expert")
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


def rows_of(rows: list[dict[str, Any]], policy: str) -> list[list[object]]:
    """Per object and for all: episodes, successes, median final errors, failures of the simulation."""
    mine = [r for r in rows if r["policy"] == policy]
    groups = collections.defaultdict(list)
    for r in mine:
        groups[r["object"]].append(r)
    groups["**all**"] = mine
    out: list[list[object]] = []
    for name, group in sorted(groups.items(), key=lambda kv: (kv[0] == "**all**", kv[0])):
        won = sum(r["success"] for r in group)
        pos = statistics.median(r["position_mm"] for r in group)
        ang = statistics.median(r["angle_deg"] for r in group)
        failures = sum(bool(r["failure"]) for r in group)
        out.append([name, len(group), f"{won} ({100 * won / len(group):.0f} %)", f"{pos:.1f} / {ang:.1f}", failures])
    return out


HEADER = ("object", "episodes", "reached the goal", "median final error (mm / deg)", "simulation failures")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=90)
    parser.add_argument("--random", type=int, default=10, help="episodes of the random policy (the first ones)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--results", type=Path, help="write the tables here (bench/results/gym-expert.md)")
    args = parser.parse_args()

    sys.path.insert(0, str(ROOT / "bench"))
    from tables import Tables

    tables = Tables("gym-expert", "make bench-gym-expert")
    jobs = [(k, "expert") for k in range(args.episodes)] + [(k, "random") for k in range(args.random)]
    rows = []
    with ProcessPoolExecutor(args.workers) as pool:
        for n, row in enumerate(pool.map(episode, jobs), 1):
            rows.append(row)
            if n % 10 == 0:
                print(f"{n} / {len(jobs)} episodes", file=sys.stderr, flush=True)
    expert = [r for r in rows if r["policy"] == "expert"]
    won = sum(r["success"] for r in expert)
    tables.text(
        f"{len(expert)} held-out episodes of `pushcli/Push-v0` drawn from bench/gym-heldout.yaml (seeds 0-"
        f"{len(expert) - 1}; an object of bench/objects/, a random start and goal where the arm reaches every "
        "face), the environment's defaults (360 Hz physics, 10 Hz control), the expert's action taken at every "
        f"step: it reaches the goal on **{won} of {len(expert)} ({100 * won / len(expert):.1f} %)** (bar: >= 90 %)."
    )
    tables.table(HEADER, rows_of(rows, "expert"), "The expert (the pushing program at 10 Hz, on the observations).")
    missed = [r for r in expert if not r["success"]]
    tables.text(
        f"Mean episode {statistics.mean(r['steps'] for r in expert):.0f} env steps "
        f"({statistics.mean(r['sim_s'] for r in expert):.1f} s simulated). Not reached: "
        + (
            "; ".join(
                f"{r['object']} (seed {r['index']}): {r['failure'] or 'ended'} {r['position_mm']:.1f} mm, "
                f"{r['angle_deg']:.1f} deg"
                for r in missed
            )
            or "none"
        )
        + "."
    )
    tables.table(HEADER, rows_of(rows, "random"), f"A random policy (uniform actions), seeds 0-{args.random - 1}.")
    if args.results is not None:
        tables.write(args.results)


if __name__ == "__main__":
    main()
