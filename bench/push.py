"""Push benchmark: random start and goal poses for the paper's three boxes. Prints figures; asserts nothing.

Run with ``make bench-push``. Each trial: an object (ice tea, coffee, cereal, in turn), a start pose
and a goal 5-30 cm away with an orientation change of up to +-60 deg, both where the arm reaches
every face (and on the table), default sensor noise, nominal beliefs unless told otherwise. The
Control issue's bars: >= 95 % within 1 cm and 5 deg, median final error <= 5 mm and <= 2 deg;
with a poke per trial >= 90 %; with a 1.5 cm camera >= 90 % within 2 cm; with beliefs 20 % off
(m_max / f_max and finger friction) >= 90 %.

``--conditions all`` runs README's six conditions (nominal, a poke, a 1.5 cm camera, beliefs 20 % off,
the held-out objects, the held-out goals of ``--seed 1``) in one pool, a row each; ``make bench-push``
does, and writes bench/results/push.md. A smaller run writes it only with ``--results PATH``.
"""

from __future__ import annotations

import argparse
import collections
import math
import statistics
import sys
import tempfile
import time
from collections.abc import Sequence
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
#: README's conditions: name, the row's label, and the options that make it (as on the command line).
CONDITIONS: dict[str, tuple[str, dict[str, Any]]] = {
    "nominal": ("nominal", {}),
    "poke": ("one random poke per trial (`--poke`: 0.02-0.06 N s sideways, at 6-14 s)", {"poke": True}),
    "camera": ("camera at the paper's precision (`--camera-noise 0.015`: 1.5 cm)", {"camera_noise": 0.015}),
    "belief": (
        "beliefs 20 % off in `m_max / f_max` and finger friction (`--belief-error 0.2`, each up or down at random)",
        {"belief_error": 0.2},
    ),
    "held-out": (
        "held-out objects (`--held-out`: the 9 of `bench/objects/`, 0.1-2 kg, friction 0.15-0.9, two polygons)",
        {"held_out": True, "trials": 90},
    ),
    "goals": ("held-out goals (`--seed 1`: another 200 starts and goals, not looked at while tuning)", {"seed": 1}),
}
TRIALS = 200  # per condition (held-out objects: 90, ten per object)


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
            summary = push(trial, Path(folder) / "run.mcap", seed).to_json()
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


def jobs_of(opts: argparse.Namespace) -> list[tuple[dict[str, Any], tuple[str, ...], int]]:
    """One condition's trials, each with its overrides and its noise seed (its id)."""
    trials = sample(opts.trials, opts.seed, HELD_OUT if opts.held_out else OBJECTS)
    rng = np.random.default_rng(opts.seed + 1)
    jobs = []
    for spec in trials:
        extra = list(opts.set)
        if opts.poke:
            extra += poke_overrides(spec, rng)
        if opts.camera_noise is not None:
            extra.append(f"robot.sensors.camera.position_noise={opts.camera_noise}")
        if opts.belief_error:
            extra += belief_overrides(spec["object"], opts.belief_error, rng)
        jobs.append((spec, tuple(extra), spec["id"]))
    return jobs


