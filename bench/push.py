"""Push benchmark: random start and goal poses for the paper's three boxes. Prints figures; asserts nothing.

Run with ``make bench-push``. Each trial: an object (ice tea, coffee, cereal, in turn), a start pose
and a goal 5-30 cm away with an orientation change of up to +-60 deg, both where the arm reaches
every face (and on the table), default sensor noise, nominal beliefs unless told otherwise. The
Control issue's bars: >= 95 % within 1 cm and 5 deg, median final error <= 5 mm and <= 2 deg;
with a poke per trial >= 90 %; with a 1.5 cm camera >= 90 % within 2 cm; with beliefs 20 % off
(m_max / f_max and finger friction) >= 90 %.
"""

from __future__ import annotations

import argparse
import collections
import math
import statistics
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
TRIAL = ROOT / "configs" / "trials" / "push-icetea.yaml"
OBJECTS = ("icetea", "coffee", "cereal")
#: Objects kept out of all tuning (bench/objects/, as for exploration).
HELD_OUT = (
    "flat-box",
    "heavy-grippy",
    "irregular-hexagon",
    "light-slippery",
    "long-box",
    "pentagon",
    "small-grippy",
    "square-box",
    "thin-bar",
)


def object_file(name: str) -> Path:
    """A paper object (configs/objects/) or a held-out one (bench/objects/), by name."""
    shipped = ROOT / "configs" / "objects" / f"{name}.yaml"
    return shipped if shipped.exists() else ROOT / "bench" / "objects" / f"{name}.yaml"


def sample(n: int, seed: int, objects: tuple[str, ...] = OBJECTS) -> list[dict[str, Any]]:
    """``n`` trials: object, start, goal; the same for the same seed."""
    from pushcli.config import load_object, load_trial
    from pushcli.model.arm import faces_reachable, fingertip

    rng = np.random.default_rng(seed)
    base = load_trial(TRIAL)
    arm, radius = base.robot.arm.geometry, base.robot.finger.radius
    home = fingertip(arm, np.asarray(base.robot.arm.home))
    shapes = {o: load_object(object_file(o)).shape for o in objects}
    trials: list[dict[str, Any]] = []
    while len(trials) < n:
        obj = objects[len(trials) % len(objects)]
        shape = shapes[obj]
        start = np.array([rng.uniform(0.40, 0.80), rng.uniform(-0.30, 0.30), rng.uniform(-math.pi, math.pi)])
        distance, heading = rng.uniform(0.05, 0.30), rng.uniform(-math.pi, math.pi)
        turn = rng.uniform(-math.radians(60.0), math.radians(60.0))
        goal = start + np.array([distance * math.cos(heading), distance * math.sin(heading), turn])
        goal[2] = (goal[2] + math.pi) % (2.0 * math.pi) - math.pi
        if clear_of(shape, start, home, radius) and all(
            on_table(shape, pose, base) and faces_reachable(arm, shape, pose, radius) for pose in (start, goal)
        ):
            trials.append({"id": len(trials), "object": obj, "start": start.tolist(), "goal": goal.tolist()})
    return trials


def clear_of(shape: Any, pose: np.ndarray, point: np.ndarray, radius: float) -> bool:
    """The footprint at ``pose`` keeps clear of a fingertip at ``point`` (where the finger starts)."""
    from pushcli.model.se2 import invert, transform_points

    gap = float(shape.closest_boundary_point(transform_points(invert(pose), point)).distance)
    return gap >= radius + 0.002


def on_table(shape: Any, pose: np.ndarray, trial: Any) -> bool:
    """The footprint at ``pose`` lies on the trial's table."""
    from pushcli.model.se2 import transform_points

    corners = transform_points(pose, shape.vertices)
    return bool(np.all((corners >= np.asarray(trial.table.min)) & (corners <= np.asarray(trial.table.max))))


def one(job: tuple[dict[str, Any], tuple[str, ...], int]) -> dict[str, Any]:
    from pushcli.config import load_trial, parse_override
    from pushcli.runner.push import push

    spec, extra, seed = job
    overrides = [
        f"object={object_file(spec['object'])}",
        "start=[{:.5f}, {:.5f}, {:.5f}]".format(*spec["start"]),
        "goal=[{:.5f}, {:.5f}, {:.5f}]".format(*spec["goal"]),
        "time_limit=120",
        *extra,
    ]
    with tempfile.TemporaryDirectory() as folder:
        try:
            trial = load_trial(TRIAL, [parse_override(o) for o in overrides])
            summary = push(trial, Path(folder) / "run.mcap", seed)
        except Exception as exc:  # a benchmark reports, it does not stop
            return {**spec, "error": f"{type(exc).__name__}: {exc}"}
    m = summary["metrics"]
    return {
        **spec,
        "success": summary["success"],
        "position": m["final_position_error_m"],
        "angle": m["final_angle_error_rad"],
        "time_to_goal": m["time_to_goal_s"],
        "approaches": summary["approaches"],
        "stop": summary["stop_reason"],
        "pushes": summary["pushes"],
        "sim": summary["sim_time_s"],
        "wall": summary["wall_time_s"],
    }


