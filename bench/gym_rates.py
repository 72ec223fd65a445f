"""Physics rate against fidelity: what each ``sim.rate`` does to the simulator's agreement with the exact
quasi-static oracle, to the pushes, and to the Gymnasium environment's speed. Asserts nothing.

Run with ``make bench-gym-rates`` (``--results``: writes bench/results/gym-rates.md; ``--quick`` for a
short run). For each physics rate:

1. every case of tests/sim/test_oracle.py (both parametrised tests: the paper's boxes and the
   hexagon, and the other shapes, masses and friction; tests/sim/oracle.py) pushed at that rate and
   replayed on the oracle, each error as a fraction of the tests' tolerance (2 mm + 3 % of the travel;
   max(1 deg, 5 % of the rotation)); a case passes when every assertion of the tests holds, the
   finger sticking throughout included (the oracle assumes it);
2. the shipped push trial (configs/trials/push-icetea.yaml) with its own object and with each
   object of bench/objects/ (its start and goal: the arm reaches every face at both for all of
   them), pushed by the pushing program: whether it runs cleanly (no SimulationError), its success
   and final errors;
3. ``pushcli.gym.PushEnv(physics_rate=r)``: env steps per second under seeded random actions (the
   step calls timed; resets not), and replaying the pushing program's actions of an episode at 600 Hz
   (the finger mostly in contact: physics costs more there), the best of interleaved rounds, relative
   to 600 Hz.

The recommended default is the lowest rate that passes every oracle case and runs every push cleanly.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from tables import Tables

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "sim"))  # the oracle and its cases, as the tests run them

from oracle import BOX_CASES, SHAPE_CASES, OraclePush, box_trial, oracle_push, shape_trial  # noqa: E402

RATES = (600, 480, 360, 300, 240, 180, 150, 120)  # Hz
CANDIDATES = (360, 240)  # Hz: every oracle case, even in a --quick run
TRIAL = ROOT / "configs" / "trials" / "push-icetea.yaml"
HELD_OUT = sorted((ROOT / "bench" / "objects").glob("*.yaml"))
OBJECTS = [("icetea (shipped trial)", None), *((p.stem, p) for p in HELD_OUT)]
SHAPE_NAMES = ("pentagon", "bar 3 x 15 cm, long side", "bar 15 x 3 cm, short side")
ENV_STEPS = 200  # per timed run: 20 s of simulated time at 10 Hz control
EXPERT_STEPS = 300  # at most, of the pushing program's episode (the demo's push reaches the goal in 26 s)


@dataclass
class Case:
    label: str
    make: Callable[..., Any]
    obj: str
    offset: float
    theta: float


@dataclass
class Outcome:
    """One oracle case at one rate."""

    case: Case
    push: OraclePush | None = None
    error: str = ""

    @property
    def passes(self) -> bool:
        return self.push is not None and self.push.passes

    @property
    def within(self) -> bool:
        """Both errors within the tests' tolerance (the other assertions aside)."""
        pos, ang = self.fractions()
        return pos <= 1.0 and ang <= 1.0  # False for nan

    def fractions(self) -> tuple[float, float]:
        """Position and angle error over the tests' tolerance (nan where there is no contact)."""
        p = self.push
        if p is None or not p.touched:
            return math.nan, math.nan
        return p.position_error / p.position_tolerance, p.angle_error / p.angle_tolerance

    def why(self) -> str:
        """What fails: the first of the tests' assertions that does not hold."""
        p = self.push
        if p is None:
            return self.error
        if not p.touched:
            return "no contact"
        if not p.sticking:
            return "finger slips"
        pos, ang = self.fractions()
        if pos > 1:
            return "position"
        if ang > 1:
            return "angle"
        return "" if p.travel > 0.03 else "travel"


def oracle_cases() -> list[Case]:
    assert len(SHAPE_NAMES) == len(SHAPE_CASES)
    cases = [Case(f"{o} {1000 * d:+.0f} mm", box_trial, o, d, t) for o, d, t in BOX_CASES]
    cases += [
        Case(f"{n} {1000 * d:+.0f} mm", shape_trial, s, d, t)
        for n, (s, d, t) in zip(SHAPE_NAMES, SHAPE_CASES, strict=True)
    ]
    return cases


