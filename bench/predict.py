"""Prediction benchmark: the fused and paper predictors against the raw camera. Prints figures; asserts nothing.

Run with ``make bench-predict``. For each of the paper's three boxes, three scripted pushes (through
the centre, a little off it, far off it so that the box turns a lot) at several seeds and default
sensor noise: position and angle RMSE of each predictor as a share of the raw camera's (the Prediction
issue's bar: fused <= 0.5). Then, with ``--rates``, the error against the camera rate (1, 5, 15, 30 Hz).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
TRIAL = ROOT / "configs" / "trials" / "predict-icetea.yaml"

#: Pushes per object: (name, start pose, approach point, end of the push). The box starts at the
#: start pose; the finger comes from behind its -x face (at the box's half length plus 2 cm) and
#: pushes 14-16 cm along +x, ``offset`` m to the side of the centre line.
PUSHES = {"centre": 0.0, "near": 0.01, "off": 0.025}
OBJECTS = {"icetea": 0.045, "coffee": 0.031, "cereal": 0.026}  # half length along x (m)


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
        summary = predict(trial, Path(folder) / "run.mcap", seed)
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--rates", action="store_true", help="also the error against the camera rate")
    args = parser.parse_args()
    jobs = [(o, p, k, s, ()) for o in OBJECTS for p in PUSHES for k in ("fused", "paper") for s in range(args.seeds)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(one, jobs))
    print("position / angle RMSE as a share of the raw camera's (bar for fused: <= 0.5)")
    print(f"{'object':8} {'push':7} {'seed':>4}  {'fused pos':>9} {'fused ang':>9}  {'paper pos':>9} {'paper ang':>9}")
    fused = [r for r in rows if r["kind"] == "fused"]
    for r in fused:
        p = next(
            q
            for q in rows
            if q["kind"] == "paper" and (q["obj"], q["push"], q["seed"]) == (r["obj"], r["push"], r["seed"])
        )
        print(
            f"{r['obj']:8} {r['push']:7} {r['seed']:>4}  {r['pos'] / r['cam_pos']:9.2f} {r['ang'] / r['cam_ang']:9.2f}"
            f"  {p['pos'] / p['cam_pos']:9.2f} {p['ang'] / p['cam_ang']:9.2f}"
        )
    pos = [r["pos"] / r["cam_pos"] for r in fused]
    ang = [r["ang"] / r["cam_ang"] for r in fused]
    both = sum(1 for a, b in zip(pos, ang, strict=True) if a <= 0.5 and b <= 0.5)
    print(
        f"fused: position ratio median {statistics.median(pos):.2f} max {max(pos):.2f}; angle ratio median "
        f"{statistics.median(ang):.2f} max {max(ang):.2f}; {both} of {len(fused)} runs within both bars"
    )
    if args.rates:
        rate_table(args)


def rate_table(args: argparse.Namespace) -> None:
    rates = (1, 5, 15, 30)
    jobs = [
        (o, "near", k, s, (f"robot.sensors.camera.rate={hz}",))
        for hz in rates
        for o in OBJECTS
        for k in ("fused", "paper")
        for s in range(args.seeds)
    ]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(one, jobs))
    print("\nerror against the camera rate (near-centre pushes, 3 boxes x seeds; RMSE, and max for position)")
    head = f"{'mm':>8} {'max mm':>7} {'deg':>5}"
    print(f"{'rate Hz':>7}  fused {head}  paper {head}  {'camera mm':>9} {'deg':>5}")
    for hz in rates:
        cells = []
        for kind in ("fused", "paper"):
            rs = [r for r in rows if r["kind"] == kind and r["extra"] == (f"robot.sensors.camera.rate={hz}",)]
            cells.append(
                f"{1e3 * statistics.mean(r['pos'] for r in rs):8.2f} {1e3 * max(r['pos_max'] for r in rs):7.2f} "
                f"{57.29578 * statistics.mean(r['ang'] for r in rs):5.2f}"
            )
        cam = [r for r in rows if r["extra"] == (f"robot.sensors.camera.rate={hz}",)]
        cam_pos = 1e3 * statistics.mean(r["cam_pos"] for r in cam)
        camera = f"{cam_pos:9.2f} {57.29578 * statistics.mean(r['cam_ang'] for r in cam):5.2f}"
        print(f"{hz:>7}  {cells[0]}  {cells[1]}  {camera}")


if __name__ == "__main__":
    main()
