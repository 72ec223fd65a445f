"""Exploration accuracy and speed: the Exploration issue's figures.

    .venv/bin/python bench/explore.py [--seeds N] [--first-seed K] [--workers N] [--noise] [--objects PATH...]

For each object (the paper's three, the MIT hexagon and the evaluation objects in bench/objects/)
and each seed, run ``explore`` (10 repetitions, default sensor noise) and report the relative error
of every estimate against the simulator's truth, with the simulated and wall time, how often each
error lies within 2 of its reported standard errors, and how many repetitions were tried again.
Seeds 0-4 are the ones ``SYSTEMATIC`` (pushcli/robot/estimators.py, the estimators' own bias) was
measured on: their table shows that measurement (each object's mean error, and the root mean square
over the objects) beside the constants; the accuracy and coverage figures are those of the seeds
from 5 on, apart from it. ``--noise`` adds the table of error against fingertip force noise
(0.01-0.1 N, the paper objects, the seeds from 5 on). Bars: mass and table friction <= 2 %, finger
friction <= 3 %, <= 60 s simulated, <= 5 s wall per object.

``make bench-explore`` (seeds 0-9, ``--noise``) writes bench/results/explore.md; a smaller run
writes it only with ``--results PATH``.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from tables import Tables

ROOT = Path(__file__).resolve().parents[1]
TRIAL = ROOT / "configs" / "trials" / "explore-icetea.yaml"
PAPER = [ROOT / "configs" / "objects" / f"{name}.yaml" for name in ("icetea", "coffee", "cereal", "mcube-hex")]
KEYS = ("mass", "table_static", "table_kinetic", "finger_static", "finger_kinetic")
BARS = {"mass": 0.02, "table_static": 0.02, "table_kinetic": 0.02, "finger_static": 0.03, "finger_kinetic": 0.03}
SHORT = {
    "mass": "mass",
    "table_static": "tab s",
    "table_kinetic": "tab k",
    "finger_static": "fin s",
    "finger_kinetic": "fin k",
}
NAMES = {
    "mass": "mass",
    "table_static": "table mu static",
    "table_kinetic": "table mu kinetic",
    "finger_static": "finger mu static",
    "finger_kinetic": "finger mu kinetic",
}
#: The seeds robot/estimators.py's SYSTEMATIC was measured on (its docstring: 5 seeds).
CALIBRATION = range(5)
#: make bench-explore's run: seeds 0-9 with the force-noise table, every object.
FULL_SEEDS = 10
NOISES = (0.01, 0.02, 0.05, 0.1)


def run_one(job: tuple[Path, int, float | None]) -> dict[str, Any]:
    """One exploration; its errors, times and failure (runs in a worker process)."""
    from pushcli.config import load_trial, parse_override
    from pushcli.runner.explore import explore

    obj, seed, noise = job
    overrides = [f"object={obj}", f"seed={seed}"]
    if noise is not None:
        overrides.append(f"robot.sensors.fingertip.force_noise={noise}")
    trial = load_trial(TRIAL, [parse_override(o) for o in overrides])
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        summary = explore(trial, Path(folder) / "run.mcap", seed).to_json()
        wall = time.perf_counter() - started
    estimates, truth = summary["estimates"], summary["truth"]
    errors = {k: estimates[k]["value"] / truth[k] - 1.0 for k in KEYS if k in estimates}
    stds = {k: estimates[k]["std"] / truth[k] for k in KEYS if k in estimates}  # relative standard errors
    failure = summary.get("failure")
    return {
        "object": trial.object.name,
        "seed": seed,
        "noise": noise,
        "truth": truth,
        "errors": errors,
        "stds": stds,
        "retried": len(summary.get("retried", [])),
        "sim": summary["sim_time_s"],
        "wall": wall,
        "failure": None if failure is None else f"{failure['action']}: {failure['reason']}",
    }


def pct(value: float) -> str:
    return f"{100 * value:+.2f}"


def seed_range(seeds: Sequence[int]) -> str:
    """Seeds as a reader writes them: ``5-9``, or ``0, 2``."""
    ordered = sorted(set(seeds))
    if len(ordered) > 2 and ordered == list(range(ordered[0], ordered[-1] + 1)):
        return f"{ordered[0]}-{ordered[-1]}"
    return ", ".join(str(s) for s in ordered)


def seeds_of(seeds: Sequence[int]) -> str:
    """``seed 5`` or ``seeds 5-9``."""
    return ("seed " if len(set(seeds)) == 1 else "seeds ") + seed_range(seeds)


def within_bars(r: dict[str, Any]) -> bool:
    return all(abs(r["errors"][k]) <= BARS[k] for k in KEYS) and r["sim"] <= 60.0


def print_runs(results: list[dict[str, Any]]) -> None:
    """Every run's errors, on stdout only (the results file keeps the summaries)."""
    print(f"{'object':<18} {'seed':>4} " + " ".join(f"{SHORT[k]:>7}" for k in KEYS) + "   sim s  wall s  within bars")
    for r in results:
        if r["failure"]:
            print(f"{r['object']:<18} {r['seed']:>4}  failed: {r['failure']}")
            continue
        cells = " ".join(f"{pct(r['errors'][k]):>7}" for k in KEYS)
        ok = "yes" if within_bars(r) else "NO"
        print(f"{r['object']:<18} {r['seed']:>4} {cells}  {r['sim']:6.1f}  {r['wall']:6.2f}  {ok}")


