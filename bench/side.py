"""pushcli's speed side by side with the Push-T peer, as ratios measured in one run. Asserts nothing.

Run with ``make bench`` (which makes the peer's virtualenv ``.venv-pusht``), or
``python bench/side.py --peer .venv-pusht/bin/python``. This machine's speed drifts 2-3x from run
to run, so only ratios measured together mean anything: rounds interleave the peer (gym-pusht, in
its own process and virtualenv: it pins pymunk 6) with pushcli's runs, and each figure is the best
of the rounds. pushcli's runs are timed around the run itself (``wall_time_s`` of its summary, as
``pushcli push`` reports it; no process start-up), the peer's around its step loop.

Figures: the real-time factor of a push trial (the demo, and the coffee box to the same goal), and
of the simulator alone on a scripted push (``pushcli simulate configs/trials/predict-icetea.yaml``:
the world, sensors and log, no robot side) with its physics steps per second (``sim.rate`` times
simulated seconds). The Fast core issue's bars: a push trial at >= 0.12x the peer's real-time
factor (goal 0.25x); the simulator at >= 2.3x the peer's physics steps per second (goal 3x).
Then where a push's wall time goes, in microseconds per fingertip sample: the fused filter, the
controller and push program, the world's steps, the sensors and the log; a sweep's fixed cost per
trial and its speed-up on 2 workers; the log's volume per simulated minute. With ``--before REV``
(``make bench BEFORE=REV``) the same runs with the code of a git revision, interleaved, as ratios.

``make bench`` (``--startup``: bench/run.py's start-up, real-time and throughput figures first, 3 rounds)
writes bench/results/speed.md, with the machine's load average before and after: speed measured
while other processes load the machine is not the code's. A smaller run writes only with ``--results``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from tables import Tables

ROOT = Path(__file__).resolve().parents[1]
TRIALS = ROOT / "configs" / "trials"


def peer(python: str, steps: int) -> dict[str, Any]:
    out = subprocess.run(
        [python, str(ROOT / "bench" / "peer.py"), "--steps", str(steps), "--rounds", "1"],
        capture_output=True,
        text=True,
        check=True,
    )
    result: dict[str, Any] = json.loads(out.stdout)
    return result


def ours() -> dict[str, Callable[[Path], dict[str, Any]]]:
    from pushcli.config import load_trial, parse_override
    from pushcli.runner.push import push
    from pushcli.runner.simulate import simulate

    demo = load_trial(TRIALS / "push-icetea.yaml")
    coffee = load_trial(TRIALS / "push-icetea.yaml", [parse_override(f"object={ROOT}/configs/objects/coffee.yaml")])
    scripted = load_trial(TRIALS / "predict-icetea.yaml")

    def plain(summary: Any) -> dict[str, Any]:
        """A summary as JSON data: today's typed one, or the plain dict of older code (``--before``)."""
        return summary.to_json() if hasattr(summary, "to_json") else dict(summary)

    return {
        "push demo (icetea)": lambda out: plain(push(demo, out, demo.seed)) | {"rate": demo.sim.rate},
        "push coffee": lambda out: plain(push(coffee, out, coffee.seed)) | {"rate": coffee.sim.rate},
        "simulator alone": lambda out: plain(simulate(scripted, out, scripted.seed)) | {"rate": scripted.sim.rate},
    }


def breakdown(tables: Tables) -> None:
    """Where a push's wall time goes, per fingertip sample: each part timed around its calls in one
    run of the demo push (timers patched onto the classes, removed after; they add a little)."""
    import time

    from pushcli.config import load_trial
    from pushcli.log.writer import LogWriter
    from pushcli.robot.predict.fused import FusedPredictor
    from pushcli.robot.programs.program import ArmProgram
    from pushcli.runner.push import push
    from pushcli.sim.sensors import Camera, FingertipSensor
    from pushcli.sim.world import World

    parts = {
        "filter, per fingertip sample": [(FusedPredictor, "on_fingertip")],
        "filter, camera poses": [(FusedPredictor, "on_camera")],
        "controller and push program": [(ArmProgram, "command")],
        "world step (600 Hz)": [(World, "step")],
        "sensors and log (this process)": [(FingertipSensor, "measure"), (Camera, "capture"), (LogWriter, "_add")],
    }
    spent = dict.fromkeys(parts, 0.0)
    saved = []

    def timed(name: str, method: Callable[..., Any]) -> Callable[..., Any]:
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            start = time.perf_counter()
            try:
                return method(*args, **kwargs)
            finally:
                spent[name] += time.perf_counter() - start

        return wrapper

    for name, targets in parts.items():
        for cls, attr in targets:
            saved.append((cls, attr, getattr(cls, attr)))
            setattr(cls, attr, timed(name, getattr(cls, attr)))
    trial = load_trial(TRIALS / "push-icetea.yaml")
    try:
        with tempfile.TemporaryDirectory() as folder:
            summary = push(trial, Path(folder) / "run.mcap", trial.seed).to_json()
    finally:
        for cls, attr, method in saved:
            setattr(cls, attr, method)
    samples = summary["sim_time_s"] * trial.robot.sensors.fingertip.rate
    rows = [[name, f"{1e6 * seconds / samples:.0f}", f"{seconds:.2f}"] for name, seconds in spent.items()]
    title = (
        f"Where a push's time goes (the demo, {summary['sim_time_s']:.1f} s simulated in "
        f"{summary['wall_time_s']:.2f} s; each part timed around its calls):"
    )
    tables.table(("part", "us per fingertip sample", "s"), rows, title)