def run_case(case: Case, rate: float) -> Outcome:
    try:
        return Outcome(case, oracle_push(case.make(case.obj, case.theta, f"sim.rate={rate}"), case.offset))
    except Exception as exc:  # a benchmark reports, it does not stop
        return Outcome(case, error=f"{type(exc).__name__}: {exc}".splitlines()[0][:60])


def run_push(obj: Path | None, rate: float) -> dict[str, Any]:
    import pushcli
    from pushcli.errors import SimulationError

    overrides: dict[str, Any] = {"sim.rate": rate}
    if obj is not None:
        overrides["object"] = str(obj)
    started = time.perf_counter()
    try:
        result = pushcli.run(pushcli.load_trial(TRIAL, overrides))
    except SimulationError as exc:
        return {"error": str(exc), "wall": time.perf_counter() - started}
    m = result.metrics
    assert m is not None
    return {
        "success": bool(result.success),
        "position": m.final_position_error_m,
        "angle": m.final_angle_error_rad,
        "sim": result.summary.get("sim_time_s"),
        "wall": time.perf_counter() - started,
    }


def env_speed(rate: float, steps: int, seed: int = 0) -> tuple[float, int]:
    """Env steps per second (step calls only) under seeded random actions; episodes a SimulationError ended."""
    from pushcli.gym import PushEnv

    env = PushEnv(physics_rate=rate)
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    spent, failures = 0.0, 0
    for _ in range(steps):
        action = rng.uniform(-1.0, 1.0, 2).astype(np.float32)
        t = time.perf_counter()
        _, _, terminated, truncated, info = env.step(action)
        spent += time.perf_counter() - t
        if terminated or truncated:
            failures += info.get("failure") is not None
            env.reset(seed=int(rng.integers(2**31)))
    env.close()
    return steps / spent, failures


def expert_actions(steps: int, seed: int = 0) -> list[np.ndarray]:
    """The pushing program's actions in an episode at 600 Hz (up to ``steps``): a push in contact."""
    from pushcli.gym import PushEnv

    env = PushEnv(physics_rate=600, expert=True)
    _, info = env.reset(seed=seed)
    actions = []
    for _ in range(steps):
        action = info["expert_action"]
        actions.append(action)
        _, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    env.close()
    return actions


def replay_speed(rate: float, actions: list[np.ndarray], seed: int = 0) -> tuple[float, int, int]:
    """Env steps per second (step calls only) replaying recorded actions from the same reset; the steps
    done (until the episode ends) and how many of them end touching the object."""
    from pushcli.gym import PushEnv

    env = PushEnv(physics_rate=rate)
    env.reset(seed=seed)
    spent, done, touching = 0.0, 0, 0
    for action in actions:
        t = time.perf_counter()
        _, _, terminated, truncated, info = env.step(action)
        spent += time.perf_counter() - t
        done += 1
        touching += bool(info["touching"])
        if terminated or truncated:
            break
    env.close()
    return done / spent, done, touching


def damper_number(rate: float) -> float:
    """The finger's D dt / m at this rate (its explicit spring-damper is unstable above 2)."""
    from pushcli.config import load_trial

    finger = load_trial(TRIAL).robot.finger
    return finger.damping / (rate * finger.mass)


def fmt(x: float, digits: int = 2) -> str:
    return "-" if math.isnan(x) else f"{x:.{digits}f}"


def worst(outcomes: list[Outcome], which: int) -> str:
    found = [(o.fractions()[which], o.case.label) for o in outcomes if not math.isnan(o.fractions()[which])]
    if not found:
        return "-"
    value, label = max(found)
    return f"{fmt(value)} ({label})"


