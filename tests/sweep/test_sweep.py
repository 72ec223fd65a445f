"""`pushcli sweep`: the plan (grids, draws, resample), the table, executors, failures, kill and resume."""

from __future__ import annotations

import csv
import importlib.util
import json
import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import load_sweep
from pushcli.config.types import TrialSpec
from pushcli.errors import ConfigError
from pushcli.summaries import RunSummary
from pushcli.sweep.plan import plan_sweep, trial_seed
from pushcli.sweep.results import ResultsTable, read_rows
from pushcli.sweep.run import run_trial, sweep

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
PREDICT = CONFIGS / "trials" / "predict-icetea.yaml"
PUSH = CONFIGS / "trials" / "push-icetea.yaml"
runner = CliRunner()

# Short predict trials (the finger has not reached the box yet after 2 s): a fraction of a second each.
TINY = f"""\
base: {PREDICT}
trials: 3
seed: 1
vary:
  time_limit: {{grid: [2.0]}}
  robot.sensors.camera.rate: {{grid: [5, 15]}}
  start: {{uniform: {{low: [0.55, 0.04, -0.1], high: [0.55, 0.08, 0.1]}}}}
"""


def write(tmp_path: Path, text: str, name: str = "sweep.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def table(folder: Path) -> list[dict[str, str]]:
    with open(folder / "results.csv", encoding="utf-8", newline="") as file:
        return list(csv.DictReader(file))


def without_times(rows: list[dict[str, str]]) -> list[dict[str, str]]:
    return [{k: v for k, v in row.items() if k != "wall_time_s"} for row in rows]


# --- the plan ---------------------------------------------------------------------------------


def test_grids_expand_as_a_product_of_the_samples(tmp_path: Path) -> None:
    text = f"""\
base: {PREDICT}
trials: 4
seed: 3
vary:
  robot.sensors.camera.rate: {{grid: [5, 15]}}
  predictor.type: {{grid: [paper, fused, paper]}}
  start: {{uniform: {{low: [0.54, 0.04, -0.1], high: [0.56, 0.08, 0.1]}}}}
"""
    plan = plan_sweep(load_sweep(write(tmp_path, text)))
    assert [p.id for p in plan.trials] == list(range(2 * 3 * 4))
    # id = point * trials + sample, the first grid key slowest (README, docs/config.md#sweeps)
    points = [(r, t) for r in (5, 15) for t in ("paper", "fused", "paper")]
    for p in plan.trials:
        rate, kind = points[p.id // 4]
        assert p.values["robot.sensors.camera.rate"] == rate and p.values["predictor.type"] == kind
        assert p.trial is not None and p.trial.robot.sensors.camera.rate == rate and p.trial.predictor.type == kind
        # every grid point runs the same samples
        assert p.values["start"] == plan.trials[p.id % 4].values["start"]
        assert p.trial.name == f"predict-icetea-{p.id:04d}"
        assert p.trial.seed == p.seed == trial_seed(3, p.id % 4)  # one noise seed per sample
    assert len({tuple(plan.trials[i].values["start"]) for i in range(4)}) == 4


def test_the_same_sweep_seed_draws_the_same_trials(tmp_path: Path) -> None:
    spec = load_sweep(write(tmp_path, TINY))
    first, again = plan_sweep(spec), plan_sweep(spec)
    assert [(p.values, p.seed) for p in first.trials] == [(p.values, p.seed) for p in again.trials]
    assert first.fingerprint() == again.fingerprint()
    other = plan_sweep(replace(spec, seed=2))
    assert [p.values["start"] for p in other.trials] != [p.values["start"] for p in first.trials]
    assert other.fingerprint() != first.fingerprint()
    # more samples keep the first ones
    longer = plan_sweep(replace(spec, trials=5))
    assert [p.values["start"] for p in longer.trials[:3]] == [p.values["start"] for p in first.trials[:3]]


def test_each_kind_draws_what_it_says(tmp_path: Path) -> None:
    text = f"""\
base: {PUSH}
trials: 40
seed: 0
vary:
  object: {{cycle: [{CONFIGS}/objects/icetea.yaml, {CONFIGS}/objects/coffee.yaml]}}
  controller.speed: {{choice: [0.01, 0.02]}}
  start: {{uniform: {{low: [0.50, 0.00, -0.2], high: [0.60, 0.10, 0.2]}}}}
  goal: {{relative: {{to: start, distance: [0.10, 0.20], heading: 0.5, turn: [-0.3, 0.3]}}}}
"""
    plan = plan_sweep(load_sweep(write(tmp_path, text)))
    speeds = set()
    for p in plan.trials:
        assert p.values["object"].endswith(("icetea.yaml", "coffee.yaml")[p.id % 2])  # cycle: i mod n
        speeds.add(p.values["controller.speed"])
        x, y, theta = p.values["start"]
        assert 0.50 <= x <= 0.60 and 0.0 <= y <= 0.10 and -0.2 <= theta <= 0.2
        gx, gy, gtheta = p.values["goal"]
        distance, turn = p.derived["goal.distance"], p.derived["goal.turn"]
        assert "goal.heading" not in p.derived  # a number is fixed, not drawn
        assert 0.10 <= distance <= 0.20 and -0.3 <= turn <= 0.3
        assert math.isclose(gx, x + distance * math.cos(0.5), abs_tol=1e-8)
        assert math.isclose(gy, y + distance * math.sin(0.5), abs_tol=1e-8)
        assert math.isclose(gtheta, theta + turn, abs_tol=1e-8)
    assert speeds == {0.01, 0.02}


def test_a_pose_relative_to_the_base_trials_start(tmp_path: Path) -> None:
    text = f"base: {PUSH}\ntrials: 5\nvary:\n  goal: {{relative: {{to: start, distance: 0.1, heading: [0.0, 1.0]}}}}\n"
    plan = plan_sweep(load_sweep(write(tmp_path, text)))
    for p in plan.trials:  # push-icetea starts at (0.55, 0.05, 0)
        h = p.derived["goal.heading"]
        np.testing.assert_allclose(p.values["goal"], [0.55 + 0.1 * math.cos(h), 0.05 + 0.1 * math.sin(h), 0])


def bench_sample(n: int, seed: int) -> list[dict[str, Any]]:
    spec = importlib.util.spec_from_file_location("bench_push", ROOT / "bench" / "push.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.sample(n, seed)  # type: ignore[no-any-return]


def test_push_random_is_the_control_benchmark() -> None:
    """configs/sweeps/push-random.yaml draws bench/push.py's trials: same objects, starts and goals."""
    spec = load_sweep(CONFIGS / "sweeps" / "push-random.yaml")
    assert spec.trials == 200
    plan = plan_sweep(replace(spec, trials=24))
    for p, expected in zip(plan.trials, bench_sample(24, 0), strict=True):
        assert Path(p.values["object"]).stem == expected["object"]
        np.testing.assert_allclose(p.values["start"], expected["start"], atol=1e-8)
        np.testing.assert_allclose(p.values["goal"], expected["goal"], atol=1e-8)
        assert p.trial is not None and p.trial.time_limit == 120.0


def test_resample_redraws_what_the_checks_refuse(tmp_path: Path) -> None:
    # About a third of these starts put the box off the table (y < -0.6) or out of the arm's reach.
    text = f"""\
base: {PUSH}
trials: 10
resample: {{attempts: 200, reachable: [start, goal]}}
vary:
  start: {{uniform: {{low: [0.40, -0.75, -3.0], high: [0.80, 0.30, 3.0]}}}}
"""
    plan = plan_sweep(load_sweep(write(tmp_path, text)))
    assert all(p.trial is not None and p.error is None for p in plan.trials)
    without = plan_sweep(replace(load_sweep(write(tmp_path, text)), resample=None, trials=30))
    refused = [p for p in without.trials if p.trial is None]
    assert refused and all(p.error for p in refused)  # a row with its error when not resampled


def test_resample_gives_up_after_its_attempts(tmp_path: Path) -> None:
    text = f"""\
base: {PUSH}
trials: 2
resample: {{attempts: 5}}
vary:
  goal: {{relative: {{to: start, distance: [2.0, 3.0], heading: [-3.0, 3.0]}}}}
"""
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as exc:
        plan_sweep(load_sweep(path))
    line = str(exc.value)
    assert line.startswith(f"{path}:3:1: resample: sample 0: none of 5 draws made trials that pass the checks")
    code, out = run_cli("sweep", str(path), "-o", str(tmp_path / "out"))
    assert code == 2 and "resample: sample 0" in out and "Traceback" not in out
    assert not (tmp_path / "out").exists()


def run_cli(*args: str) -> tuple[int, str]:
    result = runner.invoke(app, list(args))
    return result.exit_code, result.output


@pytest.mark.parametrize(
    ("vary", "words"),
    [
        ("  controler.s1: {grid: [1, 2]}", "sweep.yaml:5:3 (vary controler.s1 = 1): controler: unknown key"),
        ("  object: {cycle: []}", "sweep.yaml:5:12: vary.object.cycle: List should have at least 1 item"),
        ("  goal: {relative: {to: nowhere, distance: 0.1}}", "vary.goal.relative.to: nowhere is not varied, and"),
        (
            "  goal: {relative: {to: start, distance: [0.2, 0.1]}}",
            "sweep.yaml:5:32: vary.goal.relative.distance: low 0.2 > high 0.1",
        ),
        (
            "  goal: {relative: {to: start, distance: 0.1}}\n  start: {grid: [[0.5, 0.0, 0.0]]}",
            "vary.goal.relative.to: start is varied after goal: list it first",
        ),
        ("  goal: {relative: {to: start, distnace: 0.1}}", "vary.goal.relative.distnace: unknown key"),
        ("  goal: {relative: {to: start, distance: yes}}", "expected a number (fixed) or [low, high]"),
    ],
)
def test_bad_sweep_keys_exit_2_at_their_line(tmp_path: Path, vary: str, words: str) -> None:
    path = write(tmp_path, f"base: {PUSH}\ntrials: 2\nseed: 0\nvary:\n{vary}\n")
    code, out = run_cli("sweep", str(path), "-o", str(tmp_path / "out"))
    assert code == 2, out
    assert words in out, out
    assert "Traceback" not in out


@pytest.mark.parametrize(
    ("resample", "words"),
    [
        ("resample: yes", "sweep.yaml:3:11: resample: expected true, false or a mapping {attempts, reachable}"),
        ("resample: {reachable: [finish]}", "resample.reachable.0: Input should be 'start' or 'goal'"),
        ("resample: {attempts: 0}", "resample.attempts: Input should be greater than or equal to 1"),
    ],
)
def test_bad_resample_exits_2(tmp_path: Path, resample: str, words: str) -> None:
    path = write(tmp_path, f"base: {PUSH}\ntrials: 2\n{resample}\nvary: {{}}\n")
    code, out = run_cli("validate", str(path))
    assert code == 2 and words in out, out


def test_with_resample_bounds_are_checked_for_keys_and_types_only(tmp_path: Path) -> None:
    # The low bound stands the box on the fingertip's home position: refused without resample, drawn
    # around with it; a wrong type is refused either way.
    vary = "vary:\n  start: {uniform: {low: [0.40, -0.30, -3.0], high: [0.80, 0.30, 3.0]}}\n"
    head = f"base: {PUSH}\ntrials: 2\n"
    with pytest.raises(ConfigError, match="would stand on the fingertip"):
        load_sweep(write(tmp_path, head + vary))
    assert load_sweep(write(tmp_path, head + "resample: true\n" + vary)).resample is not None
    with pytest.raises(ConfigError, match="time_limit = 'x' makes the trial invalid"):
        load_sweep(write(tmp_path, head + "resample: true\nvary:\n  time_limit: {grid: [x]}\n"))


# --- running, failing, resuming -----------------------------------------------------------------


def test_one_and_two_workers_give_the_same_table(tmp_path: Path) -> None:
    path = write(tmp_path, TINY)
    one = sweep(path, folder=tmp_path / "one", workers=1)
    two = sweep(path, folder=tmp_path / "two", workers=2)
    assert one.completed == two.completed == 6 and one.failed == 0
    assert without_times(table(tmp_path / "one")) == without_times(table(tmp_path / "two"))
    rows = table(tmp_path / "one")
    assert [r["id"] for r in rows] == [str(i) for i in range(6)]
    assert rows[0]["start"].startswith("[0.55, ") and rows[0]["status"] == "ok"
    assert rows[0]["log"] == "logs/predict-icetea-0000.mcap" and (tmp_path / "one" / rows[0]["log"]).exists()
    assert float(rows[0]["position_rmse_m"]) > 0


def dies_or_fails(trial: TrialSpec, seed: int, out_dir: Path) -> RunSummary:
    """A test trial: id 1 kills its worker every time, id 3 the first time only, id 4 raises."""
    if trial.name.endswith("-0001"):
        os.kill(os.getpid(), signal.SIGKILL)
    marker = out_dir.parent / "killed-3-once"
    if trial.name.endswith("-0003") and not marker.exists():
        marker.touch()
        os.kill(os.getpid(), signal.SIGKILL)
    if trial.name.endswith("-0004"):
        raise RuntimeError("the trial broke\non two lines")
    return run_trial(trial, seed, out_dir)


def test_a_failing_or_killed_trial_is_a_row_and_the_sweep_goes_on(tmp_path: Path) -> None:
    summary = sweep(write(tmp_path, TINY), folder=tmp_path / "out", workers=2, run=dies_or_fails)
    rows = {r["id"]: r for r in table(tmp_path / "out")}
    assert sorted(rows) == [str(i) for i in range(6)]
    assert rows["1"]["status"] == "failed"
    assert rows["1"]["error"] == "the worker process died running this trial (also when run alone)"
    assert rows["3"]["status"] == "ok"  # killed once beside another trial, then fine alone
    assert rows["4"]["error"] == "RuntimeError: the trial broke on two lines"
    assert [rows[i]["status"] for i in "025"] == ["ok"] * 3, [rows[i]["error"] for i in "025"]
    assert (summary.completed, summary.failed, summary.pending) == (4, 2, 0)


def test_resume_runs_only_what_is_missing_and_refuses_another_sweep(tmp_path: Path) -> None:
    path = write(tmp_path, TINY)
    folder = tmp_path / "out"
    sweep(path, folder=folder, workers=2)
    rows = table(folder)
    # A kill can cut the last line short: it is dropped, its trial runs again.
    lines = (folder / "results.csv").read_text(encoding="utf-8").splitlines(keepends=True)
    (folder / "results.csv").write_text("".join(lines[:-2]) + lines[-2][:25], encoding="utf-8")
    summary = sweep(path, folder=folder, workers=2, resume=True)
    assert summary.completed == 6
    assert without_times(table(folder))[:4] == without_times(rows)[:4]
    assert [r["id"] for r in table(folder)] == [str(i) for i in range(6)]
    code, out = run_cli("sweep", str(path), "-o", str(folder))
    assert code == 2 and "holds a sweep already; --resume continues it" in out
    code, out = run_cli("sweep", str(path), "-o", str(folder), "--resume", "--seed", "7")
    assert code == 2 and "holds a different sweep" in out
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    code, out = run_cli("sweep", str(path), "-o", str(tmp_path / "other"))
    assert code == 2 and "not empty and holds no sweep" in out


def children_of(pid: int) -> list[int]:
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def start_sweep(path: Path, folder: Path) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "pushcli", "sweep", str(path), "-o", str(folder), "--workers", "2"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def wait_for_rows(folder: Path, rows: int, process: subprocess.Popen[str]) -> None:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None:
        _, found = read_rows(folder / "results.csv")
        if len(found) >= rows:
            return
        time.sleep(0.02)
    raise AssertionError(f"the sweep did not record {rows} trials (exit {process.poll()})")


LONGER = TINY.replace("trials: 3", "trials: 12").replace("grid: [2.0]", "grid: [5.0]")


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads processes from /proc (Linux)")
def test_kill_9_mid_sweep_then_resume_records_every_trial_once(tmp_path: Path) -> None:
    path, folder = write(tmp_path, LONGER), tmp_path / "out"
    process = start_sweep(path, folder)
    wait_for_rows(folder, 3, process)
    workers = children_of(process.pid)
    process.kill()
    process.wait()
    _, before = read_rows(folder / "results.csv")
    assert 3 <= len(before) < 24
    deadline = time.monotonic() + 5
    while any(alive(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(alive(pid) for pid in workers), "worker processes outlived the killed sweep"
    code, out = run_cli("sweep", str(path), "-o", str(folder), "--resume", "--workers", "2")
    assert code == 0, out
    assert f"resuming: {len(before)} of 24 trials recorded already" in out
    rows = table(folder)
    assert [r["id"] for r in rows] == [str(i) for i in range(24)]
    assert all(r["status"] == "ok" and (folder / r["log"]).exists() for r in rows)
    assert without_times([r for r in rows if r["id"] in {b["id"] for b in before}]) == without_times(
        sorted(before, key=lambda r: int(r["id"]))
    )


def test_sigint_stops_the_sweep_with_130_and_a_consistent_table(tmp_path: Path) -> None:
    path, folder = write(tmp_path, LONGER), tmp_path / "out"
    process = start_sweep(path, folder)
    wait_for_rows(folder, 3, process)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert err.rstrip().endswith("interrupted")
    _, rows = read_rows(folder / "results.csv")
    assert (folder / "results.csv").read_text(encoding="utf-8").endswith("\n")
    assert len(rows) < 24 and len({r["id"] for r in rows}) == len(rows)
    summary = sweep(path, folder=folder, workers=2, resume=True)
    assert summary.completed == 24 and [r["id"] for r in table(folder)] == [str(i) for i in range(24)]


def test_json_summary_of_a_sweep(tmp_path: Path) -> None:
    result = runner.invoke(app, ["sweep", str(write(tmp_path, TINY)), "-o", str(tmp_path / "out"), "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    for key in ("command", "trial", "seed", "log", "sim_time_s", "wall_time_s", "success"):
        assert key in summary  # docs/summaries.md#keys-of-every-run: always
    assert (summary["command"], summary["trial"], summary["seed"]) == ("sweep", "predict-icetea", 1)
    assert (summary["trials"], summary["completed"], summary["failed"]) == (6, 6, 0)
    assert summary["results"] == str(tmp_path / "out" / "results.csv")
    median = summary["aggregates"]["metrics"]["position_rmse_m"]["median"]
    values = [float(r["position_rmse_m"]) for r in table(tmp_path / "out")]
    assert median == pytest.approx(float(np.median(values)))
    assert summary["sim_time_s"] == pytest.approx(6 * 2.0)


def test_workers_and_scheduler_exclude_each_other(tmp_path: Path) -> None:
    code, out = run_cli("sweep", str(write(tmp_path, TINY)), "--workers", "2", "--scheduler", "tcp://127.0.0.1:1")
    assert code == 2 and "--workers and --scheduler: give one" in out
    code, out = run_cli("sweep", str(write(tmp_path, TINY)), "--workers", "0")
    assert code == 2


def test_the_cluster_extra_missing_is_a_clear_exit_2(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed now raises ImportError
    code, out = run_cli("sweep", str(write(tmp_path, TINY)), "-o", str(tmp_path / "out"), "--scheduler", "tcp://x:1")
    assert code == 2, out
    assert "--scheduler needs Dask's distributed scheduler: pip install 'pushcli[cluster]'" in out
    assert not (tmp_path / "out").exists()


def test_a_dask_cluster_gives_the_process_pools_results(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed", reason="the cluster extra (pip install 'pushcli[cluster]')")
    path = write(tmp_path, TINY)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        on_dask = sweep(path, folder=tmp_path / "dask", scheduler=cluster.scheduler_address)
    local = sweep(path, folder=tmp_path / "local", workers=2)
    assert on_dask.completed == local.completed == 6
    assert without_times(table(tmp_path / "dask")) == without_times(table(tmp_path / "local"))


# --- the table ---------------------------------------------------------------------------------


def test_the_table_appends_rows_and_grows_columns_atomically(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    results = ResultsTable(path, ["id", "x", "seed", "status", "error"])
    results.add({"id": 1, "x": [0.5, 1.0], "seed": 3, "status": "failed", "error": "one\ntwo", "success": None})
    results.add({"id": 0, "x": 2.5, "seed": 4, "status": "ok", "error": "", "m": 0.25, "success": True, "log": "a"})
    results.add({"id": 2, "x": "a,b", "seed": 5, "status": "ok", "error": "", "m": 1e-3, "success": False})
    header, rows = read_rows(path)
    assert header == ["id", "x", "seed", "status", "error", "m", "success", "log"]
    assert [r["id"] for r in rows] == ["0", "1", "2"]  # the rewrite sorted; the last row was appended
    assert rows[1]["x"] == "[0.5, 1.0]" and rows[1]["error"] == "one / two" and rows[1]["success"] == ""
    assert (rows[0]["m"], rows[0]["success"], rows[2]["x"], rows[2]["m"]) == ("0.25", "true", "a,b", "0.001")
    with open(path, "a", encoding="utf-8") as file:
        file.write("3,9.5,6,ok")  # a torn line
    assert [r["id"] for r in read_rows(path)[1]] == ["0", "1", "2"]
    assert sorted(ResultsTable(path, ["id", "x", "seed", "status", "error"]).rows) == [0, 1, 2]
    assert path.read_text(encoding="utf-8").endswith("\n")
    assert not (tmp_path / "results.csv.tmp").exists()


# --- what each trial's log keeps --------------------------------------------------------------


def test_a_sweep_keeps_full_lean_or_summary_logs_of_the_same_runs(tmp_path: Path) -> None:
    from pushcli.log.reader import read_log

    text = f"base: {PUSH}\ntrials: 1\nseed: 0\nvary:\n  time_limit: {{grid: [6.0]}}\n"
    rows, messages = {}, {}
    for keep in ("full", "lean", "summary"):
        folder = tmp_path / keep
        sweep(write(tmp_path, text + f"log: {keep}\n", f"{keep}.yaml"), folder=folder, workers=1)
        rows[keep] = without_times(table(folder))
        data = read_log(folder / rows[keep][0]["log"])
        assert data.metadata["keep"] == keep
        messages[keep] = data.messages
    # The same runs: one table (but for where the logs are) ...
    assert [dict(r, log="") for r in rows["lean"]] == [dict(r, log="") for r in rows["full"]]
    assert [dict(r, log="") for r in rows["summary"]] == [dict(r, log="") for r in rows["full"]]
    # ... a lean log is the full one without the visualisation topics, message for message ...
    assert {"/scene", "/tf"} <= set(messages["full"])
    assert set(messages["lean"]) == set(messages["full"]) - {"/scene", "/tf"}
    for topic, kept in messages["lean"].items():
        full = messages["full"][topic]
        if topic == "/summary":
            kept, full = (
                [{**m, "log": "", "wall_time_s": 0} for m in kept],
                [{**m, "log": "", "wall_time_s": 0} for m in full],
            )
        assert kept == full, topic
    # ... and a summary log holds its summary alone: analyze and plot say there is nothing to use.
    assert set(messages["summary"]) == {"/summary"}
    summary_log = tmp_path / "summary" / rows["summary"][0]["log"]
    for command in ("analyze", "plot"):
        result = runner.invoke(app, [command, str(summary_log)])
        assert result.exit_code == 2 and "keeps only its /summary" in result.output, result.output


def test_a_sweep_refuses_an_unknown_log_choice(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="log"):
        load_sweep(write(tmp_path, f"base: {PREDICT}\nlog: some\n"))
