"""Benchmarks: command start-up times and model throughput. Prints figures; asserts nothing.

Run with ``make bench``, which runs these first and then bench/side.py's ratios into the same file
(bench/results/speed.md); alone, ``python bench/run.py`` prints them and writes them only with
``--results PATH``. The bar for ``pushcli --help`` is 0.5 s (issue: CLI skeleton).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from tables import Tables

ROOT = Path(__file__).resolve().parents[1]
PUSHCLI = str(Path(sys.executable).with_name("pushcli"))


def wall(argv: list[str], repeat: int) -> tuple[float, float]:
    """Median and worst wall time (s) of running a command ``repeat`` times (after one warm-up)."""
    subprocess.run(argv, cwd=ROOT, capture_output=True, check=True)
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(argv, cwd=ROOT, capture_output=True, check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times), max(times)


def rate(fn, n: int, repeat: int = 5) -> float:  # type: ignore[no-untyped-def]
    """Best evaluations per second of ``fn()`` computing ``n`` results."""
    best = min(_timed(fn) for _ in range(repeat))
    return n / best


def _timed(fn) -> float:  # type: ignore[no-untyped-def]
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def realtime(tables: Tables) -> None:
    """Real-time factor of the default scripted push: the run itself, and the whole process."""
    import tempfile

    from pushcli.config import load_trial
    from pushcli.runner.simulate import simulate

    trial_file = ROOT / "configs" / "trials" / "predict-icetea.yaml"
    trial = load_trial(trial_file)
    with tempfile.TemporaryDirectory() as folder:
        # Timed around the whole call: the log is finished (index written, file renamed) too.
        runs = []
        for i in range(5):
            start = time.perf_counter()
            summary = simulate(trial, Path(folder) / f"run{i}.mcap", 0)
            runs.append((time.perf_counter() - start, summary))
        elapsed, best = min(runs, key=lambda r: r[0])
        median = statistics.median(r[0] for r in runs)
        start = time.perf_counter()
        subprocess.run(
            [PUSHCLI, "simulate", str(trial_file), "-o", str(Path(folder) / "cli.mcap")],
            capture_output=True,
            check=True,
        )
        process = time.perf_counter() - start
    sim = best.sim_time_s
    nx, ny = trial.sim.support_grid
    rows = [
        ["the run (sim, sensors, log): best of 5", f"{sim / elapsed:.1f}x", ">= 50x"],
        ["the run: median of 5", f"{sim / median:.1f}x", ""],
        ["the whole process, start-up included", f"{sim / process:.1f}x", ""],
    ]
    title = f"`pushcli simulate` of {trial.name} ({sim:.1f} s simulated, {trial.sim.rate:g} Hz, {nx}x{ny} support):"
    tables.table(("", "real-time factor", "bar"), rows, title)


def logging_cost(tables: Tables) -> None:
    """Share of a scripted run's wall time spent on its log, and reading a 60 s log back."""
    import tempfile

    from pushcli.config import load_trial, parse_override
    from pushcli.log import writer as log_writer
    from pushcli.log.reader import read_log
    from pushcli.runner.simulate import simulate

    trial = load_trial(ROOT / "configs" / "trials" / "predict-icetea.yaml")

    def best(runs: int) -> float:
        times = []
        with tempfile.TemporaryDirectory() as folder:
            for i in range(runs):
                start = time.perf_counter()
                simulate(trial, Path(folder) / f"r{i}.mcap", 0)
                times.append(time.perf_counter() - start)
        return min(times)

    with_log = best(5)
    saved = {name: getattr(log_writer.LogWriter, name) for name in ("__init__", "_add", "flush", "close", "set_scene")}

    def quiet_init(self, path, *args, **kwargs):  # type: ignore[no-untyped-def]
        self.path = path
        self._closed = True
        self._dropped = log_writer.KEEPS["full"]  # the run records (and here discards) everything

    log_writer.LogWriter.__init__ = quiet_init  # type: ignore[method-assign]
    log_writer.LogWriter._add = lambda self, *a: None  # type: ignore[method-assign]
    log_writer.LogWriter.flush = lambda self: None  # type: ignore[method-assign]
    log_writer.LogWriter.close = lambda self: self.path  # type: ignore[method-assign]
    log_writer.LogWriter.set_scene = lambda self, renderer: None  # type: ignore[method-assign]
    try:
        without = best(5)
    finally:
        for name, method in saved.items():
            setattr(log_writer.LogWriter, name, method)
    share = 100 * (1 - without / with_log)
    long_trial = load_trial(
        ROOT / "configs" / "trials" / "predict-icetea.yaml",
        [parse_override("time_limit=60"), parse_override("finger_path=[{to: [0.449, -0.199], speed: 0.0015}]")],
    )
    with tempfile.TemporaryDirectory() as folder:
        log = Path(folder) / "long.mcap"
        simulate(long_trial, log, 0)
        start = time.perf_counter()
        subprocess.run([PUSHCLI, "analyze", str(log)], capture_output=True, check=True)
        analyze_s = time.perf_counter() - start
        start = time.perf_counter()
        read_log(log)
        read_s = time.perf_counter() - start
    rows = [
        ["the log's share of a scripted run's wall time (best of 5 with and without it)", f"{share:.1f} %", "<= 15 %"],
        ["`pushcli analyze` of a 60 s log (reading alone)", f"{analyze_s:.2f} s ({read_s:.2f} s)", "< 2 s"],
    ]
    tables.table(("", "measured", "bar"), rows, "The log's cost:")


