"""Real pushes: the MIT push dataset predicted by pushcli. Prints figures; asserts nothing.

Run with ``make bench-real`` (``DATA=...`` for another copy of the data). For each set:

* plywood rect1: ``pushcli fit`` on ``train/``, scored on ``val/`` (and on ``train/`` itself);
* ABS rect1, hex, ellip1 and ellip3: leave one out (fit on the other pushes of the shape, score the
  one left out, for each push).

A push is scored as a user would run it: imported (``pushcli import mcube``), then ``pushcli replay
--predictor paper`` with the fitted belief, open loop (only the first object pose) and with the
camera at 5 Hz (the object poses thinned). The final pose error (median and 90th percentile, mm and
deg, and as a share of the object's own motion) is compared with two baselines: no motion (the
object believed where it was first seen, or at its last camera pose) and the nominal parameters
(uniform pressure, the object config's finger friction). Then how the fit converges with the number
of pushes (1, 2, 5, 10, 20 of plywood train, several draws each, scored on val), and one figure per
set of the predicted against the recorded paths (``--figures DIR``).

Beside them, for every set, the matched metrics of ``matched.py`` (docs/benchmarks-real.md#matched-metrics):
the NMSE of the whole-push displacement, and the errors of 0.2 s windows reset to the recorded pose,
against zero motion and moves-with-the-probe. ``--limit N`` scores the first N pushes of each set.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import console
import matched
import numpy as np
from tables import Tables

ROOT = Path(__file__).resolve().parents[1]
OBJECTS = ROOT / "configs" / "objects"
SHAPES = {
    "rect1": "mcube-rect1.yaml",
    "hex": "mcube-hex.yaml",
    "ellip1": "mcube-ellip1.yaml",
    "ellip3": "mcube-ellip3.yaml",
}


def sets(data: Path, limit: int | None = None) -> list[dict[str, Any]]:
    """The benchmark's sets: name, object config, and (fit files, scored files) splits; with
    ``limit``, only that many pushes scored per set (the first ones: a quick subset)."""
    out = []
    ply = data / "plywood-rect1"
    if ply.is_dir():
        train, val = sorted((ply / "train").glob("*.json")), sorted((ply / "val").glob("*.json"))
        out.append(
            {"name": "plywood rect1 (fit train, score val)", "object": SHAPES["rect1"], "splits": [(train, val)]}
        )
        out.append(
            {"name": "plywood rect1 (fit train, score train)", "object": SHAPES["rect1"], "splits": [(train, train)]}
        )
    for shape in ("rect1", "hex", "ellip1", "ellip3"):
        files = sorted((data / "abs" / "train").glob(f"*shape={shape}_*.h5"))
        if len(files) >= 3:
            loo = [([f for f in files if f != left], [left]) for left in files]
            out.append({"name": f"abs {shape} (leave one out)", "object": SHAPES[shape], "splits": loo})
    if limit is not None:
        for spec in out:
            kept, splits = 0, []
            for fit, scored in spec["splits"]:
                if kept < limit:
                    splits.append((fit, scored[: limit - kept]))
                    kept += len(splits[-1][1])
            spec["splits"] = splits
    return out


def fit_belief(files: list[Path], obj: Path, folder: Path, fitted: tuple[str, ...]) -> tuple[Path, Any]:
    """``pushcli fit`` on ``files``: the belief file it writes, and the fit's result."""
    from pushcli.runner.fit import belief_text, run_fit

    summary, result, spec, _ = run_fit(files, obj, fitted)
    path = folder / f"belief-{len(list(folder.glob('belief-*')))}.yaml"
    path.write_text(belief_text(summary, spec, files))
    return path, result


def imported(file: Path, obj: Path, folder: Path) -> Path:
    from pushcli.runner.import_mcube import import_push

    out = folder / (file.stem + ".mcap")
    if not out.exists():
        import_push(file, obj, out)
    return out