def before(tree: Path, name: str, out: Path) -> dict[str, Any]:
    """One of :func:`ours`' runs with the code of another checkout (``tree``), in a process of its own."""
    found = subprocess.run(
        [sys.executable, str(Path(__file__).resolve()), "--one", name, "--out", str(out)],
        capture_output=True,
        text=True,
        check=True,
        env=os.environ | {"PYTHONPATH": str(tree)},
    )
    result: dict[str, Any] = json.loads(found.stdout)
    return result


def checkout(revision: str, folder: Path) -> Path:
    """A git worktree of ``revision`` (the code before the Fast core issue) in ``folder``."""
    tree = folder / "before"
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", "--force", str(tree), revision],
        capture_output=True,
        check=True,
    )
    return tree


def sweep_overhead(tables: Tables, folder: Path, rounds: int) -> None:
    """12 short predict trials as a sweep on 1 worker and on 2 (best of interleaved rounds): the
    speed-up, and the fixed cost per trial (the sweep's wall time less the trials' own)."""
    import csv

    from pushcli.sweep.run import sweep

    spec = folder / "overhead.yaml"
    spec.write_text(
        f"base: {TRIALS / 'predict-icetea.yaml'}\n"
        "trials: 12\nseed: 0\n"
        "vary:\n"
        "  time_limit: {grid: [8.0]}\n"
        "  start: {uniform: {low: [0.55, 0.04, -0.05], high: [0.55, 0.08, 0.05]}}\n"
    )
    best: dict[int, tuple[float, float]] = {}
    for r in range(rounds):
        for workers in (1, 2):
            out = folder / f"sweep-{workers}-{r}"
            summary = sweep(spec, folder=out, workers=workers).to_json()
            with open(out / "results.csv") as f:
                own = sum(float(row["wall_time_s"]) for row in csv.DictReader(f))
            if workers not in best or summary["wall_time_s"] < best[workers][0]:
                best[workers] = (summary["wall_time_s"], own)
    (one, own), (two, _) = best[1], best[2]
    fixed = (one - own) / 12 * 1000
    tables.text(
        f"A sweep of 12 predict trials of 8 s simulated (best of {rounds} interleaved rounds): 1 worker "
        f"{one:.2f} s, 2 workers {two:.2f} s: {one / two:.2f}x (bar 1.7x); the fixed cost per trial on 1 worker "
        f"(the sweep's time less the trials' own) {fixed:.0f} ms."
    )


def log_volume(tables: Tables, folder: Path) -> None:
    """MB of log per simulated minute of the demo push, for each choice of what a log keeps."""
    from pushcli.config import load_trial
    from pushcli.runner.push import push

    trial = load_trial(TRIALS / "push-icetea.yaml")
    rows = []
    for keep in ("full", "lean", "summary"):
        out = folder / f"volume-{keep}.mcap"
        summary = push(trial, out, trial.seed, keep=keep).to_json()  # type: ignore[arg-type]
        rows.append([f"`{keep}`", f"{out.stat().st_size / 1e6 / (summary['sim_time_s'] / 60.0):.2f}"])
    tables.table(("log keeps", "MB per simulated minute"), rows, "The log's volume, the demo push (lz4):")


