"""Held-out real pushes: each plywood rect1 push predicted by a fit on all the others. Prints; asserts nothing.

Run with ``make bench-heldout`` (``DATA=...`` for another copy of the data); writes
``bench/results/real-heldout.md``, which docs/real-pushes.md shows. The shared pushes are 20 train
and 12 val; pushes kept apart from both are what a held-out figure should be measured on, and a
user of the shared copies has none. Leaving one push out at a time is the nearest stand-in: each
of the 32 is predicted open loop from its first object pose with the fit on the other 31, the way
``pushcli fit`` fits (the m_max factor and the finger mu, the probe radius measured from the
pushes' outlines, the multi-start least squares), and scored by its final position and angle error
(the arithmetic of ``replay --open-loop --predictor paper``). Each push is then out of sample, and
the fits differ from the one fitted on train alone by one push in 31.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
from real_reference import label, pair, quantiles
from tables import Tables

ROOT = Path(__file__).resolve().parents[1]
OBJECT = ROOT / "configs" / "objects" / "mcube-rect1.yaml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=ROOT.parent / "shared" / "data" / "mit-push")
    parser.add_argument(
        "--results", type=Path, default=None, help="results file (default bench/results/real-heldout.md)"
    )
    args = parser.parse_args()
    ply = args.data / "plywood-rect1"
    splits = {name: sorted((ply / name).glob("*.json")) for name in ("train", "val")}
    if not all(splits.values()):
        sys.exit(f"no plywood-rect1/{{train,val}}/*.json under {args.data}: pass --data DIR (README, Real pushes)")

    from pushcli.config import load_object
    from pushcli.robot.fit import Parameters, fit
    from pushcli.runner.fit import check_outlines, final_errors, measure_radius, read_pushes

    tables = Tables("real-heldout", "make bench-heldout")
    obj = load_object(OBJECT)
    files = splits["train"] + splits["val"]
    split_of = ["train"] * len(splits["train"]) + ["val"] * len(splits["val"])
    pushes = read_pushes(files, obj, OBJECT)
    f_k = obj.nominal_model().f_max(kinetic=True)
    errors, rows = [], []
    for k, push in enumerate(pushes):
        rest = pushes[:k] + pushes[k + 1 :]
        radius, _, _ = measure_radius(check_outlines(rest, obj.shape, None))
        nominal = Parameters(1.0, obj.finger.static, 0.0, 0.0, radius)
        fitted = fit(rest, obj.shape, f_k, nominal, ("m_max_scale", "finger_mu"), "geometry", None).parameters
        e = final_errors([push], obj, fitted)[0]
        errors.append(e)
        rows.append([label(files[k]), split_of[k], pair(e), f"{fitted.m_max_scale:.3f}", f"{fitted.finger_mu:.3f}"])
        print(f"{k + 1}/{len(pushes)} {label(files[k])}: {pair(e)}", file=sys.stderr, flush=True)
    tables.table(
        ("push (i, s, t)", "split", "final error, mm / deg", "m_max factor", "finger mu"),
        rows,
        "Each plywood rect1 push, open loop, with the fit on the other 31 pushes (its m_max factor and finger mu).",
    )
    e = np.array(errors)
    is_val = np.array([s == "val" for s in split_of])
    summary = [
        [f"all {len(e)}", quantiles(e)],
        [f"train {int((~is_val).sum())}", quantiles(e[~is_val])],
        [f"val {int(is_val.sum())}", quantiles(e[is_val])],
    ]
    tables.table(("pushes", "median / 90th percentile"), summary, "Summary of the held-out (leave-one-out) errors.")
    worst = int(np.argmax(e[:, 1]))
    tables.text(
        f"The largest angle error is push {label(files[worst])} ({split_of[worst]}) at "
        f"{math.degrees(e[worst, 1]):.2f} deg; docs/real-pushes.md says which pushes no model variant predicts."
    )
    tables.write(args.results)


if __name__ == "__main__":
    main()