def startup(tables: Tables) -> None:
    """Wall time of short commands, process start-up included."""
    rows = []
    for label, argv in [
        ("pushcli --help", [PUSHCLI, "--help"]),
        ("pushcli --version", [PUSHCLI, "--version"]),
        ("pushcli validate configs", [PUSHCLI, "validate", "configs"]),
        (
            "pushcli model icetea ...",
            [PUSHCLI, "model", "configs/objects/icetea.yaml", "--contact", "-0.045", "0.01", "--push", "0.02", "0"],
        ),
    ]:
        median, worst = wall(argv, 10)
        rows.append([f"`{label}`", f"{median:.3f} s", f"{worst:.3f} s", "< 0.5 s" if label == "pushcli --help" else ""])
    tables.table(("command", "median of 10", "worst", "bar"), rows, "Start-up (wall time of the whole command):")


def throughput(tables: Tables) -> None:
    """The model's batched numpy functions: results per second, best of 5."""
    from pushcli.model.contact import finger_contact
    from pushcli.model.kinematics import object_twist
    from pushcli.model.limit_surface import polygon_mean_distance

    rng = np.random.default_rng(0)
    n = 1_000_000
    c = np.stack([np.full(n, -0.045), rng.uniform(-0.04, 0.04, n)], axis=-1)
    v = np.stack([rng.uniform(0.001, 0.03, n), rng.uniform(-0.03, 0.03, n)], axis=-1)
    normal = np.broadcast_to([-1.0, 0.0], (n, 2))
    hexagon = 0.0605 * np.stack([np.cos(np.arange(6) * np.pi / 3), np.sin(np.arange(6) * np.pi / 3)], axis=-1)
    rows = [
        ["`object_twist` (eq. 16)", f"{rate(lambda: object_twist(c, v, 0.0344), n) / 1e6:.2f} M/s"],
        [
            "`finger_contact` (eqs. 19-20)",
            f"{rate(lambda: finger_contact(c, normal, v, 0.0344, 0.693, 0.567), n) / 1e6:.2f} M/s",
        ],
        ["polygon `m_max` (hexagon)", f"{rate(lambda: polygon_mean_distance(hexagon), 1, 50) / 1e3:.2f} k/s"],
    ]
    tables.table(("function", "results per second"), rows, "Model throughput (batched numpy, best of 5):")


def measure(tables: Tables) -> None:
    """Every figure of this file into ``tables``."""
    startup(tables)
    realtime(tables)
    logging_cost(tables)
    throughput(tables)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=None, help="write the tables here (make bench: speed.md)")
    args = parser.parse_args()
    tables = Tables("speed", "python bench/run.py " + " ".join(sys.argv[1:]))
    measure(tables)
    if args.results is not None:
        tables.write(args.results)


if __name__ == "__main__":
    main()