def score(log: Path, belief: Path | None, folder: Path, open_loop: bool) -> dict[str, Any]:
    """One replay's error, and the no-motion baseline's on the same push.

    Open loop: the final pose error; the baseline is the first pose; and for the matched metrics
    (``matched.py``) the recorded first pose (``start``), the recorded and the predicted pose at
    the prediction's last time (``end``, ``predicted``) and the probe's displacement between
    the two times (``probe``). Camera at 5 Hz: the RMSE over
    the push (at the prediction's times; the final pose is the camera's own once the object rests);
    the baseline holds the last camera pose (the camera alone).
    """
    from pushcli.log.reader import read_log
    from pushcli.model.se2 import wrap_angle
    from pushcli.runner.playback import thin
    from pushcli.runner.replay import replay

    out = folder / f"replay-{time.monotonic_ns()}.mcap"
    summary = replay(log, out, "paper", belief, None if open_loop else 5.0, open_loop).to_json()
    replayed = read_log(out)
    out.unlink()
    truth = np.array([[m["t"], m["x"], m["y"], m["theta"]] for m in replayed.messages["/truth/object"]])
    first, last = truth[0], truth[-1]
    m = summary["metrics"]
    motion = {
        "motion_pos": math.hypot(*(last[1:3] - first[1:3])),
        "motion_ang": abs(float(wrap_angle(last[3] - first[3]))),
    }
    if open_loop:
        still = {"still_pos": motion["motion_pos"], "still_ang": motion["motion_ang"]}
        last_pred = replayed.messages["/predict/object"][-1]
        t_end = last_pred["t"]
        tips = np.array([[tip["t"], tip["x"], tip["y"]] for tip in replayed.messages["/sensors/fingertip"]])
        theta = np.unwrap(truth[:, 3])
        poses = {
            "start": first[1:],
            "end": np.array([np.interp(t_end, truth[:, 0], c) for c in (truth[:, 1], truth[:, 2], theta)]),
            "predicted": np.array([last_pred["x"], last_pred["y"], last_pred["theta"]]),
            "probe": np.array(
                [np.interp(t_end, tips[:, 0], tips[:, c]) - np.interp(first[0], tips[:, 0], tips[:, c]) for c in (1, 2)]
            ),
        }
        return {"pos": m["final_position_error_m"], "ang": m["final_angle_error_rad"], **still, **motion, **poses}
    camera = thin(read_log(log).messages["/sensors/camera"], 5.0)
    seen = np.array([[c["t"], c["x"], c["y"], c["theta"]] for c in camera])
    times = np.array([p["t"] for p in replayed.messages["/predict/object"]])
    held = seen[np.clip(np.searchsorted(seen[:, 0], times, side="right") - 1, 0, None)]
    true = np.column_stack([np.interp(times, truth[:, 0], truth[:, c]) for c in (1, 2)])
    true_th = np.interp(times, truth[:, 0], np.unwrap(truth[:, 3]))
    still_pos = float(np.sqrt(np.mean(np.sum((held[:, 1:3] - true) ** 2, axis=1))))
    still_ang = float(np.sqrt(np.mean(wrap_angle(held[:, 3] - true_th) ** 2)))
    return {
        "pos": m["position_rmse_m"],
        "ang": m["angle_rmse_rad"],
        "still_pos": still_pos,
        "still_ang": still_ang,
        **motion,
    }


def quantiles(values: list[float]) -> tuple[float, float]:
    return float(np.median(values)), float(np.percentile(values, 90))


def mm_deg(pos: list[float], ang: list[float]) -> str:
    """Median / p90 of position (mm) and angle (deg) errors."""
    (pm, p9), (am, a9) = quantiles(pos), quantiles(ang)
    return f"{pm * 1e3:.2f} / {p9 * 1e3:.2f} mm, {math.degrees(am):.2f} / {math.degrees(a9):.2f} deg"


def share(pos: list[float], ang: list[float], motion: tuple[list[float], list[float]]) -> str:
    """The median of each push's error over its own motion (position, angle)."""
    share_p = np.median(np.array(pos) / np.maximum(motion[0], 1e-3))
    share_a = np.median(np.array(ang) / np.maximum(motion[1], math.radians(1.0)))
    return f"{share_p:.2f} / {share_a:.2f}"


def medians(pos: list[float], ang: list[float]) -> str:
    return f"{np.median(pos) * 1e3:.2f} mm, {math.degrees(float(np.median(ang))):.2f} deg"


