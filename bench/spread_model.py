"""Real pushes: does ``pushcli model --spread``'s straight push predict the spread that ``pushcli
replay --open-loop --spread`` predicts of the same recorded push? Asserts nothing.

Run with ``make bench-spread-model DATA=...`` (the folder of the MIT push dataset sample). The
plywood rect1 train pushes are fitted (``pushcli fit -o``: the belief with its variation); each
val push is imported (``pushcli import mcube``) and its final pose drawn twice from that belief,
N draws, the same seed:

* ``replay``: ``pushcli replay LOG --open-loop --belief FIT --spread N``, the recorded fingertip
  stream from the first camera pose;
* ``model``: ``pushcli model rect1 --contact CX CY --push VX VY --pose X Y THETA --belief FIT
  --spread N --travel D``, a straight push at constant velocity, where the contact is the probe's
  centre (object frame, at the first camera pose) at the first sample that touches the outline,
  the velocity its mean from there to the replay's end (the last truth pose's time) and ``D`` the
  probe's path length over that stretch.

Per push: the two medians (x, y in mm, theta in deg, table frame) and their difference, and the
widths of the two 90 % intervals.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from tables import Tables

ROOT = Path(__file__).resolve().parents[1]
RECT1 = ROOT / "configs" / "objects" / "mcube-rect1.yaml"
COORDS = (("x", 1000.0), ("y", 1000.0), ("theta", math.degrees(1.0)))


def _run(args: list[str]) -> dict[str, Any]:
    from typer.testing import CliRunner

    from pushcli.cli import app

    result = CliRunner().invoke(app, [*args, "--json"])
    if result.exit_code != 0:
        raise SystemExit(f"pushcli {' '.join(args)}: exit {result.exit_code}: {result.output}")
    return dict(json.loads(result.stdout.strip().splitlines()[-1]))


def straight_motion(log: Path, radius: float) -> dict[str, Any]:
    """The recorded push as a straight one: start pose, contact (object frame), velocity (object
    frame), travel, from the probe's first touching sample to the last truth pose's time."""
    from pushcli.config import load_object
    from pushcli.log.reader import read_log
    from pushcli.robot.predict.paper import CONTACT_GAP
    from pushcli.streams import NS

    data = read_log(log)
    tips = np.array([[m["t"] / NS, m["x"], m["y"]] for m in data.messages["/sensors/fingertip"]])
    first = data.messages["/sensors/camera"][0]
    end = data.messages["/truth/object"][-1]["t"] / NS
    x, y, theta = first["x"], first["y"], first["theta"]
    c, s = math.cos(theta), math.sin(theta)
    rel = tips[:, 1:3] - [x, y]
    local = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
    shape = load_object(RECT1).shape
    gap = np.asarray(shape.closest_boundary_point(local).distance) - radius
    keep = tips[:, 0] <= end
    touching = np.flatnonzero((gap < CONTACT_GAP) & keep)
    i, j = int(touching[0]), int(np.flatnonzero(keep)[-1])
    v_table = (tips[j, 1:3] - tips[i, 1:3]) / (tips[j, 0] - tips[i, 0])
    v_local = (c * v_table[0] + s * v_table[1], -s * v_table[0] + c * v_table[1])
    travel = float(np.hypot(*np.diff(tips[i : j + 1, 1:3], axis=0).T).sum())
    approach = float(np.hypot(*np.diff(tips[: i + 1, 1:3], axis=0).T).sum())
    return {
        "pose": (x, y, theta),
        "contact": tuple(float(v) for v in local[i]),
        "velocity": v_local,
        "travel": travel,
        "approach": approach,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, required=True, help="The MIT push dataset sample's folder.")
    parser.add_argument("--draws", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--out", type=Path, default=None, help="Results file (default bench/results/real-spread-model.md)."
    )
    args = parser.parse_args()
    ply = args.data / "plywood-rect1"
    tables = Tables("real-spread-model", "make bench-spread-model")
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        fit = tmp / "fit.yaml"
        _run(["fit", str(ply / "train"), "--object", str(RECT1), "-o", str(fit)])
        from pushcli.config import load_estimates

        estimates = load_estimates(fit)
        assert estimates.finger_radius is not None and estimates.variation is not None
        radius = estimates.finger_radius.value
        _run(["import", "mcube", str(ply / "val"), "--object", str(RECT1), "-o", str(tmp / "val")])
        rows, diffs, widths = [], [], []
        for log in sorted((tmp / "val").glob("*.mcap")):
            draws = ["--belief", str(fit), "--spread", str(args.draws), "--seed", str(args.seed)]
            replayed = _run(["replay", str(log), "--open-loop", *draws, "-o", str(tmp / "r.mcap")])["predicted_final"]
            m = straight_motion(log, radius)
            straight = [
                "model",
                str(RECT1),
                "--contact",
                *(f"{v:.6f}" for v in m["contact"]),
                "--push",
                *(f"{v:.6f}" for v in m["velocity"]),
                "--pose",
                *(f"{v:.6f}" for v in m["pose"]),
                "--travel",
                f"{m['travel']:.6f}",
                *draws,
            ]
            modelled = _run(straight)["predicted_final"]
            name = log.stem.split("_i=")[1].replace("_", " ")
            cells: list[object] = [name, f"{1000 * m['travel']:.1f} (+{1000 * m['approach']:.1f})"]
            d, w = [], []
            for c, scale in COORDS:
                a, b = scale * replayed[c]["q50"], scale * modelled[c]["q50"]
                wa = scale * (replayed[c]["q95"] - replayed[c]["q05"])
                wb = scale * (modelled[c]["q95"] - modelled[c]["q05"])
                cells += [f"{a:.1f} / {b:.1f}", f"{wa:.1f} / {wb:.1f}"]
                d.append(abs(b - a))
                w.append(wb / wa)
            rows.append(cells)
            diffs.append(d)
            widths.append(w)
    header = [
        "push (side, place, angle)",
        "travel (mm; + before contact)",
        "median x (mm) replay / model",
        "90 % width x",
        "median y (mm)",
        "90 % width y",
        "median theta (deg)",
        "90 % width theta",
    ]
    tables.table(
        header, rows, title=f"**plywood rect1 val: replay --spread {args.draws} against model --spread {args.draws}**"
    )
    dd, ww = np.array(diffs), np.array(widths)
    worst = rows[int(np.argmax(dd.sum(axis=1)))][0]
    tables.text(
        f"Over the {len(rows)} pushes, the medians differ by a median {np.median(dd[:, 0]):.2f} mm in x, "
        f"{np.median(dd[:, 1]):.2f} mm in y and {np.median(dd[:, 2]):.2f} deg (largest {dd[:, 0].max():.2f} mm, "
        f"{dd[:, 1].max():.2f} mm, {dd[:, 2].max():.2f} deg); the model's 90 % interval is "
        f"{np.median(ww[:, 0]):.2f}x, {np.median(ww[:, 1]):.2f}x and {np.median(ww[:, 2]):.2f}x replay's "
        f"(median ratio of widths, x / y / theta). The push that differs most: {worst}. "
        f"Fit on the 20 plywood rect1 train pushes (`pushcli fit -o`); {args.draws} draws each, seed {args.seed} "
        "for both (the same random numbers: the two differ by the fingertip streams alone); both at the replay's "
        "end (the last truth pose's time). Travel: the probe's path from its first sample touching the outline "
        "(its centre within the fitted radius and 2 mm: the predictor's contact test) to that end, and in "
        "brackets its path before, which the model's push, starting in contact, leaves out."
    )
    tables.write(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