def side_by_side(tables: Tables, p: dict[str, Any], best: dict[str, dict[str, Any]], rounds: int) -> None:
    """pushcli's runs beside the peer's: real-time factors and physics steps per second, as ratios."""
    rows = [
        [
            "peer: gym-pusht PushT-v0 (no table friction, sensors or log)",
            f"{p['realtime_factor']:.1f}x",
            f"{p['physics_steps_per_s'] / 1e3:.1f}k",
            "",
        ]
    ]
    for run_name, s in best.items():
        factor = s["sim_time_s"] / s["wall_time_s"]
        steps = s["sim_time_s"] * s["rate"] / s["wall_time_s"]
        if run_name.startswith("push"):
            against = f"{factor / p['realtime_factor']:.3f}x its real-time factor (bar 0.12x, goal 0.25x)"
        else:
            against = f"{steps / p['physics_steps_per_s']:.2f}x its physics steps/s (bar 2.3x, goal 3x)"
        rows.append([run_name, f"{factor:.1f}x", f"{steps / 1e3:.1f}k", against])
    title = f"Side by side with the Push-T peer (best of {rounds} interleaved rounds):"
    tables.table(("run", "real-time factor", "physics steps/s", "against the peer"), rows, title)


def against_before(tables: Tables, revision: str, old: dict[str, dict[str, Any]], best: dict[str, Any]) -> None:
    rows = []
    for run_name, s in old.items():
        then = s["sim_time_s"] / s["wall_time_s"]
        now = best[run_name]["sim_time_s"] / best[run_name]["wall_time_s"]
        rows.append([run_name, f"{then:.1f}x", f"{now / then:.2f}x"])
    title = f"Against the code of {revision} (the same rounds, interleaved):"
    tables.table(("run", "real-time factor then", "faster now"), rows, title)


def rounds_of(args: argparse.Namespace, folder: Path) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """The interleaved rounds: the peer, pushcli's runs, and (``--before``) the revision's; the best of each."""
    runs = ours()
    best: dict[str, dict[str, Any]] = {}
    old: dict[str, dict[str, Any]] = {}

    def keep(table: dict[str, dict[str, Any]], name: str, summary: dict[str, Any]) -> None:
        if name not in table or summary["wall_time_s"] < table[name]["wall_time_s"]:
            table[name] = summary

    tree = checkout(args.before, folder) if args.before else None
    try:
        for r in range(args.rounds):
            found = peer(args.peer, args.peer_steps)
            if "peer" not in best or found["wall_s"] < best["peer"]["wall_s"]:
                best["peer"] = found
            for run_name, run in runs.items():
                keep(best, run_name, run(folder / f"{r}.mcap"))
                if tree is not None:
                    keep(old, run_name, before(tree, run_name, folder / f"before-{r}.mcap"))
            print(f"round {r + 1} of {args.rounds} done", file=sys.stderr)
    finally:
        if tree is not None:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], check=False)
    return best.pop("peer"), best, old


def load() -> str:
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peer", default=str(ROOT / ".venv-pusht" / "bin" / "python"), help="the peer's python")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--peer-steps", type=int, default=1000)
    parser.add_argument(
        "--before", metavar="REV", help="also time this git revision's code (a worktree), interleaved, as ratios"
    )
    parser.add_argument("--startup", action="store_true", help="bench/run.py's figures first (make bench)")
    parser.add_argument("--results", type=Path, default=None, help="results file (default bench/results/speed.md)")
    parser.add_argument("--one", help=argparse.SUPPRESS)  # one run, its summary as JSON (for --before)
    parser.add_argument("--out", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(ours()[args.one](args.out)))
        return
    if not Path(args.peer).exists():
        sys.exit(f"no peer at {args.peer}: make bench creates it (.venv-pusht with gym-pusht)")
    full = args.startup and args.rounds >= 3 and args.peer_steps >= 1000
    command = "make bench" + (f" BEFORE={args.before}" if args.before else "")
    tables = Tables("speed", command if full else "python bench/side.py " + " ".join(sys.argv[1:]))
    loaded = load()
    if args.startup:
        from run import measure

        measure(tables)
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        p, best, old = rounds_of(args, folder)
        side_by_side(tables, p, best, args.rounds)
        if old:
            against_before(tables, args.before, old, best)
        breakdown(tables)
        sweep_overhead(tables, folder, 2)
        log_volume(tables, folder)
    tables.text(
        f"The machine's load average (1, 5, 15 min) was {loaded} at the start and {load()} at the end "
        f"({os.cpu_count()} cores): figures measured while other processes load it are not the code's own."
    )
    if full or args.results is not None:
        tables.write(args.results)


if __name__ == "__main__":
    main()
