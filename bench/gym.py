"""The Gymnasium environment's speed side by side with gym-pusht, as ratios measured in one run. Asserts nothing.

Run with ``make bench-gym`` (``make bench`` runs it too; both make the peer's virtualenv
``.venv-pusht``), or ``python bench/gym.py --peer .venv-pusht/bin/python``. As in bench/side.py,
only ratios measured together mean anything on a machine whose speed drifts 2-3x: each round runs
the peer (gym-pusht ``PushT-v0``, bench/peer.py in its own process and virtualenv), then each of
pushcli's environments; a figure is the best of ``--rounds`` interleaved rounds. Every run is timed
around its step loop only (after the environment is made and reset), resets on termination or
truncation included; actions are drawn from a seeded ``numpy.random.Generator``, uniform in the
action space; no log is written.

Figures: env steps per second of ``pushcli.gym.PushEnv()`` (the shipped ice tea push, 360 Hz
physics, 10 Hz control: 36 physics steps and 12 fingertip samples per env step) against the peer's
(10 Hz control over 100 Hz physics), as the ratio pushcli / peer; the same for ``expert=True``
(the pushing program's action computed every step, the random action applied) and for the trial's
own physics rate (600 Hz). Then vectorised: ``gymnasium.vector.AsyncVectorEnv`` of 8 workers and
``SyncVectorEnv`` of 8 against one env, env steps per second summed over the envs, and (unless
``--no-variants``) the async settings that decide how it scales: shared memory, the start method,
the autoreset mode, an empty ``info``. The bars (Gymnasium issue): one env at >= 0.5x the peer's
env steps per second (goal 1x); 8 async workers at >= 1.7x one env on this 2-core machine.

``--results`` writes bench/results/gym.md (``make bench-gym``), with the commit and the machine's
load average before and after.
"""

from __future__ import annotations

import argparse
import functools
import multiprocessing
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
from side import load, peer
from tables import RESULTS, Tables

from pushcli.gym.env import PushEnv

ROOT = Path(__file__).resolve().parents[1]
WORKERS = 8
#: The vector env settings ``make bench-gym`` measures first, and docs recommend: fork workers
#: (they start in a fraction of a second and need no importable ``__main__``), shared memory.
ASYNC_DEFAULT: dict[str, Any] = {"context": "fork", "shared_memory": True}
#: The async settings tried beside the default (each differs from it in one thing).
VARIANTS: dict[str, dict[str, Any]] = {
    "shared_memory=False": {"shared_memory": False},
    'context="spawn"': {"context": "spawn"},
    'context="forkserver"': {"context": "forkserver"},
    'autoreset_mode="SameStep"': {"autoreset_mode": "SameStep"},
    "copy=False": {"copy": False},
    "max_concurrency=2": {"max_concurrency": 2},
    "info emptied (a wrapper)": {"empty_info": True},
}
SINGLE: dict[str, dict[str, Any]] = {
    "PushEnv() (360 Hz physics)": {},
    "PushEnv(expert=True) (360 Hz)": {"expert": True},
    "PushEnv(physics_rate=None) (the trial's 600 Hz)": {"physics_rate": None},
}


class EmptyInfo(gymnasium.Wrapper):  # type: ignore[type-arg]
    """The environment with ``info`` emptied: what the vector env's info traffic costs."""

    def reset(self, **kwargs: Any) -> Any:
        obs, _ = self.env.reset(**kwargs)
        return obs, {}

    def step(self, action: Any) -> Any:
        obs, reward, terminated, truncated, _ = self.env.step(action)
        return obs, reward, terminated, truncated, {}


def make_env(empty_info: bool = False, **kwargs: Any) -> gymnasium.Env:  # type: ignore[type-arg]
    env = PushEnv(**kwargs)
    return EmptyInfo(env) if empty_info else env


def one_env(kwargs: dict[str, Any], steps: int, seed: int) -> dict[str, Any]:
    """``steps`` env steps of one PushEnv under seeded random actions, resetting when an episode ends."""
    start = time.perf_counter()
    env = PushEnv(**kwargs)
    env.reset(seed=seed)
    made = time.perf_counter() - start
    space = env.action_space
    actions = np.random.default_rng(seed).uniform(space.low, space.high, size=(steps, *space.shape))
    actions = actions.astype(np.float32)
    episodes = 0
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
            episodes += 1
    wall = time.perf_counter() - start
    per_step = env.trial.sim.rate / env.control_rate
    env.close()
    return {"env_steps": steps, "wall_s": wall, "start_s": made, "episodes_ended": episodes, "per_step": per_step}


