"""Digests of the logs of fixed trials, to hold a change to the same logs message for message.

``tests/runner/golden_logs.json`` holds, per case and topic, the number of messages and a SHA-256
of their log times, publish times and bytes (``/summary`` without its wall time and file paths).
A run's arithmetic does not go through BLAS or LAPACK (``pushcli/model/_linalg.py``), so the
digests do not depend on the kernel OpenBLAS picks for the CPU: they were made, and pass, with
``OPENBLAS_CORETYPE`` unset, Haswell, Zen, SkylakeX, Cooperlake, Sandybridge, Nehalem and Prescott
(docs/reproducibility.md#across-blas-kernels-the-same-bits); test_golden_logs.py runs one case
under Sandybridge and Haswell. They do depend on the C library's ``cos``, ``sin`` and ``atan2``,
numpy's own vectorised functions (``np.hypot``, ``np.exp``, ...) and pymunk's build.

A change that should leave the logs alone must leave them; one that changes the arithmetic on
purpose regenerates them, from the code before the change and after, and says so (which topics
moved, and by how much)::

    .venv/bin/python tests/runner/golden.py --update
"""

from __future__ import annotations

import argparse
import ctypes
import hashlib
import json
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from mcap.reader import make_reader

from pushcli.config import load_trial, parse_override
from pushcli.runner.explore import explore
from pushcli.runner.predict import predict
from pushcli.runner.push import push
from pushcli.runner.replay import replay
from pushcli.runner.simulate import simulate

CONFIGS = Path(__file__).resolve().parents[2] / "configs" / "trials"
DIGESTS = Path(__file__).with_name("golden_logs.json")
#: What a summary holds that differs between two runs of the same trial: the clock and the paths.
UNSTABLE = ("wall_time_s", "log", "estimates_file", "source")

Runner = Callable[[Any, Path, int], dict[str, Any]]


def replayed(run: Runner, **options: Any) -> Runner:
    """A case that runs ``run`` into a log beside ``out`` and replays that log into ``out``."""

    def task(trial: Any, out: Path, seed: int) -> dict[str, Any]:
        source = out.with_name(out.stem + "-source.mcap")
        run(trial, source, seed)
        return replay(source, out, **options)

    return task


#: case -> (trial file, overrides, the task that runs it)
CASES: dict[str, tuple[str, list[str], Runner]] = {
    "push-icetea": ("push-icetea.yaml", [], push),
    "predict-icetea-paper": ("predict-icetea.yaml", [], predict),
    "predict-icetea-fused": ("predict-icetea.yaml", ["predictor.type=fused"], predict),
    "explore-icetea": ("explore-icetea.yaml", [], lambda trial, out, seed: explore(trial, out, seed)),
    "simulate-poke-coffee": ("poke-coffee.yaml", [], simulate),
    "replay-predict-fused-5hz": ("predict-icetea.yaml", [], replayed(predict, predictor="fused", camera_rate=5.0)),
    "replay-push-open-loop": ("push-icetea.yaml", [], replayed(push, open_loop=True, contact="geometry")),
}


def digest(path: Path) -> dict[str, list[Any]]:
    """Topic -> [message count, SHA-256 of its messages in file order]."""
    hashes: dict[str, Any] = {}
    counts: dict[str, int] = {}
    with open(path, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(log_time_order=False):
            data = message.data
            if channel.topic == "/summary":
                summary = json.loads(data)
                for key in UNSTABLE:
                    summary.pop(key, None)
                data = json.dumps(summary, sort_keys=True).encode()
            h = hashes.setdefault(channel.topic, hashlib.sha256())
            h.update(message.log_time.to_bytes(8, "little") + message.publish_time.to_bytes(8, "little"))
            h.update(len(data).to_bytes(8, "little") + data)
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    return {topic: [counts[topic], h.hexdigest()] for topic, h in sorted(hashes.items())}


def run_case(name: str, folder: Path) -> dict[str, list[Any]]:
    """Run one case into ``folder`` and return its log's digest."""
    config, sets, task = CASES[name]
    trial = load_trial(CONFIGS / config, [parse_override(s) for s in sets])
    out = folder / f"{name}.mcap"
    task(trial, out, trial.seed)
    return digest(out)


def openblas_kernel() -> str | None:
    """The kernel OpenBLAS runs in this process (``OPENBLAS_CORETYPE``'s, or its own pick for the
    CPU); None where numpy's BLAS is not OpenBLAS or its library cannot be asked (not Linux)."""
    config = getattr(np, "__config__", None)
    blas = str(getattr(config, "CONFIG", {}).get("Build Dependencies", {}).get("blas", {}).get("name", ""))
    maps = Path("/proc/self/maps")
    if "openblas" not in blas.lower() or not maps.exists():
        return None
    libraries = {line.split()[-1] for line in maps.read_text().splitlines() if "openblas" in line.lower()}
    for library in sorted(p for p in libraries if p.startswith("/")):
        for name in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename", "openblas_get_corename"):
            get = getattr(ctypes.CDLL(library), name, None)
            if get is not None:
                get.restype = ctypes.c_char_p
                return str(get().decode())
    return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--update", action="store_true", help=f"rewrite {DIGESTS.name} from this code's logs")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        found = {name: run_case(name, Path(folder)) for name in CASES}
    if args.update:
        DIGESTS.write_text(json.dumps(found, indent=1) + "\n")
        print(f"wrote {DIGESTS}")
        return
    stored = json.loads(DIGESTS.read_text())
    changed = [
        f"{name} {topic}" for name in CASES for topic in found[name] if found[name][topic] != stored[name].get(topic)
    ]
    print("\n".join(changed) if changed else "every log as stored")
    sys.exit(1 if changed else 0)


if __name__ == "__main__":
    main()
