"""Prediction benchmark: the fused and paper predictors against the raw camera. Prints figures; asserts nothing.

Run with ``make bench-predict``. For each of the paper's three boxes, three scripted pushes (through
the centre, a little off it, far off it so that the box turns a lot) at several seeds and default
sensor noise: position and angle RMSE of each predictor as a share of the raw camera's (the Prediction
issue's bar: fused <= 0.5). Then, with ``--rates``, the error against the camera rate (1, 5, 15, 30 Hz).

``make bench-predict`` (4 seeds, ``--rates``) writes bench/results/predict.md; a smaller run writes it
only with ``--results PATH``.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from tables import Tables

ROOT = Path(__file__).resolve().parents[1]
TRIAL = ROOT / "configs" / "trials" / "predict-icetea.yaml"

#: Pushes per object: (name, start pose, approach point, end of the push). The box starts at the
#: start pose; the finger comes from behind its -x face (at the box's half length plus 2 cm) and
#: pushes 14-16 cm along +x, ``offset`` m to the side of the centre line.
PUSHES = {"centre": 0.0, "near": 0.01, "off": 0.025}
OBJECTS = {"icetea": 0.045, "coffee": 0.031, "cereal": 0.026}  # half length along x (m)
RATES = (1, 5, 15, 30)  # camera rates of the rate table, Hz
FULL_SEEDS = 4  # make bench-predict's
EARLY = 3  # the shares are also counted over seeds 0-2 (an earlier, smaller run)


def overrides(obj: str, push: str, kind: str, extra: tuple[str, ...] = ()) -> list[str]:
    half, offset = OBJECTS[obj], PUSHES[push]
    x0, y0 = 0.55, 0.0
    behind = x0 - half - 0.02
    return [
        f"object={ROOT}/configs/objects/{obj}.yaml",
        f"start=[{x0}, {y0}, 0.0]",
        f"finger_path=[{{to: [{behind:.3f}, {offset}], speed: 0.05}}, "
        f"{{to: [{x0 + 0.10:.3f}, {offset}], speed: 0.02}}]",
        f"predictor.type={kind}",
        *extra,
    ]


def one(job: tuple[str, str, str, int, tuple[str, ...]]) -> dict[str, Any]:
    from pushcli.config import load_trial, parse_override
    from pushcli.runner.predict import predict

    obj, push, kind, seed, extra = job
    trial = load_trial(TRIAL, [parse_override(o) for o in overrides(obj, push, kind, extra)])
    with tempfile.TemporaryDirectory() as folder:
        summary = predict(trial, Path(folder) / "run.mcap", seed).to_json()
    m = summary["metrics"]
    return {
        "obj": obj,
        "push": push,
        "kind": kind,
        "seed": seed,
        "extra": extra,
        "pos": m["position_rmse_m"],
        "ang": m["angle_rmse_rad"],
        "pos_max": m["position_max_m"],
        "cam_pos": m["camera_position_rmse_m"],
        "cam_ang": m["camera_angle_rmse_rad"],
    }


def shares(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each scripted push's fused and paper RMSE as shares of the camera's, printed one run a line."""
    print("position / angle RMSE as a share of the raw camera's (bar for fused: <= 0.5)")
    print(f"{'object':8} {'push':7} {'seed':>4}  {'fused pos':>9} {'fused ang':>9}  {'paper pos':>9} {'paper ang':>9}")
    runs = []
    for r in (q for q in rows if q["kind"] == "fused"):
        p = next(
            q
            for q in rows
            if q["kind"] == "paper" and (q["obj"], q["push"], q["seed"]) == (r["obj"], r["push"], r["seed"])
        )
        run = {
            "obj": r["obj"],
            "push": r["push"],
            "seed": r["seed"],
            "fused": (r["pos"] / r["cam_pos"], r["ang"] / r["cam_ang"]),
            "paper": (p["pos"] / p["cam_pos"], p["ang"] / p["cam_ang"]),
        }
        runs.append(run)
        (fp, fa), (pp, pa) = run["fused"], run["paper"]
        print(f"{r['obj']:8} {r['push']:7} {r['seed']:>4}  {fp:9.2f} {fa:9.2f}  {pp:9.2f} {pa:9.2f}")
    return runs


def spread(values: list[float]) -> str:
    return f"{min(values):.2f}-{max(values):.2f} ({statistics.median(values):.2f})"