def accuracy(tables: Tables, results: list[dict[str, Any]]) -> None:
    """Errors (mean +- std), the share within each bar, the median standard error; runs, failures, times."""
    done = [r for r in results if not r["failure"]]
    objects = list(dict.fromkeys(r["object"] for r in results))
    seeds = seeds_of([r["seed"] for r in results])
    rows = []
    for k in KEYS:
        e = np.array([r["errors"][k] for r in done])
        median_std = 100 * float(np.median([r["stds"][k] for r in done]))
        share = 100 * float(np.mean(np.abs(e) <= BARS[k]))
        rows.append(
            [
                NAMES[k],
                f"{100 * e.mean():+.2f} +- {100 * e.std():.2f}",
                f"{share:.0f} % (bar {100 * BARS[k]:.0f} %)",
                f"{median_std:.2f}",
            ]
        )
    title = (
        f"Accuracy: {len(objects)} objects, {seeds}: {len(done)} of {len(results)} runs finish, "
        f"{sum(within_bars(r) for r in done)} within every bar; over those that finish:"
    )
    tables.table(("parameter", "error % (mean +- std)", "within the bar", "median standard error %"), rows, title)
    retried = [r["retried"] for r in results]
    sims, walls = [r["sim"] for r in done], [r["wall"] for r in done]
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    tables.text(
        f"Repetitions tried again: {sum(retried)} in {sum(1 for n in retried if n)} of {len(retried)} runs. "
        f"Simulated time per object: median {np.median(sims):.1f} s, max {max(sims):.1f} s (bar 60 s). "
        f"Wall time per object (the log included; machine load {load} at the end): median "
        f"{np.median(walls):.2f} s, max {max(walls):.2f} s (bar 5 s)."
    )


def failures(tables: Tables, results: list[dict[str, Any]]) -> None:
    """The runs that did not finish, by object and action, with the reason of the first."""
    failed: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in results:
        if r["failure"]:
            failed.setdefault((r["object"], r["failure"].split(":", 1)[0]), []).append(r)
    if not failed:
        tables.text("Every run finished.")
        return
    rows = [
        [obj, seed_range([r["seed"] for r in runs]), action, runs[0]["failure"].split(": ", 1)[1]]
        for (obj, action), runs in failed.items()
    ]
    tables.table(
        ("object", "seeds", "action", "reason (the first run's)"),
        rows,
        "Runs that did not finish:",
    )


def truth_cell(truth: dict[str, float]) -> str:
    return (
        f"{truth['mass']:g} kg; {truth['table_static']:g}/{truth['table_kinetic']:g}; "
        f"{truth['finger_static']:g}/{truth['finger_kinetic']:g}"
    )