def poke_overrides(spec: dict[str, Any], rng: np.random.Generator) -> tuple[str, ...]:
    """One random poke (Fig. 11d): a sideways impulse at a random time in the first part of the push."""
    when = rng.uniform(6.0, 14.0)
    angle = rng.uniform(-math.pi, math.pi)
    size = rng.uniform(0.02, 0.06)  # N s: 5-15 cm/s on a 0.4 kg box
    point = rng.uniform(-0.02, 0.02, size=2)
    return (
        f"perturbations=[{{time: {when:.3f}, impulse: [{size * math.cos(angle):.4f}, {size * math.sin(angle):.4f}], "
        f"point: [{point[0]:.4f}, {point[1]:.4f}]}}]",
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0, help="sampling seed (the trial's noise seed is its id)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--poke", action="store_true", help="one random poke per trial")
    parser.add_argument("--held-out", action="store_true", help="the 9 held-out objects of bench/objects/")
    parser.add_argument("--camera-noise", type=float, default=None, help="camera position noise (m), e.g. 0.015")
    parser.add_argument(
        "--belief-error", type=float, default=0.0, help="beliefs this share off (m_max/f_max, finger friction)"
    )
    parser.add_argument("--set", action="append", default=[], help="extra trial override")
    parser.add_argument("--show", type=int, default=10, help="misses to list")
    args = parser.parse_args()
    trials = sample(args.trials, args.seed, HELD_OUT if args.held_out else OBJECTS)
    rng = np.random.default_rng(args.seed + 1)
    jobs = []
    for spec in trials:
        extra = list(args.set)
        if args.poke:
            extra += poke_overrides(spec, rng)
        if args.camera_noise is not None:
            extra.append(f"robot.sensors.camera.position_noise={args.camera_noise}")
        if args.belief_error:
            extra += belief_overrides(spec["object"], args.belief_error, rng)
        jobs.append((spec, tuple(extra), spec["id"]))
    started = time.perf_counter()
    rows = []
    with ProcessPoolExecutor(args.workers) as pool:
        for i, row in enumerate(pool.map(one, jobs), 1):
            rows.append(row)
            print(f"\r{i}/{len(jobs)} trials", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    report(rows, time.perf_counter() - started, args)


def belief_overrides(obj: str, share: float, rng: np.random.Generator) -> tuple[str, ...]:
    """Beliefs ``share`` off, each up or down at random: m_max / f_max, finger friction."""
    from pushcli.config import load_object

    finger = load_object(object_file(obj)).finger
    s1, s2 = rng.choice([-1.0, 1.0], size=2)
    fs, fk = finger.static * (1 + s2 * share), finger.kinetic * (1 + s2 * share)
    return (f"belief={{finger_static: {fs:.4f}, finger_kinetic: {fk:.4f}, m_max_scale: {1 + s1 * share:.3f}}}",)


def report(rows: list[dict[str, Any]], elapsed: float, args: argparse.Namespace) -> None:
    done = [r for r in rows if "error" not in r]
    errors = [r for r in rows if "error" in r]
    limit = (0.02, math.radians(5.0)) if args.camera_noise and args.camera_noise >= 0.01 else (0.01, math.radians(5.0))
    within = [r for r in done if r["position"] <= limit[0] and r["angle"] <= limit[1]]
    print(f"{len(rows)} trials in {elapsed:.0f} s ({args.workers} workers); {len(errors)} errors")
    print(
        f"within {1000 * limit[0]:.0f} mm and 5 deg: {len(within)} of {len(rows)} "
        f"({100 * len(within) / len(rows):.1f} %)"
    )
    if done:
        pos = [r["position"] for r in done]
        ang = [math.degrees(r["angle"]) for r in done]
        print(
            f"final error: median {1000 * statistics.median(pos):.1f} mm, {statistics.median(ang):.2f} deg; "
            f"90th percentile {1000 * float(np.percentile(pos, 90)):.1f} mm, {float(np.percentile(ang, 90)):.2f} deg"
        )
        for obj in dict.fromkeys(r["object"] for r in rows):
            mine = [r for r in done if r["object"] == obj]
            ok = sum(1 for r in mine if r in within)
            if mine:
                print(
                    f"  {obj:7} {ok}/{len(mine)} within; "
                    f"median {1000 * statistics.median(r['position'] for r in mine):.1f} mm"
                )
        reached = [r["time_to_goal"] for r in done if r["time_to_goal"] is not None]
        if reached:
            print(
                f"time to goal (s): median {statistics.median(reached):.1f}, 90th percentile "
                f"{float(np.percentile(reached, 90)):.1f}, max {max(reached):.1f} "
                f"({len(reached)} reached by the robot's estimate)"
            )
        approaches = collections.Counter(r["approaches"] for r in done)
        print("approaches per trial: " + ", ".join(f"{k}: {v}" for k, v in sorted(approaches.items())))
        ends = collections.Counter(p for r in done for p in r["pushes"])
        print("how pushes ended: " + "; ".join(f"{k} {v}" for k, v in ends.most_common()))
        rate = sum(r["sim"] for r in done) / sum(r["wall"] for r in done)
        print(f"real-time factor (sim / wall, all trials): {rate:.1f}x")
    misses = [r for r in done if r not in within]
    for r in misses[: args.show]:
        print(
            f"  miss {r['id']:3} {r['object']:7} {1000 * r['position']:.1f} mm {math.degrees(r['angle']):.1f} deg; "
            f"{r['approaches']} approaches; {r['stop']}"
        )
    for r in errors[: args.show]:
        print(f"  error {r['id']:3} {r['object']:7} {r['error']}")


if __name__ == "__main__":
    main()
