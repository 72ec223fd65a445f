"""What the import checks drop on every push of a dataset copy, and how near the rest comes to each bound.

For each push (plywood rect1 train and val, the ABS files of each shape) it reads the file as
``pushcli import mcube`` does (:func:`pushcli.data.read_push`, then
:func:`pushcli.data.drop_inside` with the shape's object config) and counts the samples each
check drops (docs/import-checks.md). For the kept samples it gives the largest ratio of each
check's measure to its bound over the set (1 would be dropped): how much room the bounds leave on
clean data. Where a set had drops, it fits that set with the checks on and off (``pushcli fit``'s
:func:`pushcli.runner.fit.run_fit`) and gives both fits' values.

Usage: ``python bench/glitches.py --data DATA`` (``make bench-import-checks``); writes
``bench/results/import-checks.md``.
"""

from __future__ import annotations

import argparse
import functools
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from tables import ROOT, Tables

from pushcli.config import load_object
from pushcli.data import PROBE_RADIUS, Push, drop_inside, mcube, read_push
from pushcli.data import glitches as g
from pushcli.data.checks import outline_depths

OBJECTS = ROOT / "configs" / "objects"
KINDS = [f"{stream}_{kind}" for stream, kinds in g.KINDS.items() for kind in kinds]
TOLERANCE = 0.003  # m: import mcube's outline tolerance (pushcli.runner.import_mcube.TOLERANCE)


def sets(data: Path) -> list[tuple[str, str, list[Path]]]:
    """``(name, object config, files)`` for each set of the copy."""
    ply = data / "plywood-rect1"
    out = [(f"plywood rect1 {part}", "mcube-rect1", sorted((ply / part).glob("*.json"))) for part in ("train", "val")]
    for shape in ("ellip1", "ellip3", "hex", "rect1"):
        out.append((f"abs {shape}", f"mcube-{shape}", sorted((data / "abs" / "train").glob(f"*shape={shape}_*.h5"))))
    return [s for s in out if s[2]]


def margins(push: Push, outline: object) -> dict[str, float]:
    """Each check's measure over its bound, the largest over the kept samples (< 1: kept)."""
    tip, obj, wrench = push.tip, push.obj, push.wrench
    dt_tip, dt_obj = g.period(tip[:, 0]), g.period(obj[:, 0])
    v_push = g.moving_speed(tip[:, 1:3], dt_tip)
    bound = g.speed_bound(v_push)
    theta = np.unwrap(obj[:, 3])
    turn = g.turn_bound(theta, dt_obj)
    n_tip, n_obj = np.arange(len(tip)), np.arange(len(obj))  # kept samples in file order (a lower bound on their span)
    _, _, distance, _ = outline_depths(tip, obj, outline, PROBE_RADIUS)  # type: ignore[arg-type]
    inside_bound = min(TOLERANCE + g.BURST_LATE * v_push, g.INSIDE_CEILING)
    spikes_dev = g.deviation(wrench[:, 1:3])
    _, force_bound = g.force_spikes(wrench[:, 1:3])

    def step(t: np.ndarray, n: np.ndarray, values: np.ndarray, dt: float, limit: float) -> float:
        rate = np.sqrt(np.sum(np.diff(values, axis=0) ** 2, axis=1)) / np.maximum(np.diff(t), np.diff(n) * dt)
        return float(rate.max() / limit)

    return {
        "tip speed": float(g.deviation(tip[:, 1:3]).max() / dt_tip / bound),
        "tip step": step(tip[:, 0], n_tip, tip[:, 1:3], dt_tip, bound),
        "object speed": float(g.deviation(obj[:, 1:3]).max() / dt_obj / bound),
        "object step": step(obj[:, 0], n_obj, obj[:, 1:3], dt_obj, bound),
        "angle": float(g.deviation(theta[:, None]).max() / dt_obj / turn),
        "angle step": step(obj[:, 0], n_obj, theta[:, None], dt_obj, turn),
        "force spike": float(spikes_dev.max() / force_bound),
        "force range": float(np.hypot(wrench[:, 1], wrench[:, 2]).max() / g.FORCE_CEILING),
        "inside": float((PROBE_RADIUS - distance).max() / inside_bound),
        "angle deviation (rad)": float(g.deviation(theta[:, None]).max()),
        "object pose held (poses)": float(held(obj[:, 1:4])),
        "tip held (samples)": float(held(tip[:, 1:3])),
    }


def held(values: np.ndarray) -> int:
    """The longest run of bit-identical rows (1: no row repeats the one before)."""
    same = np.concatenate([[False], np.all(values[1:] == values[:-1], axis=1)])
    return int(np.bincount(np.cumsum(~same)).max())