def run_set(
    spec: dict[str, Any], folder: Path, fitted: tuple[str, ...], figures: Path | None
) -> tuple[list[str], list[str]]:
    """Score one set; returns its rows of the results table and of the matched metrics' table."""
    from pushcli.config import load_object
    from pushcli.runner.fit import read_pushes

    obj = OBJECTS / spec["object"]
    spec_obj = load_object(obj)
    f_k = spec_obj.nominal_model().f_max(kinetic=True)
    results: dict[str, list[dict[str, Any]]] = {"fit": [], "nominal": [], "fit5": [], "nominal5": []}
    logs: list[Path] = []
    beliefs: list[Path] = []
    cut: list[dict[str, Any]] = []
    started = time.perf_counter()
    for fit_files, scored in spec["splits"]:
        belief, result = fit_belief(fit_files, obj, folder, fitted)
        cut.append(matched.window_errors(read_pushes(scored, spec_obj, obj), spec_obj.shape, result.parameters, f_k))
        for file in scored:
            log = imported(file, obj, folder)
            logs.append(log)
            beliefs.append(belief)
            results["fit"].append(score(log, belief, folder, True))
            results["nominal"].append(score(log, None, folder, True))
            results["fit5"].append(score(log, belief, folder, False))
            results["nominal5"].append(score(log, None, folder, False))
    fit = results["fit"]
    motion = ([r["motion_pos"] for r in fit], [r["motion_ang"] for r in fit])

    def errors(key: str, what: str = "") -> tuple[list[float], list[float]]:
        rows = results[key]
        return [r[f"{what}pos"] for r in rows], [r[f"{what}ang"] for r in rows]

    print(f"{spec['name']}: {len(fit)} pushes scored in {time.perf_counter() - started:.0f} s", file=sys.stderr)
    if figures is not None:
        figure(spec["name"], logs, beliefs, obj, figures, folder)
    row = [
        f"{spec['name']}: {len(fit)} pushes; motion {medians(*motion)}",
        f"**{mm_deg(*errors('fit'))}** (share {share(*errors('fit'), motion)})",
        f"{mm_deg(*errors('nominal'))} (share {share(*errors('nominal'), motion)})",
        medians(*errors("fit", "still_")),
        f"{medians(*errors('fit5'))} ({medians(*errors('nominal5'))}; "
        f"camera alone {medians(*errors('fit5', 'still_'))})",
    ]
    return row, matched.table_row(spec["name"], results, cut)


SETS_HEADER = (
    "set (pushes scored; median motion)",
    "open loop, fit: median / p90",
    "open loop, nominal: median / p90",
    "no motion: median",
    "5 Hz camera RMSE median, fit (nominal; camera alone)",
)
SETS_NOTE = (
    "Open loop: the final pose error of `replay --open-loop --predictor paper`, fitted belief or the "
    "nominal parameters (uniform pressure, the object config's finger friction). No motion: the object "
    "believed where it was first seen. 5 Hz camera: the RMSE over the push with the object poses thinned "
    "to 5 Hz; camera alone holds the last camera pose. Share: the median of each push's error over its "
    "own motion (position / angle)."
)