def per_object(tables: Tables, results: list[dict[str, Any]]) -> None:
    """Each object's worst error over the seeds, its simulated times and retries."""
    rows = []
    for obj in dict.fromkeys(r["object"] for r in results):
        mine = [r for r in results if r["object"] == obj]
        done = [r for r in mine if not r["failure"]]
        worst = [f"{100 * max(abs(r['errors'][k]) for r in done):.1f}" if done else "-" for k in KEYS]
        sims = [r["sim"] for r in done]
        sim = f"{min(sims):.0f}-{max(sims):.0f}" if done else "-"
        rows.append(
            [
                obj,
                truth_cell(mine[0]["truth"]),
                f"{len(done)}/{len(mine)}",
                *worst,
                sim,
                sum(r["retried"] for r in mine),
            ]
        )
    header = (
        "object",
        "truth: mass; table, finger mu s/k",
        "finished",
        *(f"worst {SHORT[k]} %" for k in KEYS),
        "simulated s",
        "retried",
    )
    tables.table(
        header,
        rows,
        f"Each object over {seeds_of([r['seed'] for r in results])}: the worst absolute error of the runs that finish:",
    )


def outside(tables: Tables, results: list[dict[str, Any]]) -> None:
    """Every estimate outside its bar: the error and how many of its standard errors it is."""
    rows = [
        [r["object"], r["seed"], NAMES[k], pct(r["errors"][k]), f"{abs(r['errors'][k]) / r['stds'][k]:.1f}"]
        for r in results
        if not r["failure"]
        for k in KEYS
        if abs(r["errors"][k]) > BARS[k]
    ]
    title = f"Estimates outside their bar ({seeds_of([r['seed'] for r in results])}):"
    if rows:
        tables.table(("object", "seed", "parameter", "error %", "standard errors"), rows, title)
    else:
        tables.text(title + " none.")


def without_systematic(r: dict[str, Any], k: str) -> float:
    """The relative standard error with the estimators' SYSTEMATIC term taken out (it adds in quadrature)."""
    from pushcli.robot.estimators import SYSTEMATIC

    shared = SYSTEMATIC[k] * abs(1.0 + r["errors"][k])
    return math.sqrt(max(r["stds"][k] ** 2 - shared**2, 0.0))


def coverage(tables: Tables, groups: list[tuple[str, list[dict[str, Any]]]]) -> None:
    """How often each error lies within 2 reported standard errors, with and without SYSTEMATIC."""
    header = ["parameter"]
    for label, _ in groups:
        header += [label, f"{label}, without SYSTEMATIC"]
    rows = []
    for k in KEYS:
        row = [NAMES[k]]
        for _, runs in groups:
            done = [r for r in runs if not r["failure"]]
            inside = sum(abs(r["errors"][k]) <= 2.0 * r["stds"][k] for r in done)
            bare = sum(abs(r["errors"][k]) <= 2.0 * without_systematic(r, k) for r in done)
            row += [
                f"{inside}/{len(done)} ({100 * inside / len(done):.0f} %)",
                f"{bare}/{len(done)} ({100 * bare / len(done):.0f} %)",
            ]
        rows.append(row)
    tables.table(header, rows, "How often the error lies within 2 reported standard errors (the runs that finish):")
    tables.text(
        "For ten repetitions about 90 % is honest: the t-distribution's 92 % less the trimmed mean's loss. "
        "Without SYSTEMATIC: the standard error with robot/estimators.py's SYSTEMATIC term taken out "
        "(it adds in quadrature), the standard errors the repetitions alone would report."
    )