def values(path: Path, push: Push) -> str:
    """The magnitudes of the force samples the checks dropped (tared as the file's force is), or ``-``."""
    every = read_push(path, glitch_checks=False)
    gone = every.wrench[~np.isin(every.wrench[:, 0], push.wrench[:, 0])]
    return ", ".join(f"{v:.1f}" for v in np.hypot(gone[:, 1], gone[:, 2])) or "-"


def fit_both(files: list[Path], object_file: Path) -> list[list[object]]:
    """Fit ``files`` with the checks on and off: the fitted values and final errors of each, and their difference."""
    from pushcli.runner.fit import run_fit

    found: list[list[float]] = []
    original = mcube.read_push
    for checks in (True, False):
        mcube.read_push = functools.partial(original, glitch_checks=checks)  # what fit's reader calls
        try:
            summary, result, _, _ = run_fit(files, object_file)
        finally:
            mcube.read_push = original
        p = result.parameters
        found.append([p.m_max_scale, p.finger_mu, 1000 * p.radius, 1000 * summary.final_error.fit.position_median_m])
    rows: list[list[object]] = [
        [label, *(f"{v:.8g}" for v in values)] for label, values in zip(("on", "off"), found, strict=True)
    ]
    rows.append(["on - off", *(f"{a - b:+.2g}" for a, b in zip(*found, strict=True))])
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, required=True, help="the dataset copy (plywood-rect1/, abs/)")
    parser.add_argument("--results", type=Path, default=None, help="where to write (bench/results/import-checks.md)")
    parser.add_argument("--no-fit", action="store_true", help="skip fitting the sets that had drops")
    args = parser.parse_args()
    tables = Tables("import-checks", "make bench-import-checks")
    per_file: list[list[object]] = []
    per_set: list[list[object]] = []
    room: list[list[object]] = []
    raw: list[list[object]] = []
    dropped_sets: list[tuple[str, list[Path], Path]] = []
    names = ["tip speed", "tip step", "object speed", "object step", "angle", "angle step", "force spike"]
    names += ["force range", "inside"]
    plain = ["angle deviation (rad)", "object pose held (poses)", "tip held (samples)"]
    for name, config, files in sets(args.data):
        outline = load_object(OBJECTS / f"{config}.yaml").shape
        totals = dict.fromkeys(KINDS, 0)
        samples = [0, 0, 0]
        worst = dict.fromkeys(names + plain, 0.0)
        for path in files:
            push = drop_inside(read_push(path), outline, PROBE_RADIUS, TOLERANCE)
            found = {key: push.repairs[key] for key in KINDS}
            for key, n in found.items():
                totals[key] += n
            samples = [a + b for a, b in zip(samples, (len(push.tip), len(push.obj), len(push.wrench)), strict=True)]
            for key, value in margins(push, outline).items():
                worst[key] = max(worst[key], value)
            drops = ", ".join(f"{key} {n}" for key, n in found.items() if n) or "0"
            short = path.name.removeprefix("motion_surface=")
            per_file.append([name, short, len(push.obj), len(push.wrench), drops, values(path, push)])
        per_set.append([name, len(files), *samples, *(totals[key] or "" for key in KINDS)])
        room.append([name, *(f"{worst[key]:.2f}" for key in names)])
        raw.append([name, f"{worst[plain[0]]:.4f}", *(f"{worst[key]:.0f}" for key in plain[1:])])
        if any(totals.values()):
            dropped_sets.append((name, files, OBJECTS / f"{config}.yaml"))
    tables.table(
        ["set", "pushes", "tip samples", "object poses", "force samples", *KINDS],
        per_set,
        "Samples each check drops, per set (blank: none). Samples are those kept.",
    )
    tables.table(
        ["set", *names],
        room,
        "How near the kept samples come to each bound: the largest measure / bound over the set "
        "(a sample at 1 or more would be dropped, a step refused).",
    )
    tables.table(
        ["set", *plain],
        raw,
        "The largest deviation of the object's angle from its running median, and the longest runs of "
        "bit-identical object poses and tip samples (1: none repeats the one before), over the set:",
    )
    tables.table(
        ["set", "push", "object poses", "force samples", "dropped", "dropped forces (N, tared)"],
        per_file,
        "Every push (samples kept):",
    )
    if not args.no_fit:
        for name, files, object_file in dropped_sets:
            tables.table(
                ["checks", "m_max_scale", "finger_mu", "probe radius (mm)", "median final error, fitted (mm)"],
                fit_both(files, object_file),
                f"`pushcli fit` on {name} ({len(files)} pushes), with the checks on and off:",
            )
    tables.write(args.results)


if __name__ == "__main__":
    main()