def share_tables(tables: Tables, runs: list[dict[str, Any]], seeds: int) -> None:
    """The shares' ranges and medians per predictor, the counts at or under 0.5, the fused misses."""
    rows = []
    for kind in ("fused", "paper"):
        pos = [r[kind][0] for r in runs]
        ang = [r[kind][1] for r in runs]
        early = [r[kind][1] for r in runs if r["seed"] < EARLY]
        both = sum(1 for a, b in zip(pos, ang, strict=True) if a <= 0.5 and b <= 0.5)
        rows.append(
            [
                f"`{kind}`",
                spread(pos),
                spread(ang),
                f"{sum(a <= 0.5 for a in pos)} / {sum(b <= 0.5 for b in ang)} / {both} of {len(runs)}",
                f"{sum(b <= 0.5 for b in early)} of {len(early)}" if seeds > EARLY else "-",
            ]
        )
    title = (
        f"RMSE as a share of the raw camera's: the 3 paper boxes, each pushed 10 cm through the centre, 1 cm and "
        f"2.5 cm off it, {seeds} seeds, default sensor noise ({len(runs)} runs; the bar for `fused`: <= 0.5):"
    )
    header = (
        "predictor",
        "position: range (median)",
        "angle: range (median)",
        "at or under 0.5: position / angle / both",
        f"angle at or under 0.5, seeds 0-{EARLY - 1}",
    )
    tables.table(header, rows, title)
    misses = [
        [r["obj"], r["push"], r["seed"], f"{r['fused'][0]:.2f}", f"{r['fused'][1]:.2f}"]
        for r in runs
        if max(r["fused"]) > 0.5
    ]
    if misses:
        tables.table(("object", "push", "seed", "position", "angle"), misses, "The `fused` runs over 0.5:")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--rates", action="store_true", help="also the error against the camera rate")
    parser.add_argument("--results", type=Path, default=None, help="results file (default bench/results/predict.md)")
    args = parser.parse_args()
    full = args.seeds >= FULL_SEEDS and args.rates
    tables = Tables("predict", "make bench-predict" if full else "python bench/predict.py " + " ".join(sys.argv[1:]))
    jobs = [(o, p, k, s, ()) for o in OBJECTS for p in PUSHES for k in ("fused", "paper") for s in range(args.seeds)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(one, jobs))
    share_tables(tables, shares(rows), args.seeds)
    if args.rates:
        rate_table(tables, args)
    if full or args.results is not None:
        tables.write(args.results)


def rate_table(tables: Tables, args: argparse.Namespace) -> None:
    """RMSE and largest error against the camera's rate, both predictors beside the camera's own."""
    jobs = [
        (o, "near", k, s, (f"robot.sensors.camera.rate={hz}",))
        for hz in RATES
        for o in OBJECTS
        for k in ("fused", "paper")
        for s in range(args.seeds)
    ]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(one, jobs))
    out = []
    for hz in RATES:
        at = [r for r in rows if r["extra"] == (f"robot.sensors.camera.rate={hz}",)]
        cam_pos = 1e3 * statistics.mean(r["cam_pos"] for r in at)
        cam_ang = math.degrees(statistics.mean(r["cam_ang"] for r in at))
        for kind in ("paper", "fused"):
            rs = [r for r in at if r["kind"] == kind]
            out.append(
                [
                    f"{hz} Hz",
                    kind,
                    f"{1e3 * statistics.mean(r['pos'] for r in rs):.2f} ({cam_pos:.2f})",
                    f"{1e3 * max(r['pos_max'] for r in rs):.1f}",
                    f"{math.degrees(statistics.mean(r['ang'] for r in rs)):.2f} ({cam_ang:.2f})",
                ]
            )
    title = (
        f"Against the camera's rate (near-centre pushes, 3 boxes x {args.seeds} seeds; the mean RMSE over the runs, "
        "the largest position error of any):"
    )
    header = ("camera rate", "predictor", "position RMSE mm (camera)", "largest mm", "angle RMSE deg (camera)")
    tables.table(header, out, title)
    tables.text(
        "The camera's RMSE is taken at its own capture times; the predictors' at every fingertip sample, so at "
        "1 Hz their angle RMSE includes the turning between poses."
    )


if __name__ == "__main__":
    main()