def figure(name: str, logs: list[Path], beliefs: list[Path], obj: Path, out: Path, folder: Path) -> None:
    """Predicted (open loop, fitted) against recorded paths of the object's centre, one panel per push."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pushcli.config import load_object
    from pushcli.log.reader import read_log
    from pushcli.model.se2 import transform_points
    from pushcli.runner.replay import replay

    shape = load_object(obj).shape
    closed = np.vstack([shape.vertices, shape.vertices[:1]])
    n = len(logs)
    cols = min(n, 6)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(2.4 * cols, 2.4 * rows), squeeze=False)
    for ax, log, belief in zip(axes.flat, logs, beliefs, strict=False):
        target = folder / "figure.mcap"
        replay(log, target, "paper", belief, None, True)
        data = read_log(target)
        truth = np.array([[m["x"], m["y"], m["theta"]] for m in data.messages["/truth/object"]])
        pred = np.array([[m["x"], m["y"], m["theta"]] for m in data.messages["/predict/object"]])
        tips = np.array([[m["x"], m["y"]] for m in data.messages["/sensors/fingertip"]])
        for pose, style in ((truth[0], "0.6"), (truth[-1], "k"), (pred[-1], "tab:red")):
            ring = transform_points(pose, closed)
            ax.plot(ring[:, 0] * 1e3, ring[:, 1] * 1e3, color=style, lw=0.8)
        ax.plot(truth[:, 0] * 1e3, truth[:, 1] * 1e3, "k-", lw=1.2, label="recorded")
        ax.plot(pred[:, 0] * 1e3, pred[:, 1] * 1e3, "--", color="tab:red", lw=1.2, label="predicted (open loop)")
        ax.plot(tips[:, 0] * 1e3, tips[:, 1] * 1e3, color="tab:blue", lw=0.8, label="probe")
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
        ax.set_title(log.stem.split("_i=")[-1][:22], fontsize=6)
        target.unlink()
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=5, loc="best")
    fig.suptitle(f"{name}: recorded (black) and predicted open-loop (red) paths, mm", fontsize=9)
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    slug = "".join(c if c.isalnum() else "-" for c in name.lower()).strip("-")
    path = out / ("real-" + "-".join(part for part in slug.split("-") if part) + ".png")
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(f"  figure {path}")


def convergence(data: Path, fitted: tuple[str, ...], draws: int) -> list[list[str]] | None:
    """The fit against the number of plywood train pushes it sees, scored open loop on val."""
    from pushcli.config import load_object
    from pushcli.runner.fit import final_errors, read_pushes, run_fit

    ply = data / "plywood-rect1"
    if not ply.is_dir():
        return None
    train = sorted((ply / "train").glob("*.json"))
    obj_file = OBJECTS / SHAPES["rect1"]
    obj = load_object(obj_file)
    val = read_pushes([ply / "val"])
    rng = np.random.default_rng(0)
    rows = []
    for n in (1, 2, 5, 10, 20):
        picks = [train] if n >= len(train) else [list(rng.choice(train, n, replace=False)) for _ in range(draws)]
        scale, mu, pos, ang = [], [], [], []
        for files in picks:
            _, result, _, _ = run_fit(files, obj_file, fitted)
            p = result.parameters
            scale.append((p.m_max_scale, result.std["m_max_scale"]))
            mu.append((p.finger_mu, result.std["finger_mu"]))
            e = final_errors(val, obj, p)
            pos.append(float(np.median(e[:, 0])))
            ang.append(float(np.median(e[:, 1])))

        def cell(v: list[tuple[float, float]]) -> str:
            values = [a for a, _ in v]
            stds = [b for _, b in v]
            spread = f" ({statistics.stdev(values):.3f})" if len(values) > 1 else ""
            return f"{statistics.mean(values):.3f} +- {statistics.mean(stds):.3f}{spread}"

        rows.append(
            [
                f"{n} ({len(picks)} draw{'s' if len(picks) > 1 else ''})",
                cell(scale),
                cell(mu),
                f"{np.mean(pos) * 1e3:.2f} mm, {math.degrees(float(np.mean(ang))):.2f} deg",
            ]
        )
        print(f"convergence: {n} pushes done", file=sys.stderr)
    return rows


def audit(data: Path) -> list[list[str]]:
    """What the reader finds in each set of the data: repairs, the force's sign, the probe's distance."""
    from pushcli.config import load_object
    from pushcli.data import check_outline, find_pushes, read_push
    from pushcli.runner.import_mcube import PROBE_RADIUS, TOLERANCE

    groups: dict[tuple[str, str], list[Any]] = {}
    for source in find_pushes([data]):
        push = read_push(source)
        groups.setdefault((str(push.meta["surface"]), str(push.meta["shape"])), []).append(push)
    rows = []
    for (surface, shape), pushes in sorted(groups.items()):
        outline = load_object(OBJECTS / SHAPES[shape]).shape
        fits = [check_outline(push, outline, PROBE_RADIUS, TOLERANCE) for push in pushes]
        order = ("_out_of_order", "_duplicates")  # the time-order repairs (the plausibility checks: bench/glitches.py)
        in_time = [{k: v for k, v in push.repairs.items() if k.endswith(order)} for push in pushes]
        repaired = [n for n in (sum(v for k, v in r.items() if k.startswith("object_pose")) for r in in_time) if n]
        others = sum(v for r in in_time for k, v in r.items() if not k.startswith("object_pose"))
        verdicts = {v: sum(push.force == v for push in pushes) for v in ("reaction", "applied", "contradicts")}
        shares = [push.force_check["agree_share"] for push in pushes if push.force == "reaction"]
        distance = [f.median_distance for f in fits if not math.isnan(f.median_distance)]
        gaps = [f.closest_gap for f in fits if not math.isnan(f.closest_gap)]
        rows.append(
            [
                f"{surface} {shape}",
                str(len(pushes)),
                f"{len(repaired)}"
                + (f" ({min(repaired)}-{max(repaired)} each)" if repaired else "")
                + f"; other streams {others} samples",
                ", ".join(f"{k} {n}" for k, n in verdicts.items() if n)
                + (f" (share along the motion {min(shares):.2f}-{max(shares):.2f})" if shares else ""),
                f"{np.median(distance) * 1e3:.1f} mm" if distance else "-",
                f"{max(f.deepest_depth for f in fits) * 1e3:+.1f} mm",
                f"{max(gaps) * 1e3:.1f} mm" if gaps else "-",
            ]
        )
    return rows


AUDIT_HEADER = (
    "set",
    "pushes",
    "with object poses dropped",
    "force as recorded",
    "probe centre to outline, median",
    "deepest inside",
    "closest approach, farthest push",
)
AUDIT_NOTE = (
    "The probe radius is import's default; the depth smoothed as import smooths it. Object poses "
    "dropped: out of order or repeated timestamps (the fewest that leave the rest in order). Force: "
    "`reaction` (recorded on the probe, negated on import), `contradicts` (written as recorded, not "
    "trusted); the share is that of pushing samples whose force points along the probe's motion. "
    "Closest approach: how near the probe centre comes to the outline grown by the radius while the "
    "object moves (negative: inside), for the push where it stays farthest; import refuses a push "
    "whose probe never comes within 3 mm (an outline too small, or in another frame)."
)


def transcript(data: Path, folder: Path) -> str:
    """README's console example, run as a user runs it: import the val pushes, fit train, replay one."""
    exe = Path(sys.executable).parent / "pushcli"
    val = sorted((data / "plywood-rect1" / "val").glob("*.json"))
    if not exe.exists() or not val:
        return ""
    obj = "configs/objects/mcube-rect1.yaml"
    one = f"logs/mcube-val/{val[0].stem}.mcap"
    commands = [
        f"pushcli import mcube $DATA/plywood-rect1/val --object {obj} -o logs/mcube-val",
        f"pushcli fit $DATA/plywood-rect1/train --object {obj} -o logs/rect1-plywood.fit.yaml",
        f"pushcli replay {one} --belief logs/rect1-plywood.fit.yaml --predictor paper --open-loop "
        "-o logs/val-0.replay.mcap",
    ]
    work = folder / "console"
    (work / "configs" / "objects").mkdir(parents=True)
    (work / obj).write_text((ROOT / obj).read_text())
    return console.run(commands, work, {"DATA": str(data.resolve())}, shorten=("pushcli import",))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=ROOT.parent / "shared" / "data" / "mit-push")
    parser.add_argument("--figures", type=Path, default=None, help="write one figure per set here")
    parser.add_argument("--fit", default="m_max_scale,finger_mu", help="what pushcli fit fits")
    parser.add_argument("--only", default=None, help="run only the sets whose name contains this")
    parser.add_argument("--draws", type=int, default=5, help="random subsets per size in the convergence table")
    parser.add_argument("--no-convergence", action="store_true")
    parser.add_argument(
        "--quick",
        action="store_true",
        help="only the data audit and README's console example (real-data.md, real-console.md)",
    )
    parser.add_argument(
        "--limit", type=int, default=None, help="score only the first N pushes of each set (a quick subset)"
    )
    parser.add_argument("--results", type=Path, default=None, help="results file (default bench/results/real.md)")
    args = parser.parse_args()
    if not args.data.is_dir():
        sys.exit(f"no data at {args.data}: get the MIT push dataset (README, Real pushes) and pass --data DIR")
    fitted = tuple(args.fit.split(","))
    if args.quick:
        found = Tables("real-data", "make bench-real-quick")
        found.table(
            AUDIT_HEADER, audit(args.data), "What the reader found in the data (`pushcli import mcube`'s checks)."
        )
        found.text(AUDIT_NOTE)
        found.write()
        console = Tables("real-console", "make bench-real-quick")
        with tempfile.TemporaryDirectory() as tmp:
            console.text(transcript(args.data, Path(tmp)))
        console.write()
        return
    tables = Tables("real", "make bench-real")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        scored = [
            run_set(spec, folder, fitted, args.figures)
            for spec in sets(args.data, args.limit)
            if args.only is None or args.only in spec["name"]
        ]
    title = f"Fitted: {', '.join(fitted)}; replay --predictor paper, contact from geometry."
    tables.table(SETS_HEADER, [r for r, _ in scored], title)
    tables.text(SETS_NOTE)
    title = "Matched metrics: NMSE of the whole push, and 0.2 s windows reset to the recorded pose."
    tables.table(matched.HEADER, [m for _, m in scored], title)
    tables.text(matched.NOTE)
    if not args.no_convergence:
        converged = convergence(args.data, fitted, args.draws)
        if converged is not None:
            tables.table(
                ("fit pushes", "m_max_scale", "finger mu", "val median (open loop)"),
                converged,
                "How the fit converges: plywood rect1, fits on n random train pushes, scored open loop on val "
                "(batched model).",
            )
            tables.text(
                "Value: the mean over draws +- the mean reported std; in brackets the spread (std) of the "
                "values over the draws."
            )
    if (args.only is None and args.limit is None and not args.no_convergence) or args.results is not None:
        tables.write(args.results)


if __name__ == "__main__":
    main()