def systematic(tables: Tables, results: list[dict[str, Any]]) -> None:
    """SYSTEMATIC's measurement: each object's mean error over the calibration seeds, and their rms."""
    from pushcli.robot.estimators import SYSTEMATIC

    seeds = sorted({r["seed"] for r in results})
    means = []
    rows = []
    for obj in dict.fromkeys(r["object"] for r in results):
        mine = [r for r in results if r["object"] == obj]
        if any(r["failure"] for r in mine):
            continue
        mean = {k: float(np.mean([r["errors"][k] for r in mine])) for k in KEYS}
        means.append(mean)
        rows.append([obj, *(pct(mean[k]) for k in KEYS)])
    if not means:
        return
    rows.append(
        [
            f"**root mean square over the {len(means)} objects**",
            *(f"**{100 * math.sqrt(np.mean([m[k] ** 2 for m in means])):.2f}**" for k in KEYS),
        ]
    )
    rows.append(["SYSTEMATIC (pushcli/robot/estimators.py)", *(f"{100 * SYSTEMATIC[k]:.2f}" for k in KEYS)])
    title = (
        f"The estimators' own bias, {seeds_of(seeds)} (what SYSTEMATIC was measured on): each object's "
        f"mean error %, for the objects whose {len(seeds)} runs all finish:"
    )
    tables.table(("object", *(SHORT[k] for k in KEYS)), rows, title)


def noise_table(tables: Tables, results: list[dict[str, Any]]) -> None:
    rows = []
    for noise in sorted({r["noise"] for r in results}):
        mine = [r for r in results if r["noise"] == noise]
        done = [r for r in mine if not r["failure"]]
        cells = [
            f"{100 * np.mean([abs(r['errors'][k]) for r in done if k in r['errors']]):.2f}" if done else "-"
            for k in KEYS
        ]
        rows.append([f"{noise:g}", *cells, f"{len(mine) - len(done)}/{len(mine)}"])
    objects = ", ".join(dict.fromkeys(r["object"] for r in results))
    title = (
        f"Mean absolute error % by fingertip force noise (std, N; default 0.02): {objects}, "
        f"{seeds_of([r['seed'] for r in results])}:"
    )
    tables.table(("force noise N", *(SHORT[k] for k in KEYS), "failed"), rows, title)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--first-seed", type=int, default=0, help="seeds from this one (5: apart from the calibration)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--noise", action="store_true", help="also the error-vs-force-noise table")
    parser.add_argument("--objects", type=Path, nargs="*", default=None)
    parser.add_argument("--results", type=Path, default=None, help="results file (default bench/results/explore.md)")
    args = parser.parse_args()
    objects = args.objects or [*PAPER, *sorted((ROOT / "bench" / "objects").glob("*.yaml"))]
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    evaluation = [s for s in seeds if s not in CALIBRATION] or list(seeds)
    jobs: list[tuple[Path, int, float | None]] = [(o, s, None) for o in objects for s in seeds]
    noise_jobs: list[tuple[Path, int, float | None]] = []
    if args.noise:
        noise_jobs = [(o, s, n) for n in NOISES for o in PAPER for s in evaluation]
    full = args.objects is None and args.first_seed == 0 and args.seeds >= FULL_SEEDS and args.noise
    tables = Tables("explore", "make bench-explore" if full else "python bench/explore.py " + " ".join(sys.argv[1:]))
    started = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(run_one, jobs + noise_jobs))
    runs = results[: len(jobs)]
    print_runs(runs)
    report(tables, runs, evaluation)
    if noise_jobs:
        noise_table(tables, results[len(jobs) :])
    print(f"\n{len(jobs) + len(noise_jobs)} explorations in {time.perf_counter() - started:.0f} s", file=sys.stderr)
    if full or args.results is not None:
        tables.write(args.results)


def report(tables: Tables, runs: list[dict[str, Any]], evaluation: list[int]) -> None:
    """The tables of the runs at default noise: evaluation seeds, then every seed, then SYSTEMATIC's."""
    held = [r for r in runs if r["seed"] in evaluation]
    calibration = [r for r in runs if r["seed"] in CALIBRATION and r["seed"] not in evaluation]
    accuracy(tables, held)
    failures(tables, held)
    groups = [(seeds_of(evaluation), held)]
    if calibration:
        groups.append((seeds_of([r["seed"] for r in calibration]), calibration))
    coverage(tables, groups)
    per_object(tables, runs)
    outside(tables, runs)
    if calibration:
        systematic(tables, calibration)


if __name__ == "__main__":
    main()