def _ceiling_worker(steps: int, seed: int, ready: Any, out: Any) -> None:
    env = PushEnv()
    env.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(steps, 2)).astype(np.float32)
    ready.wait()
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    out.put(time.perf_counter() - start)


def ceiling(steps: int, seed: int) -> dict[str, Any]:
    """The machine's own ceiling: one PushEnv in each of ``os.cpu_count()`` processes, no vector env,
    started together; env steps/s summed over them (the slowest one's wall time)."""
    context = multiprocessing.get_context("fork")
    n = os.cpu_count() or 1
    ready, out = context.Barrier(n + 1), context.Queue()
    each = max(steps // n, 1)
    workers = [context.Process(target=_ceiling_worker, args=(each, seed + i, ready, out)) for i in range(n)]
    start = time.perf_counter()
    for worker in workers:
        worker.start()
    ready.wait()
    made = time.perf_counter() - start
    walls = [out.get() for _ in workers]
    for worker in workers:
        worker.join()
    return {"env_steps": each * n, "wall_s": max(walls), "start_s": made}


def vector_env(kind: str, settings: dict[str, Any], steps: int, seed: int) -> dict[str, Any]:
    """``steps`` env steps (summed over the envs) of 8 PushEnvs (``kind`` async or sync), or ``workers``."""
    options = dict(settings)
    workers = options.pop("workers", WORKERS)
    steps = max(steps // workers, 1)
    factory = functools.partial(make_env, empty_info=options.pop("empty_info", False))
    start = time.perf_counter()
    if kind == "async":
        envs: gymnasium.vector.VectorEnv = gymnasium.vector.AsyncVectorEnv(
            [factory] * workers, **(ASYNC_DEFAULT | options)
        )
    else:
        envs = gymnasium.vector.SyncVectorEnv([factory] * workers, **options)
    try:
        envs.reset(seed=seed)
        made = time.perf_counter() - start
        space = envs.action_space
        actions = np.random.default_rng(seed).uniform(space.low, space.high, size=(steps, *space.shape))
        actions = actions.astype(np.float32)
        start = time.perf_counter()
        for action in actions:
            envs.step(action)
        wall = time.perf_counter() - start
    finally:
        envs.close()
    return {"env_steps": steps * workers, "wall_s": wall, "start_s": made}


def runs(args: argparse.Namespace) -> dict[str, Callable[[int], dict[str, Any]]]:
    """Every run of a round, by row name, in the order a round runs them."""
    found: dict[str, Callable[[int], dict[str, Any]]] = {
        "peer": lambda r: peer_run(args.peer, args.steps),
    }
    for name, kwargs in SINGLE.items():
        found[name] = functools.partial(one_env, kwargs, args.steps)
    vector_steps = args.vector_steps
    found[f"AsyncVectorEnv, {WORKERS} workers (fork, shared memory)"] = functools.partial(
        vector_env, "async", {}, vector_steps
    )
    found[f"SyncVectorEnv, {WORKERS} envs"] = functools.partial(vector_env, "sync", {}, vector_steps)
    found[f"the machine's ceiling: one PushEnv in each of {os.cpu_count()} processes"] = functools.partial(
        ceiling, args.vector_steps
    )
    if args.variants:
        for name, settings in VARIANTS.items():
            found[f"AsyncVectorEnv {WORKERS}: {name}"] = functools.partial(vector_env, "async", settings, vector_steps)
        found["AsyncVectorEnv, 2 workers"] = functools.partial(vector_env, "async", {"workers": 2}, vector_steps)
    return found


def peer_run(python: str, steps: int) -> dict[str, Any]:
    found = peer(python, steps)
    return {"env_steps": found["steps"], "wall_s": found["wall_s"], "physics_steps": found["physics_steps"]}


def rounds_of(args: argparse.Namespace) -> dict[str, dict[str, Any]]:
    """The interleaved rounds; the best (shortest per env step) of each run."""
    best: dict[str, dict[str, Any]] = {}
    for r in range(args.rounds):
        for name, run in runs(args).items():
            found = run(r)
            found["per_s"] = found["env_steps"] / found["wall_s"]
            if name not in best or found["per_s"] > best[name]["per_s"]:
                best[name] = found
        print(f"round {r + 1} of {args.rounds} done", file=sys.stderr)
    return best


def single_table(tables: Tables, best: dict[str, dict[str, Any]], args: argparse.Namespace) -> None:
    p = best["peer"]
    substeps = p["physics_steps"] / p["env_steps"]
    rows = [
        [
            "peer: gym-pusht PushT-v0 (100 Hz physics; no table friction, sensors or log)",
            f"{p['per_s']:.0f}",
            f"{substeps:.0f}",
            f"{p['per_s'] * substeps / 1e3:.1f}k",
            "",
        ]
    ]
    for name in SINGLE:
        s = best[name]
        per_step = s["per_step"]
        rows.append(
            [
                name,
                f"{s['per_s']:.0f}",
                f"{per_step:.0f}",
                f"{s['per_s'] * per_step / 1e3:.1f}k",
                f"{s['per_s'] / p['per_s']:.3f}x",
            ]
        )
    title = (
        f"One environment, {args.steps} env steps at 10 Hz control under seeded random actions (best of "
        f"{args.rounds} interleaved rounds; bar 0.5x the peer's env steps/s, goal 1x):"
    )
    header = ("run", "env steps/s", "physics steps per env step", "physics steps/s", "against the peer")
    tables.table(header, rows, title)


def vector_table(tables: Tables, best: dict[str, dict[str, Any]], args: argparse.Namespace) -> None:
    one_name = next(iter(SINGLE))
    one = best[one_name]["per_s"]
    top = next(best[n]["per_s"] for n in best if "ceiling" in n)
    rows = [[f"one {one_name}", f"{one:.0f}", "1.00x", f"{one / top:.2f}x", f"{best[one_name]['start_s']:.2f}"]]
    names = [n for n in best if "ceiling" in n] + [n for n in best if "VectorEnv" in n]
    for name in names:
        s = best[name]
        rate = s["per_s"]
        rows.append([name, f"{rate:.0f}", f"{rate / one:.2f}x", f"{rate / top:.2f}x", f"{s['start_s']:.2f}"])
    title = (
        f"Vectorised: {args.vector_steps} env steps a run, summed over the envs ({args.vector_steps // WORKERS} "
        f"vector steps of {WORKERS}), against one env (the first row, the same rounds); bar {WORKERS} async workers "
        f"at >= 1.7x one env on {os.cpu_count()} cores. "
        "Start-up: making the envs and their first reset (not in the rate):"
    )
    tables.table(("run", "env steps/s", "against one env", "against the ceiling", "start-up s"), rows, title)
    if args.variants:
        tables.text(
            f"The ceiling row is no vector env: one PushEnv in each of {os.cpu_count()} processes started together "
            f"(what the cores give this env). Each `AsyncVectorEnv {WORKERS}: ...` row differs from the default "
            '(context "fork", shared memory, copy=True, autoreset "NextStep", the env\'s own info) in that one '
            "setting; info emptied: a wrapper returns {} as info, the cost of sending and batching it."
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peer", default=str(ROOT / ".venv-pusht" / "bin" / "python"), help="the peer's python")
    parser.add_argument("--steps", type=int, default=1000, help="env steps per round of one env (and the peer)")
    parser.add_argument("--vector-steps", type=int, default=2000, help="env steps per round of a vector env (all envs)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--no-variants", dest="variants", action="store_false", help="only the default async settings")
    parser.add_argument(
        "--results", type=Path, nargs="?", const=RESULTS / "gym.md", help="write the tables (bench/results/gym.md)"
    )
    args = parser.parse_args()
    if not Path(args.peer).exists():
        sys.exit(f"no peer at {args.peer}: make bench-gym creates it (.venv-pusht with gym-pusht)")
    full = args.rounds >= 3 and args.steps >= 1000 and args.vector_steps >= 2000 and args.variants
    tables = Tables("gym", "make bench-gym" if full else "python bench/gym.py " + " ".join(sys.argv[1:]))
    loaded = load()
    best = rounds_of(args)
    single_table(tables, best, args)
    vector_table(tables, best, args)
    tables.text(
        f"The machine's load average (1, 5, 15 min) was {loaded} at the start and {load()} at the end "
        f"({os.cpu_count()} cores): figures measured while other processes load it are not the code's own."
    )
    if args.results is not None:
        tables.write(args.results)


if __name__ == "__main__":
    main()
