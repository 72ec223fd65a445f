"""Exploration accuracy and speed: the Exploration issue's figures.

    .venv/bin/python bench/explore.py [--seeds N] [--first-seed K] [--workers N] [--noise] [--objects PATH...]

For each object (the paper's three, the MIT hexagon and the evaluation objects in bench/objects/)
and each seed, run ``explore`` (10 repetitions, default sensor noise) and print the relative error
of every estimate against the simulator's truth, with the simulated and wall time, how often each
error lies within 2 of its reported standard errors, and how many repetitions were tried again. ``--noise``
adds the table of error against fingertip force noise (0.01-0.1 N). Bars: mass and table friction
<= 2 %, finger friction <= 3 %, <= 60 s simulated, <= 5 s wall per object.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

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
        summary = explore(trial, Path(folder) / "run.mcap", seed)
        wall = time.perf_counter() - started
    estimates, truth = summary["estimates"], summary["truth"]
    errors = {k: estimates[k]["value"] / truth[k] - 1.0 for k in KEYS if k in estimates}
    stds = {k: estimates[k]["std"] / truth[k] for k in KEYS if k in estimates}  # relative standard errors
    failure = summary.get("failure")
    return {
        "object": trial.object.name,
        "seed": seed,
        "noise": noise,
        "errors": errors,
        "stds": stds,
        "retried": len(summary.get("retried", [])),
        "sim": summary["sim_time_s"],
        "wall": wall,
        "failure": None if failure is None else f"{failure['action']}: {failure['reason']}",
    }


def pct(value: float) -> str:
    return f"{100 * value:+6.2f}"


def accuracy(results: list[dict[str, Any]]) -> None:
    print(f"{'object':<18} {'seed':>4} " + " ".join(f"{SHORT[k]:>7}" for k in KEYS) + "   sim s  wall s  within bars")
    passed = runs = 0
    worst = dict.fromkeys(KEYS, 0.0)
    for r in results:
        runs += 1
        if r["failure"]:
            print(f"{r['object']:<18} {r['seed']:>4}  failed: {r['failure']}")
            continue
        ok = all(abs(r["errors"][k]) <= BARS[k] for k in KEYS) and r["sim"] <= 60.0
        passed += ok
        for k in KEYS:
            worst[k] = max(worst[k], abs(r["errors"][k]))
        cells = " ".join(f"{pct(r['errors'][k]):>7}" for k in KEYS)
        print(f"{r['object']:<18} {r['seed']:>4} {cells}  {r['sim']:6.1f}  {r['wall']:6.2f}  {'yes' if ok else 'NO'}")
    print(
        f"\nwithin every bar: {passed} of {runs} runs; worst |error| %: "
        + ", ".join(f"{SHORT[k]} {100 * worst[k]:.2f}" for k in KEYS)
    )
    done = [r for r in results if not r["failure"]]
    if done:
        print("error over the runs that finished, %: mean, std, and the share within the bar")
        for k in KEYS:
            e = np.array([r["errors"][k] for r in done])
            share = float(np.mean(np.abs(e) <= BARS[k]))
            mean, std, bar = 100 * e.mean(), 100 * e.std(), 100 * BARS[k]
            print(f"  {SHORT[k]:>6}: {mean:+.2f} +- {std:.2f}, {100 * share:.0f} % within {bar:.0f} %")
        print("how often the error lies within 2 reported standard errors (honest: about 90 % for 10 repetitions,")
        print("the t-distribution's 92 % less the trimmed mean's loss), and the median standard error, %:")
        for k in KEYS:
            inside = [abs(r["errors"][k]) <= 2.0 * r["stds"][k] for r in done]
            median = 100 * float(np.median([r["stds"][k] for r in done]))
            share = 100 * np.mean(inside)
            print(f"  {SHORT[k]:>6}: {sum(inside)}/{len(inside)} ({share:.0f} %), median std {median:.2f}")
        retried = [r["retried"] for r in results]
        print(f"repetitions tried again: {sum(retried)} in {sum(1 for n in retried if n)} of {len(retried)} runs")
        sims, walls = [r["sim"] for r in done], [r["wall"] for r in done]
        print(f"simulated time per object: median {np.median(sims):.1f} s, max {max(sims):.1f} s (bar 60 s)")
        print(
            f"wall time per object: median {np.median(walls):.2f} s, max {max(walls):.2f} s (bar 5 s; includes the log)"
        )


def noise_table(results: list[dict[str, Any]]) -> None:
    print("\nmean |relative error| % over the paper objects and seeds, by fingertip force noise (std, N)")
    print(f"{'noise N':>8} " + " ".join(f"{SHORT[k]:>7}" for k in KEYS) + "  failed")
    for noise in sorted({r["noise"] for r in results}):
        rows = [r for r in results if r["noise"] == noise]
        done = [r for r in rows if not r["failure"]]
        cells = " ".join(
            f"{100 * np.mean([abs(r['errors'][k]) for r in done if k in r['errors']]):7.2f}" if done else "      -"
            for k in KEYS
        )
        print(f"{noise:8.3f} {cells}  {len(rows) - len(done)}/{len(rows)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--first-seed", type=int, default=0, help="seeds from this one (5: apart from the calibration)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--noise", action="store_true", help="also the error-vs-force-noise table")
    parser.add_argument("--objects", type=Path, nargs="*", default=None)
    args = parser.parse_args()
    objects = args.objects or [*PAPER, *sorted((ROOT / "bench" / "objects").glob("*.yaml"))]
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    jobs: list[tuple[Path, int, float | None]] = [(o, s, None) for o in objects for s in seeds]
    noise_jobs: list[tuple[Path, int, float | None]] = []
    if args.noise:
        noise_jobs = [(o, s, n) for n in (0.01, 0.02, 0.05, 0.1) for o in PAPER for s in seeds]
    started = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(run_one, jobs + noise_jobs))
    accuracy(results[: len(jobs)])
    if noise_jobs:
        noise_table(results[len(jobs) :])
    print(f"\n{len(jobs) + len(noise_jobs)} explorations in {time.perf_counter() - started:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