def load() -> str:
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rates", type=float, nargs="+", default=list(RATES), help="physics rates (Hz)")
    parser.add_argument("--quick", action="store_true", help="3 oracle cases and 3 pushes per rate (all at 360, 240)")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds of the env's speed")
    parser.add_argument("--env-steps", type=int, default=ENV_STEPS)
    parser.add_argument("--results", type=Path, nargs="?", const=ROOT / "bench" / "results" / "gym-rates.md")
    args = parser.parse_args()
    rates = [int(r) if float(r).is_integer() else r for r in args.rates]
    full = not args.quick and tuple(rates) == RATES and args.rounds >= 3 and args.env_steps >= ENV_STEPS
    command = "make bench-gym-rates" if full else "python bench/gym_rates.py " + " ".join(sys.argv[1:])
    tables = Tables("gym-rates", command)
    loaded = load()
    started = time.perf_counter()

    cases = oracle_cases()
    oracle: dict[float, list[Outcome]] = {}
    for rate in rates:
        some = cases if rate in CANDIDATES or not args.quick else cases[::4]
        oracle[rate] = [run_case(c, rate) for c in some]
        print(f"oracle {rate} Hz: {sum(o.passes for o in oracle[rate])}/{len(some)} pass", file=sys.stderr, flush=True)
    oracle_time = time.perf_counter() - started

    objects = OBJECTS if not args.quick else [OBJECTS[0], *(o for o in OBJECTS if o[0] == "heavy-grippy")]
    pushes: dict[float, list[dict[str, Any]]] = {}
    for rate in rates:
        pushes[rate] = [run_push(path, rate) for _, path in objects]
        clean = sum("error" not in p for p in pushes[rate])
        print(f"pushes {rate} Hz: {clean}/{len(objects)} clean", file=sys.stderr, flush=True)
    push_time = time.perf_counter() - started - oracle_time

    speed: dict[float, float] = {}
    failures: dict[float, int] = {}
    pushing: dict[float, float] = {}
    replayed: dict[float, str] = {}
    actions = expert_actions(EXPERT_STEPS)
    for _ in range(args.rounds):
        for rate in rates:
            sps, failed = env_speed(rate, args.env_steps)
            speed[rate] = max(speed.get(rate, 0.0), sps)
            failures[rate] = failed
            sps, done, touching = replay_speed(rate, actions)
            pushing[rate] = max(pushing.get(rate, 0.0), sps)
            replayed[rate] = f"{done} / {touching}"
    speed_time = time.perf_counter() - started - oracle_time - push_time
    reference = speed.get(600)

    def clean(rate: float) -> bool:
        return all("error" not in p for p in pushes[rate])

    def oracle_ok(rate: float) -> bool:
        return len(oracle[rate]) == len(cases) and all(o.passes for o in oracle[rate])

    def ratio(rate: float) -> str:
        return f"{speed[rate] / reference:.2f}x" if reference else "-"

    good = [r for r in rates if oracle_ok(r) and clean(r)]
    chosen = min(good) if good else None

    rows = []
    for rate in rates:
        out = oracle[rate]
        rows.append(
            [
                f"{rate} Hz",
                f"{sum(o.passes for o in out)} / {len(out)}",
                f"{sum(o.within for o in out)} / {len(out)}",
                f"{sum(o.push is not None and o.push.touched and o.push.sticking for o in out)} / {len(out)}",
                worst(out, 0),
                worst(out, 1),
                f"{sum('error' not in p for p in pushes[rate])} / {len(objects)}",
                f"{sum(bool(p.get('success')) for p in pushes[rate])} / {len(objects)}",
                f"{speed[rate]:.0f}",
                ratio(rate),
                f"{pushing[rate] / pushing[600]:.2f}x" if 600 in pushing else "-",
                ("**yes** (recommended)" if rate == chosen else "yes") if rate in good else "no",
            ]
        )
    tables.table(
        [
            "physics rate",
            "oracle cases passed",
            "errors within tolerance",
            "finger sticks",
            "worst position error / tolerance",
            "worst angle error / tolerance",
            "pushes run cleanly",
            "pushes reach the goal",
            "env steps/s, random actions",
            "against 600 Hz",
            "a push replayed, against 600 Hz",
            "passes all",
        ],
        rows,
        "Per physics rate: the oracle cases of tests/sim/test_oracle.py (a case passes when every "
        "assertion of the tests holds: both errors within tolerance, the finger sticking throughout, "
        "over 3 cm of travel), the shipped push trial with each object, and the environment's speed "
        f"(best of {args.rounds} interleaved rounds of {args.env_steps} random-action steps, and of the "
        "pushing program's actions replayed: below).",
    )
    if chosen is not None:
        tables.text(
            f"Recommended default physics rate: **{chosen} Hz**, the lowest rate that passes every oracle case "
            f"within the tests' tolerance and runs every push cleanly"
            + (
                f"; its env steps are {speed[chosen] / reference:.2f}x as fast as at 600 Hz under random actions, "
                f"{pushing[chosen] / pushing[600]:.2f}x on a push replayed."
                if reference and 600 in pushing
                else "."
            )
        )
    else:
        tables.text("No rate measured passes every oracle case and runs every push cleanly.")
    lenient = [r for r in rates if len(oracle[r]) == len(cases) and all(o.within for o in oracle[r]) and clean(r)]
    if lenient and min(lenient) != chosen:
        tables.text(
            f"Counting the errors alone (not the tests' other assertions, the finger's sticking among them), "
            f"the lowest rate within tolerance on every case that runs every push cleanly is {min(lenient)} Hz."
        )

    header = ["case", *(f"{r} Hz" for r in rates)]
    detail = []
    for case in cases:
        row = [case.label]
        for rate in rates:
            found = [o for o in oracle[rate] if o.case is case]
            if not found:
                row.append("")
                continue
            o = found[0]
            pos, ang = o.fractions()
            why = o.why()
            row.append(f"{fmt(pos)} / {fmt(ang)}" + (f" **{why}**" if why else ""))
        detail.append(row)
    tables.table(
        header,
        detail,
        "Each oracle case: position / angle error as a fraction of the tests' tolerance, and the assertion "
        "that fails, if one does ('finger slips': the simulated finger slid on the object during the push, "
        "where the oracle, and the tests, need it to stick). The finger's spring-damper is integrated "
        "explicitly: D dt / m = "
        + ", ".join(f"{damper_number(r):.2f} at {r} Hz" for r in rates)
        + " (unstable above 2).",
    )

    detail = []
    for i, (name, _) in enumerate(objects):
        row = [name]
        for rate in rates:
            p = pushes[rate][i]
            if "error" in p:
                row.append(f"**error**: {p['error']}")
            else:
                mark = "" if p["success"] else "**missed** "
                row.append(f"{mark}{1000 * p['position']:.1f} mm, {math.degrees(p['angle']):.1f} deg")
        detail.append(row)
    tables.table(
        ["object", *(f"{r} Hz" for r in rates)],
        detail,
        "Each push (the shipped trial's start and goal, the pushing program, seed 0): the final position "
        "and angle error, or the SimulationError that stopped the run; 'missed': not within 1 cm and 5 deg.",
    )
    tables.table(
        [
            "physics rate",
            "physics steps per env step",
            "env steps/s, random actions",
            "against 600 Hz",
            "episodes a failure ended",
            "env steps/s, a push replayed",
            "against 600 Hz",
            "replayed steps / touching",
        ],
        [
            [
                f"{r} Hz",
                f"{r / 10:g}",
                f"{speed[r]:.0f}",
                ratio(r),
                failures[r],
                f"{pushing[r]:.0f}",
                f"{pushing[r] / pushing[600]:.2f}x" if 600 in pushing else "-",
                replayed[r],
            ]
            for r in rates
        ],
        f"The environment's speed: `PushEnv(physics_rate=r)`, {args.env_steps} steps of uniform random actions "
        "(numpy Generator, seed 0; the same actions at every rate) timed around `step`, the best of "
        f"{args.rounds} rounds that interleave the rates; episodes ended by a SimulationError (the random finger "
        "sank into the object) in the last round. 'A push replayed': the pushing program's actions in "
        f"an episode at 600 Hz ({len(actions)} steps, `PushEnv(expert=True)`, seed 0), replayed open-loop from the "
        "same reset at each rate without the program, timed the same way, until the episode ends; how many "
        "steps it ran and how many of them ended with the finger touching the object.",
    )
    tables.text(
        f"The run took {(time.perf_counter() - started) / 60:.1f} min (oracle {oracle_time:.0f} s, pushes "
        f"{push_time:.0f} s, env speed {speed_time:.0f} s). The machine's load average (1, 5, 15 min) was "
        f"{loaded} at the start and {load()} at the end ({os.cpu_count()} cores): speed measured while other "
        "processes load it is not the code's own; the ratios were measured together."
    )
    if args.results is not None:
        tables.write(args.results)


if __name__ == "__main__":
    main()