def conditions(args: argparse.Namespace) -> list[tuple[str, argparse.Namespace]]:
    """The conditions to run: README's named ones (``--conditions``), or the one the options say."""
    if args.conditions is None:
        flags = ["--poke"] if args.poke else []
        flags += ["--held-out"] if args.held_out else []
        flags += [f"--seed {args.seed}"] if args.seed else []
        flags += [f"--camera-noise {args.camera_noise:g}"] if args.camera_noise is not None else []
        flags += [f"--belief-error {args.belief_error:g}"] if args.belief_error else []
        flags += [f"--set {s}" for s in args.set]
        return [(" ".join(flags) or "nominal", args)]
    names = list(CONDITIONS) if args.conditions == "all" else args.conditions.split(",")
    unknown = [n for n in names if n not in CONDITIONS]
    if unknown:
        sys.exit(f"--conditions: unknown {', '.join(unknown)} (known: all, {', '.join(CONDITIONS)})")
    out = []
    for name in names:
        label, options = CONDITIONS[name]
        opts = {"trials": TRIALS, "seed": 0, "poke": False, "held_out": False, "camera_noise": None}
        opts |= {"belief_error": 0.0, "set": args.set, "workers": args.workers, **options}
        if args.trials is not None:
            opts["trials"] = min(opts["trials"], args.trials)
        out.append((label, argparse.Namespace(**opts)))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--conditions", default=None, help=f"all, or some of {','.join(CONDITIONS)}")
    parser.add_argument("--trials", type=int, default=None, help=f"trials (default {TRIALS}; with --conditions a cap)")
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
    parser.add_argument("--results", type=Path, default=None, help="results file (default bench/results/push.md)")
    args = parser.parse_args()
    own = args.poke or args.held_out or args.camera_noise is not None or args.belief_error or args.seed
    if args.conditions is not None and own:
        sys.exit("--conditions sets each condition's options: no --poke, --held-out, --camera-noise, ... with it")
    if args.conditions is None and args.trials is None:
        args.trials = TRIALS
    runs = conditions(args)
    full = args.conditions == "all" and args.trials is None and not args.set
    from tables import Tables  # here, not at the top: tests load this file for sample() alone

    tables = Tables("push", "make bench-push" if full else "python bench/push.py " + " ".join(sys.argv[1:]))
    every = [(label, job) for label, opts in runs for job in jobs_of(opts)]
    started = time.perf_counter()
    rows: dict[str, list[dict[str, Any]]] = {label: [] for label, _ in runs}
    with ProcessPoolExecutor(args.workers) as pool:
        for i, row in enumerate(pool.map(one, [job for _, job in every]), 1):
            rows[every[i - 1][0]].append(row)
            print(f"\r{i}/{len(every)} trials", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    elapsed = time.perf_counter() - started
    for label, opts in runs:
        print(f"\n{label}:")
        report(rows[label], opts, args.show)
    print(f"\n{len(every)} trials in {elapsed:.0f} s ({args.workers} workers)")
    if full or args.results is not None:
        write(tables, runs, rows, args.results)


def belief_overrides(obj: str, share: float, rng: np.random.Generator) -> tuple[str, ...]:
    """Beliefs ``share`` off, each up or down at random: m_max / f_max, finger friction."""
    from pushcli.config import load_object

    finger = load_object(object_file(obj)).finger
    s1, s2 = rng.choice([-1.0, 1.0], size=2)
    fs, fk = finger.static * (1 + s2 * share), finger.kinetic * (1 + s2 * share)
    return (f"belief={{finger_static: {fs:.4f}, finger_kinetic: {fk:.4f}, m_max_scale: {1 + s1 * share:.3f}}}",)


def limit_of(opts: argparse.Namespace) -> tuple[float, float]:
    """Success: within 1 cm and 5 deg (2 cm with a camera of 1 cm noise or more)."""
    wide = opts.camera_noise is not None and opts.camera_noise >= 0.01
    return (0.02 if wide else 0.01), math.radians(5.0)


def is_within(r: dict[str, Any], limit: tuple[float, float]) -> bool:
    return "error" not in r and r["position"] <= limit[0] and r["angle"] <= limit[1]


def report(rows: list[dict[str, Any]], opts: argparse.Namespace, show: int) -> None:
    """One condition's figures, on stdout: the summary, per object, how pushes ended, the misses."""
    done = [r for r in rows if "error" not in r]
    errors = [r for r in rows if "error" in r]
    limit = limit_of(opts)
    within = [r for r in done if is_within(r, limit)]
    print(f"{len(rows)} trials; {len(errors)} errors")
    share = 100 * len(within) / len(rows)
    print(f"within {1000 * limit[0]:.0f} mm and 5 deg: {len(within)} of {len(rows)} ({share:.1f} %)")
    if done:
        print("final error: median {} / 90th percentile {}".format(*errors_of(done)))
        for obj in dict.fromkeys(r["object"] for r in rows):
            mine = [r for r in done if r["object"] == obj]
            ok = sum(1 for r in mine if is_within(r, limit))
            if mine:
                median = 1000 * statistics.median(r["position"] for r in mine)
                print(f"  {obj:17} {ok}/{len(mine)} within; median {median:.1f} mm")
        print(f"time to goal (s), median / 90th / max: {time_of(done)}")
        approaches = collections.Counter(r["approaches"] for r in done)
        print("approaches per trial: " + ", ".join(f"{k}: {v}" for k, v in sorted(approaches.items())))
        print(f"how pushes ended: {ends_of(done)}")
        rate = sum(r["sim"] for r in done) / sum(r["wall"] for r in done)
        print(f"real-time factor (sim / wall, all trials): {rate:.1f}x")
    for r in [r for r in done if r not in within][:show]:
        print(
            f"  miss {r['id']:3} {r['object']:7} {1000 * r['position']:.1f} mm {math.degrees(r['angle']):.1f} deg; "
            f"{r['approaches']} approaches; {r['stop']}"
        )
    for r in errors[:show]:
        print(f"  error {r['id']:3} {r['object']:7} {r['error']}")


def errors_of(done: list[dict[str, Any]]) -> tuple[str, str]:
    """The final error's median and 90th percentile, position and angle."""
    pos = [r["position"] for r in done]
    ang = [math.degrees(r["angle"]) for r in done]
    median = f"{1000 * statistics.median(pos):.1f} mm, {statistics.median(ang):.2f} deg"
    p90 = f"{1000 * float(np.percentile(pos, 90)):.1f} mm, {float(np.percentile(ang, 90)):.2f} deg"
    return median, p90


def time_of(done: list[dict[str, Any]]) -> str:
    """Time to goal (by the robot's estimate): median / 90th percentile / max, and how many reached it."""
    reached = [r["time_to_goal"] for r in done if r["time_to_goal"] is not None]
    if not reached:
        return "-"
    text = f"{statistics.median(reached):.1f} / {float(np.percentile(reached, 90)):.1f} / {max(reached):.1f} s"
    return text if len(reached) == len(done) else f"{text} ({len(reached)} reached)"


def ends_of(done: list[dict[str, Any]]) -> str:
    return "; ".join(f"{k} {v}" for k, v in collections.Counter(p for r in done for p in r["pushes"]).most_common())


def write(
    tables: Any,
    runs: Sequence[tuple[str, argparse.Namespace]],
    rows: dict[str, list[dict[str, Any]]],
    path: Path | None,
) -> None:
    """The results file: the conditions' outcomes, then how each condition's trials got there."""
    outcome, course = [], []
    for label, opts in runs:
        mine = rows[label]
        done = [r for r in mine if "error" not in r]
        limit = limit_of(opts)
        inside = f"{sum(is_within(r, limit) for r in mine)} of {len(mine)}"
        inside += f" within {100 * limit[0]:.0f} cm" if limit[0] != 0.01 else ""
        outcome.append([label, inside, *(errors_of(done) if done else ("-", "-")), time_of(done)])
        approaches = collections.Counter(min(r["approaches"], 3) for r in done)
        spread = " / ".join(str(approaches.get(n, 0)) for n in (1, 2, 3))
        failed = len(mine) - len(done)
        course.append([label.split(" (")[0], spread, ends_of(done), failed])
    title = (
        "Random trials over the three paper boxes (or the held-out objects), start and goal where the arm reaches "
        "every face, 5-30 cm apart, orientation change up to +-60 deg, default sensor noise, nominal beliefs unless "
        "said; a trial's noise seed is its number:"
    )
    header = (
        "condition",
        "within 1 cm and 5 deg",
        "median final error",
        "90th percentile",
        "time to goal median / 90th / max",
    )
    tables.table(header, outcome, title)
    header2 = ("condition", "approaches: 1 / 2 / 3 or more", "how pushes ended (pushes)", "trials that raised an error")
    tables.table(header2, course, "How the trials got there:")
    misses = [
        [
            label.split(" (")[0],
            r["id"],
            r["object"],
            f"{1000 * r['position']:.1f} mm, {math.degrees(r['angle']):.1f} deg",
            r["stop"],
        ]
        for label, opts in runs
        for r in rows[label]
        if "error" not in r and not is_within(r, limit_of(opts))
    ]
    if misses:
        tables.table(("condition", "trial", "object", "final error", "stop"), misses, "The trials that missed:")
    tables.write(path)


if __name__ == "__main__":
    main()
