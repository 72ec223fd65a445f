"""The ``pushcli`` command line: thin wrappers over the package, and the only typer importer.

Exit codes (DESIGN §3): 0 done; 1 runtime failure; 2 bad input (one line per problem, no
traceback); 130 interrupted. Heavy modules (numpy, pydantic, pymunk, mcap, matplotlib) are
imported inside the commands, so ``pushcli --help`` starts fast.
"""

from __future__ import annotations

import inspect
import json
import math
import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, NoReturn

import typer

from pushcli import __version__

if TYPE_CHECKING:
    from pushcli.config.overrides import Override
    from pushcli.config.types import TrialSpec

PANEL_CONFIG = "Configs and the model"
PANEL_RUN = "Run trials in the simulator"
PANEL_LOGS = "Logs"

app = typer.Typer(
    name="pushcli",
    help=(
        "Effect-aware robot pushing after Ruiz-Ugalde, Cheng and Beetz, [i]Fast Adaptation for "
        "Effect-aware Pushing[/i]: the paper's sliding model, in a simulated world of YAML configs."
    ),
    rich_markup_mode="rich",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)

SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="KEY.PATH=VALUE",
        help="Override a config value before validation (value parsed as YAML; list indices allowed). Repeatable.",
    ),
]
JsonOption = Annotated[
    bool, typer.Option("--json", help="Print one JSON object on stdout; human output goes to stderr.")
]
SeedOption = Annotated[
    int | None, typer.Option("--seed", help="Seed of the run's random draws (default: the trial's seed).")
]
OutOption = Annotated[
    Path | None, typer.Option("--out", "-o", help="Log file (default logs/<trial>-<timestamp>.mcap).", metavar="LOG")
]


def _say_prediction(metrics: dict[str, Any]) -> None:
    """The prediction's errors beside the raw camera's (``predict``, ``replay``), "-" where missing."""

    def mm(key: str) -> str:
        value = metrics.get(key)
        return "-" if value is None else f"{1000 * value:.2f} mm"

    def deg(key: str) -> str:
        value = metrics.get(key)
        return "-" if value is None else f"{math.degrees(value):.2f} deg"

    rmse, worst, final = mm("position_rmse_m"), mm("position_max_m"), mm("final_position_error_m")
    _say(f"prediction position RMSE {rmse}, max {worst}, final {final}")
    rmse, worst, final = deg("angle_rmse_rad"), deg("angle_max_rad"), deg("final_angle_error_rad")
    _say(f"           angle RMSE {rmse}, max {worst}, final {final}")
    _say(f"camera     position RMSE {mm('camera_position_rmse_m')}, angle RMSE {deg('camera_angle_rmse_rad')}")


def _say(message: str) -> None:
    print(message, file=sys.stderr)


def _fail(message: str, code: int) -> NoReturn:
    for line in message.splitlines() or [""]:
        _say(f"error: {line}" if code != 2 else line)
    raise typer.Exit(code)


@contextmanager
def _errors() -> Iterator[None]:
    """Turn pushcli's exceptions into one-line messages and DESIGN §3 exit codes."""
    from pushcli.errors import InputError, PushcliError

    try:
        yield
    except typer.Exit:
        raise
    except InputError as exc:
        _fail(str(exc), 2)
    except PushcliError as exc:
        _fail(str(exc), 1)
    except KeyboardInterrupt:
        _say("interrupted")
        raise typer.Exit(130) from None
    except _Terminated:
        _say("terminated")
        raise typer.Exit(143) from None
    except Exception as exc:
        if os.environ.get("PUSHCLI_DEBUG"):
            raise
        _fail(f"internal error: {type(exc).__name__}: {exc} (set PUSHCLI_DEBUG=1 for a traceback)", 1)


class _Terminated(BaseException):
    """SIGTERM, raised where the run is so that its log gets finished on the way out."""


def _on_sigterm(signum: int, frame: object) -> None:
    raise _Terminated


def _overrides(values: list[str] | None) -> list[Override]:
    from pushcli.config import parse_override

    return [parse_override(text) for text in values or []]


def _run_trial(
    trial_file: Path,
    set_: list[str] | None,
    out: Path | None,
    seed: int | None,
    run: Callable[[TrialSpec, Path, int], dict[str, Any]],
) -> tuple[TrialSpec, dict[str, Any]]:
    """Load a trial (with --set), pick its log path (-o or the default) and seed (--seed or the
    trial's), and run it; return the trial and the run's summary."""
    from pushcli.config import load_trial
    from pushcli.runner.simulate import default_log_path

    trial = load_trial(trial_file, _overrides(set_))
    return trial, run(trial, out or default_log_path(trial), trial.seed if seed is None else seed)


def _version(value: bool) -> None:
    if value:
        print(f"pushcli {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """Effect-aware robot pushing (Ruiz-Ugalde, Cheng, Beetz): model, configs and tools."""


# --- validate -------------------------------------------------------------------------------


def _config_files(paths: list[Path]) -> Iterator[tuple[Path, str | None]]:
    """Yield each YAML file to check, or (path, problem) for a path that gives none."""
    for path in paths:
        if path.is_dir():
            found = sorted(p for p in path.rglob("*") if p.suffix.lower() in (".yaml", ".yml") and p.is_file())
            if not found:
                yield path, "no config files (*.yaml, *.yml) in this folder"
            for file in found:
                yield file, None
        elif path.is_file():
            yield path, None
        elif path.exists():
            yield path, "not a regular file"
        else:
            yield path, "no such file or folder"


@app.command(rich_help_panel=PANEL_CONFIG)
def validate(
    paths: Annotated[list[Path], typer.Argument(help="Config files or folders (searched for *.yaml, *.yml).")],
    set_: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Load and check configs; print [b]file:line:col: key.path: message[/b] for each problem."""
    with _errors():
        from pushcli.config import load
        from pushcli.config.document import display_path
        from pushcli.errors import ConfigError

        overrides = _overrides(set_)
        results: list[dict[str, Any]] = []
        for path, problem in _config_files(paths):
            shown = display_path(path)
            if problem is not None:
                results.append({"path": shown, "kind": None, "ok": False, "errors": [f"{shown}: {problem}"]})
                continue
            try:
                spec = load(path, overrides)
            except ConfigError as exc:
                # An override's problem names the --set; say which file it was applied to.
                errors = [f"{i} (in {shown})" if i.where.startswith("--set") else str(i) for i in exc.issues]
                results.append({"path": shown, "kind": None, "ok": False, "errors": errors})
                continue
            kind = type(spec).__name__.removesuffix("Spec").lower()
            name = getattr(spec, "name", None) or ""
            results.append({"path": shown, "kind": kind, "name": name, "ok": True, "errors": []})
        bad = [r for r in results if not r["ok"]]
        for r in results:
            if r["ok"]:
                _say(f"ok    {r['path']}  ({r['kind']}{' ' + r['name'] if r['name'] else ''})")
            for line in r["errors"]:
                _say(line)
        _say(f"{len(results) - len(bad)} of {len(results)} config files valid")
        if json_out:
            print(json.dumps({"command": "validate", "ok": not bad, "files": results}, indent=2))
        if bad:
            raise typer.Exit(2)


# --- model ----------------------------------------------------------------------------------


def _fmt(values: tuple[float, ...] | list[float], digits: int = 5) -> str:
    return "(" + ", ".join(f"{v + 0.0:.{digits}g}" for v in values) + ")"


@app.command(rich_help_panel=PANEL_CONFIG)
def model(
    object_file: Annotated[Path, typer.Argument(metavar="OBJECT.yaml", help="Object config.")],
    contact: Annotated[
        tuple[float, float],
        typer.Option(
            metavar="CX CY", help="Where the finger touches, object frame (m); projected onto the closest face."
        ),
    ],
    push: Annotated[tuple[float, float], typer.Option(metavar="VX VY", help="Finger velocity, object frame (m/s).")],
    force: Annotated[
        tuple[float, float] | None,
        typer.Option(metavar="FX FY", help="Finger force on the object, object frame (N): does it start motion?"),
    ] = None,
    pose: Annotated[
        tuple[float, float, float],
        typer.Option(
            metavar="X Y THETA", help="Object pose in the table frame (m, m, rad), for the table-frame twist."
        ),
    ] = (0.0, 0.0, 0.0),
    set_: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Ask the model what a push does: f_max, m_max, the object twist, stick or slip, and start/stop.

    Example: [b]pushcli model configs/objects/icetea.yaml --contact -0.045 0.01 --push 0.02 0 --force 1.3 0[/b]
    """
    with _errors():
        import numpy as np

        from pushcli.config import load_object
        from pushcli.errors import InputError
        from pushcli.model.query import query_push

        given = {"--contact": contact, "--push": push, "--pose": pose, "--force": force or ()}
        for option, values in given.items():
            if not all(math.isfinite(v) for v in values):
                raise InputError(f"{option}: expected finite numbers, got {' '.join(str(v) for v in values)}")
        spec = load_object(object_file, _overrides(set_))
        obj = spec.nominal_model()
        try:
            with np.errstate(over="raise", invalid="raise", divide="raise"):
                answer = query_push(obj, contact, push, pose, force)
        except FloatingPointError:
            raise InputError("the numbers overflow in the model; give physical magnitudes (m, m/s, N)") from None
        limits = {
            "f_max_n": {"static": obj.f_max(), "kinetic": obj.f_max(kinetic=True)},
            "m_max_nm": {"static": obj.m_max(), "kinetic": obj.m_max(kinetic=True)},
            "m_max_over_f_max_m": obj.rho,
        }
        summary = {"command": "model", "object": spec.name, **limits, **answer.to_dict()}
        _print_model(spec.name, limits, answer, to_stderr=json_out)
        if json_out:
            print(json.dumps(summary, indent=2))


def _print_model(name: str, limits: dict[str, Any], answer: Any, to_stderr: bool) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console(stderr=to_stderr, highlight=False)
    table = Table(title=f"what the model says for {name}", title_justify="left", box=None, pad_edge=False)
    for header, style in (("", "bold"), ("", None), ("eq.", "dim")):
        table.add_column(header, style=style)
    f, m = limits["f_max_n"], limits["m_max_nm"]
    table.add_row("f_max (N)", f"static {f['static']:.5g}, kinetic {f['kinetic']:.5g}", "2b")
    table.add_row("m_max (N m)", f"static {m['static']:.5g}, kinetic {m['kinetic']:.5g}", "2a*")
    table.add_row("m_max / f_max (m)", f"{limits['m_max_over_f_max_m']:.6g}", "")
    table.add_row("contact (m)", f"{_fmt(answer.contact)}, face {answer.face}, normal {_fmt(answer.normal, 3)}", "")
    if abs(answer.distance) > 1e-9:
        side = "outside" if answer.distance > 0 else "inside"
        where = f"projected from {_fmt(answer.given_contact)}, {abs(answer.distance) * 1000:.3g} mm {side}"
        table.add_row("", where, "")
    state = answer.state.name.lower().replace("_", "-")
    if state == "separate":
        state = "no push: the finger does not move into the face"
    table.add_row("finger (m/s)", f"{_fmt(answer.v_finger)} -> [b]{state}[/b]", "19")
    table.add_row("contact point (m/s)", _fmt(answer.v_contact), "")
    table.add_row("slip (m/s)", _fmt(answer.v_slide), "20")
    table.add_row("twist, object frame", f"{_fmt(answer.twist)} m/s, m/s, rad/s", "16")
    table.add_row("twist, table frame", f"{_fmt(answer.twist_table)} at pose {_fmt(answer.pose, 4)}", "17")
    if answer.force is not None:
        fa = answer.force
        cone = "inside" if fa.inside_friction_cone else "outside"
        table.add_row("force (N)", f"{_fmt(fa.F_C)}, {cone} the finger friction cone", "18")
        if fa.inside_friction_cone:
            start = "starts to slide" if fa.starts_motion else "stays put"
            keep = "keeps sliding" if fa.sustains_motion else "stops"
            table.add_row("at rest", f"ratio {fa.ratio_static:.4g} (static): {start}", "8")
            table.add_row("sliding", f"ratio {fa.ratio_kinetic:.4g} (kinetic): {keep}", "8")
        else:
            table.add_row("", "a point finger cannot apply this force here (it would pull or slip)", "")
    console.print(table)
    console.print("[dim]* eq. 2a with the corrected denominator 12 l1 l2 (paper/NOTES.md §1)[/dim]")


# --- simulate, info -------------------------------------------------------------------------


@app.command(rich_help_panel=PANEL_RUN)
def simulate(
    trial_file: Annotated[Path, typer.Argument(metavar="TRIAL.yaml", help="Trial config with a finger_path.")],
    seed: SeedOption = None,
    set_: SetOption = None,
    out: OutOption = None,
    json_out: JsonOption = False,
) -> None:
    """Run a trial's scripted [b]finger_path[/b] in the simulator (no robot-side stack) and record it."""
    import signal

    signal.signal(signal.SIGTERM, _on_sigterm)
    with _errors():
        from pushcli.config import load_trial
        from pushcli.runner.simulate import default_log_path
        from pushcli.runner.simulate import simulate as run_simulate

        trial = load_trial(trial_file, _overrides(set_))
        path = out or default_log_path(trial)
        summary = run_simulate(trial, path, trial.seed if seed is None else seed)
        metrics = summary["metrics"]
        factor = summary["sim_time_s"] / max(summary["wall_time_s"], 1e-9)
        travel, turn = metrics["object_travel_m"] * 1000, math.degrees(metrics["object_rotation_rad"])
        _say(f"log      {summary['log']}")
        sim, wall, force = summary["sim_time_s"], summary["wall_time_s"], metrics["max_finger_force_n"]
        _say(f"ran      {sim:.2f} s simulated in {wall:.2f} s ({factor:.0f}x real time)")
        _say(f"stopped  {summary['stop_reason']}")
        _say(f"object   moved {travel:.1f} mm, turned {turn:.1f} deg; largest finger force {force:.3f} N")
        if json_out:
            print(json.dumps(summary, indent=2))


@app.command(rich_help_panel=PANEL_RUN)
def predict(
    trial_file: Annotated[Path, typer.Argument(metavar="TRIAL.yaml", help="Trial config with a finger_path.")],
    seed: SeedOption = None,
    set_: SetOption = None,
    out: OutOption = None,
    json_out: JsonOption = False,
) -> None:
    """Run a trial's scripted [b]finger_path[/b] with the predictor online; score it against the truth.

    The predictor (the trial's [b]predictor.type[/b]; [b]paper[/b]: Sec. VI, believe each camera pose
    on arrival and integrate the fingertip's motion through the model in between) writes
    /predict/object; its errors are printed beside the raw camera's.
    """
    import signal

    signal.signal(signal.SIGTERM, _on_sigterm)
    with _errors():
        from pushcli.runner.predict import predict as run_predict

        _, summary = _run_trial(trial_file, set_, out, seed, run_predict)
        m = summary["metrics"]
        sim, wall = summary["sim_time_s"], summary["wall_time_s"]
        _say(f"log        {summary['log']}")
        _say(f"ran        {sim:.2f} s simulated in {wall:.2f} s; predictor {summary['predictor']}")

        _say_prediction(m)
        if json_out:
            print(json.dumps(summary, indent=2))


@app.command(rich_help_panel=PANEL_RUN)
def push(
    trial_file: Annotated[Path, typer.Argument(metavar="TRIAL.yaml", help="Trial config with a goal (task: push).")],
    seed: SeedOption = None,
    set_: SetOption = None,
    out: OutOption = None,
    json_out: JsonOption = False,
) -> None:
    """Push the object to the trial's [b]goal[/b] with one fingertip (Sec. VII); score where it ends.

    The robot chooses a pushing point (Fig. 7), goes around the object, touches it, checks with eq. 8
    that it pushes the object it believes, and pushes with the feedback law of eq. 23 on the fused
    predictor's state; when a push ends off the goal (contact lost, a poke, the goal behind the
    pushing face) it backs off and approaches again. [b]success[/b]: the object ends within 1 cm and
    5 deg of the goal. Exit 0 also for a miss; exit 2 for a goal off the table or out of reach.
    """
    import signal

    signal.signal(signal.SIGTERM, _on_sigterm)
    with _errors():
        from pushcli.runner.push import push as run_push

        _, summary = _run_trial(trial_file, set_, out, seed, run_push)
        m = summary["metrics"]
        sim, wall = summary["sim_time_s"], summary["wall_time_s"]
        _say(f"log        {summary['log']}")
        _say(f"ran        {sim:.2f} s simulated in {wall:.2f} s ({sim / max(wall, 1e-9):.0f}x real time)")
        _say(
            f"program    {summary['stop_reason']}; {summary['approaches']} approach(es): "
            + "; ".join(summary["pushes"])
        )
        if m["final_position_error_m"] is not None:
            verdict = "success" if summary["success"] else "missed (1 cm, 5 deg)"
            _say(
                f"final      {1000 * m['final_position_error_m']:.1f} mm, "
                f"{math.degrees(m['final_angle_error_rad']):.2f} deg from the goal (truth): {verdict}"
            )
        to_goal = m["time_to_goal_s"]
        _say(
            f"push       path {1000 * (m['path_length_m'] or 0.0):.0f} mm, time to goal "
            + ("-" if to_goal is None else f"{to_goal:.1f} s")
            + f", slip at most {1000 * (m['max_slip_m'] or 0.0):.1f} mm, {m['contact_losses']} contact loss(es)"
        )
        if json_out:
            print(json.dumps(summary, indent=2))


def _mm_or_deg(name: str, value: float | None) -> str:
    """A metric value in the unit people read it in (mm for m, deg for rad)."""
    if value is None or not math.isfinite(value):
        return "-"
    if name.endswith("_m"):
        return f"{1000 * value:.2f} mm"
    if name.endswith("_rad"):
        return f"{math.degrees(value):.2f} deg"
    return f"{value:.4g}"


@app.command(rich_help_panel=PANEL_RUN)
def sweep(
    sweep_file: Annotated[Path, typer.Argument(metavar="SWEEP.yaml", help="Sweep config (base, trials, seed, vary).")],
    workers: Annotated[
        int | None, typer.Option("--workers", min=1, help="Trials at once in local processes (default: one per core).")
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            metavar="tcp://HOST:PORT",
            help="Run the trials on a Dask cluster instead (the extra pushcli\\[cluster]).",
        ),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", metavar="DIR", help="The sweep's folder (default logs/<sweep>-<timestamp>/)."),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue the sweep in DIR: run only the trials it has not recorded.")
    ] = False,
    seed: Annotated[
        int | None,
        typer.Option("--seed", min=0, help="Seed of the draws and the trials' seeds (default: the sweep's)."),
    ] = None,
    set_: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Run a sweep's trials in parallel: one row per trial in [b]DIR/results.csv[/b], each trial's log in DIR/logs/.

    Grid keys combine as a product; [b]trials[/b] samples run at every grid point, their choice,
    uniform and relative values drawn from the sweep's seed (the same sweep always gives the same
    trials). A failed trial is a row with its error; Ctrl-C or a kill leaves the table consistent,
    and [b]--resume[/b] runs the rest. [b]--set[/b] applies to the sweep file (--set trials=12).
    """
    import signal

    signal.signal(signal.SIGTERM, _on_sigterm)
    with _errors():
        from pushcli.errors import InputError
        from pushcli.runner.progress import ProgressBar
        from pushcli.runner.sweep import sweep as run_sweep

        if workers is not None and scheduler is not None:
            raise InputError("--workers and --scheduler: give one (the cluster decides how many trials run at once)")
        progress = ProgressBar()
        try:
            summary = run_sweep(sweep_file, _overrides(set_), out, seed, workers, scheduler, resume, progress)
        finally:
            progress.stop()
        agg = summary["aggregates"]
        _say(
            f"sweep      {summary['folder']}: {summary['trials']} trials, {summary['completed']} done, "
            f"{summary['failed']} failed" + (f", {summary['pending']} not run" if summary["pending"] else "")
        )
        _say(f"results    {summary['results']}")
        if agg["rated"]:
            lo, hi = agg["success_interval"]
            _say(
                f"success    {agg['successes']} of {agg['rated']} ({100 * agg['success_rate']:.1f} %; "
                f"95 % interval {100 * lo:.1f}-{100 * hi:.1f} %)"
            )
        for name, q in agg["metrics"].items():
            lo, hi = q["median_interval"]
            _say(
                f"{name}  median {_mm_or_deg(name, q['median'])} ({_mm_or_deg(name, lo)} to "
                f"{_mm_or_deg(name, hi)}), 90th percentile {_mm_or_deg(name, q['p90'])}"
            )
        _say(f"ran        {summary['wall_time_s']:.1f} s, {summary['sim_time_s']:.0f} s simulated in all")
        if json_out:
            print(json.dumps(summary, indent=2))


@app.command(rich_help_panel=PANEL_LOGS)
def replay(
    log: Annotated[Path, typer.Argument(metavar="LOG", help="A pushcli log with fingertip and camera streams.")],
    predictor: Annotated[
        str | None, typer.Option("--predictor", metavar="NAME", help="paper | fused (default: the log's).")
    ] = None,
    belief: Annotated[
        Path | None, typer.Option("--belief", metavar="FILE", help="An estimates YAML to believe instead.")
    ] = None,
    camera_rate: Annotated[
        float | None, typer.Option("--camera-rate", metavar="HZ", help="Thin the camera to this rate first.")
    ] = None,
    open_loop: Annotated[
        bool, typer.Option("--open-loop", help="Give the predictor only the first camera pose.")
    ] = False,
    contact: Annotated[
        str | None,
        typer.Option("--contact", metavar="HOW", help="force | geometry: what tells that the finger pushes."),
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", metavar="OUT", help="New log (default LOG.replay.mcap).")
    ] = None,
    json_out: JsonOption = False,
) -> None:
    """Run a predictor again on a log's recorded sensor streams; write a new log; print its metrics.

    With the predictor and beliefs the log was recorded with, the prediction is reproduced exactly.
    [b]--camera-rate[/b] keeps fewer camera poses (the paper's slowed-camera experiment, Fig. 6);
    [b]--open-loop[/b] only the first, so the whole motion is predicted from the fingertip stream.
    """
    with _errors():
        from pushcli.runner.replay import replay as run_replay

        name = log.name[: -len(".mcap")] if log.name.endswith(".mcap") else log.name
        target = out or log.with_name(f"{name}.replay.mcap")
        summary = run_replay(log, target, predictor, belief, camera_rate, open_loop, contact)
        m = summary["metrics"]

        _say(f"log        {summary['log']} (from {summary['source']}; {summary['camera_poses']} camera poses)")
        loop = ", open loop (the first camera pose only)" if summary["open_loop"] else ""
        _say(f"predictor  {summary['predictor']}, contact from {summary['contact']}{loop}")
        _say_prediction(m)
        if json_out:
            print(json.dumps(summary, indent=2))


import_app = typer.Typer(help="Convert recorded pushes from other formats to pushcli logs.", no_args_is_help=True)
app.add_typer(import_app, name="import", rich_help_panel=PANEL_LOGS)


def _say_import(summary: dict[str, Any]) -> None:
    """One line per imported push: its name, force convention, repairs, outline fit and log."""
    name = Path(summary["source"]).name
    if "error" in summary:
        _say(f"refused  {summary['error']}")
        return
    dropped = sum(summary["repairs"].values())
    outline = summary["outline"]
    median = outline["median_distance_m"]
    distance = "-" if median is None else f"{1000 * median:.1f} mm"
    _say(
        f"ok       {name}: force {summary['force']}, {dropped} samples dropped (out of order or repeated), "
        f"probe {distance} from the outline (deepest {1000 * outline['deepest_depth_m']:+.1f} mm) -> {summary['log']}"
    )
    for note in summary["notes"]:
        _say(f"         note: {note}")


@import_app.command("mcube")
def import_mcube(
    paths: Annotated[
        list[Path],
        typer.Argument(
            metavar="PATH...", help="Push files (JSON or HDF5), folders of them (searched recursively) or zip archives."
        ),
    ],
    object_file: Annotated[
        Path,
        typer.Option(
            "--object", metavar="OBJECT.yaml", help="The pushed object's config, in the dataset's object frame."
        ),
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            metavar="OUT",
            help="One file: the log (default FILE.mcap beside it). Several, a folder or a zip: the folder, one "
            "<name>.mcap per push (default logs/mcube-<timestamp>/).",
        ),
    ] = None,
    probe_radius: Annotated[float, typer.Option("--probe-radius", metavar="M", help="Probe radius (m).")] = 0.00475,
    camera_rate: Annotated[
        float, typer.Option("--camera-rate", metavar="HZ", help="Object poses kept as camera poses (Hz).")
    ] = 15.0,
    json_out: JsonOption = False,
) -> None:
    """Convert pushes of the MIT push dataset (tip_pose, ft_wrench, object_pose) to pushcli logs.

    Each file is checked first: samples out of time order or repeated are dropped (counted), the
    force's sign is told from the data (the force on the object points along the probe's motion;
    a reaction is negated; a force that follows neither is flagged "contradicts"), and the probe
    centre must stay outside the object's outline grown by [b]--probe-radius[/b] (3 mm allowed).
    The object poses become /truth/object and, thinned to [b]--camera-rate[/b], /sensors/camera; the
    probe and the force /sensors/fingertip; times start at 0. [b]pushcli replay[/b] then runs a
    predictor on it.

    A file refused among several (malformed, foreign, or an outline the probe enters) is reported
    and skipped; the others are converted, and the command then exits 2.
    """
    with _errors():
        from pushcli.runner.importer import default_folder, single_file
        from pushcli.runner.importer import import_mcube as run_import

        single = single_file(paths)
        folder = None if single else (out or default_folder())
        results = run_import(paths, object_file, out if single else folder, probe_radius, camera_rate)
        for summary in results:
            _say_import(summary)
        refused = [r for r in results if "error" in r]
        if single:
            s = results[0]
            _say(
                f"streams  {s['fingertip_samples']} fingertip samples, {s['object_poses']} object poses, "
                f"{s['camera_poses']} camera poses over {s['sim_time_s']:.2f} s"
            )
        else:
            done = len(results) - len(refused)
            _say(f"imported {done} of {len(results)} pushes into {folder}/, {len(refused)} refused")
        if json_out:
            total = {
                "command": "import",
                "log": str(folder),
                "pushes": len(results),
                "imported": len(results) - len(refused),
                "refused": len(refused),
                "results": results,
            }
            print(json.dumps(results[0] if single else total, indent=2))
        if refused:
            raise typer.Exit(2)


PARAMETER_LABELS = {
    "mass": ("mass", "kg"),
    "table_static": ("table mu static", ""),
    "table_kinetic": ("table mu kinetic", ""),
    "finger_static": ("finger mu static", ""),
    "finger_kinetic": ("finger mu kinetic", ""),
}


@app.command(rich_help_panel=PANEL_RUN)
def explore(
    trial_file: Annotated[Path, typer.Argument(metavar="TRIAL.yaml", help="Trial config (task: explore).")],
    estimates_out: Annotated[
        Path | None,
        typer.Option(
            "--estimates-out",
            metavar="FILE",
            help="Estimates YAML for a trial's belief: (default: next to the log, <log>.estimates.yaml).",
        ),
    ] = None,
    seed: SeedOption = None,
    set_: SetOption = None,
    out: OutOption = None,
    json_out: JsonOption = False,
) -> None:
    """Let the robot measure the object's weight, table and finger friction by acting on it (Sec. V).

    Each repetition touches a face, pushes through the centre (break-away and sliding force),
    speeds the push up and down (mass), and slides the finger along the pressed face (finger
    friction). Exit 1, with the action and the reason, when an action cannot give its value.
    """
    import signal

    signal.signal(signal.SIGTERM, _on_sigterm)
    with _errors():
        from rich.console import Console
        from rich.table import Table

        from pushcli.config import load_trial
        from pushcli.errors import InputError
        from pushcli.runner.explore import explore as run_explore
        from pushcli.runner.simulate import default_log_path

        trial = load_trial(trial_file, _overrides(set_))
        if estimates_out is not None and estimates_out.is_dir():
            raise InputError(f"--estimates-out {estimates_out}: is a folder; give a file name")
        path = out or default_log_path(trial)
        summary = run_explore(trial, path, trial.seed if seed is None else seed, estimates_out)
        sim, wall = summary["sim_time_s"], summary["wall_time_s"]
        _say(f"log      {summary['log']}")
        _say(f"ran      {sim:.2f} s simulated in {wall:.2f} s; {summary['repetitions']} repetitions")
        table = Table(title=f"{trial.object.name}: estimates (mean +- std over repetitions) and the simulator's truth")
        for column in ("parameter", "estimate", "n", "truth", "error"):
            table.add_column(column, justify="left" if column == "parameter" else "right")
        for name, (label, unit) in PARAMETER_LABELS.items():
            truth = summary["truth"][name]
            found = summary["estimates"].get(name)
            if found is None:
                table.add_row(label, "[red]not measured[/red]", "0", f"{truth:.4g} {unit}".strip(), "")
                continue
            error = 100.0 * (found["value"] / truth - 1.0) if truth else math.nan
            table.add_row(
                label,
                f"{found['value']:.4g} +- {found['std']:.2g} {unit}".strip(),
                str(found["n"]),
                f"{truth:.4g} {unit}".strip(),
                f"{error:+.1f} %",
            )
        Console(stderr=True).print(table)
        moved = summary.get("object_moved_max_m")
        if moved is not None:
            _say(f"object   moved at most {1000 * moved:.1f} mm during the finger slides (camera; its noise included)")
        if "estimates_file" in summary:
            _say(f"wrote    {summary['estimates_file']} (a trial's belief: may point here)")
        if json_out:
            print(json.dumps(summary, indent=2))
        failure = summary.get("failure")
        if failure is not None:
            where = f" (repetition {failure['repetition']})" if failure["repetition"] else ""
            _fail(f"exploration failed: {failure['action']}{where}: {failure['reason']}; no estimates file written", 1)


FIT_LABELS = {
    "m_max_scale": ("m_max / f_max factor", ""),
    "finger_static": ("finger mu", ""),
    "cof_x": ("centre of friction x", "m"),
    "cof_y": ("centre of friction y", "m"),
    "finger_radius": ("probe radius", "m"),
}
FIT_NAMES = {"scale": ("m_max_scale",), "mu": ("finger_mu",), "cof": ("cof_x", "cof_y")}


@app.command(rich_help_panel=PANEL_LOGS)
def fit(
    paths: Annotated[
        list[Path],
        typer.Argument(metavar="PATH...", help="pushcli logs, or MIT push dataset files, folders or zip archives."),
    ],
    object_file: Annotated[Path, typer.Option("--object", metavar="OBJECT.yaml", help="The pushed object's config.")],
    out: Annotated[
        Path | None, typer.Option("--out", "-o", metavar="BELIEF.yaml", help="Belief YAML (default: no file).")
    ] = None,
    what: Annotated[
        str, typer.Option("--fit", metavar="LIST", help="What to fit, of scale, mu, cof (comma-separated).")
    ] = "scale,mu",
    probe_radius: Annotated[
        float | None,
        typer.Option("--probe-radius", metavar="M", help="Probe radius (m); default: measured from the data."),
    ] = None,
    contact: Annotated[
        str, typer.Option("--contact", metavar="HOW", help="geometry (default) | force: the predictor's contact test.")
    ] = "geometry",
    json_out: JsonOption = False,
) -> None:
    """Fit the model to recorded pushes (the paper's fast adaptation, from pushes instead of probing).

    Each push is predicted open loop from its first object pose through the fingertip stream; least
    squares finds the [b]m_max / f_max[/b] factor (the pressure distribution), the finger friction
    and, with [b]--fit scale,mu,cof[/b], the centre of friction; the probe radius is measured from the
    data unless given. Each value comes with a standard deviation from the data (clustered by
    push). [b]-o[/b] writes a belief YAML that a trial's belief: and [b]replay --belief[/b] accept.
    """
    with _errors():
        from rich.console import Console
        from rich.table import Table

        from pushcli.errors import InputError
        from pushcli.runner.fit import belief_text, run_fit

        words = [w.strip() for w in what.split(",") if w.strip()]
        unknown = [w for w in words if w not in FIT_NAMES]
        if unknown or not words:
            raise InputError(f"--fit {what}: choose from {', '.join(FIT_NAMES)}")
        if contact not in ("geometry", "force"):
            raise InputError(f"--contact {contact}: choose geometry or force")
        names = tuple(n for w in words for n in FIT_NAMES[w])

        def progress(calls: int, cost: float) -> None:
            print(f"\rfit        evaluation {calls}, cost {cost:.3g}", end="", file=sys.stderr, flush=True)

        live = sys.stderr.isatty()
        how: Literal["force", "geometry"] = "force" if contact == "force" else "geometry"
        summary, _, obj, _ = run_fit(paths, object_file, names, probe_radius, how, progress if live else None)
        if live:
            print(file=sys.stderr)
        recorded, took = summary["sim_time_s"], summary["wall_time_s"]
        _say(f"pushes     {summary['pushes']} ({recorded:.1f} s recorded), fit in {took:.1f} s")
        table = Table(title=f"{obj.name}: fitted to {summary['pushes']} pushes (value +- std)")
        for column in ("parameter", "value", "n", "object config"):
            table.add_column(column, justify="left" if column == "parameter" else "right")
        nominal = {"m_max_scale": "1", "finger_static": f"{obj.finger.static:.4g}", "cof_x": "0", "cof_y": "0"}
        for name, (label, unit) in FIT_LABELS.items():
            found = summary["estimates"].get(name)
            if found is not None:
                value = f"{found['value']:.4g} +- {found['std']:.2g} {unit}".strip()
                table.add_row(label, value, str(found["n"]), nominal.get(name, "-"))
        Console(stderr=True).print(table)
        for label, key in (("nominal", "nominal"), ("fitted", "fit")):
            q = summary["final_error"][key]
            _say(
                f"{label:<10} open-loop final error median {1000 * q['position_median_m']:.2f} mm, "
                f"{math.degrees(q['angle_median_rad']):.2f} deg; 90th percentile {1000 * q['position_p90_m']:.2f} mm, "
                f"{math.degrees(q['angle_p90_rad']):.2f} deg (on the fitted pushes)"
            )
        if out is not None:
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(belief_text(summary, obj, paths))
            summary["belief"] = str(out)
            _say(f"wrote      {out} (belief: for a trial, or replay --belief)")
        if json_out:
            print(json.dumps(summary, indent=2))


@app.command(rich_help_panel=PANEL_LOGS)
def info(
    log: Annotated[Path, typer.Argument(metavar="LOG", help="A pushcli log (.mcap, or an unfinished .mcap.part).")],
    json_out: JsonOption = False,
) -> None:
    """Show a log's topics, message counts, rates, duration and the config it ran."""
    with _errors():
        from pushcli.log.reader import read_info

        found = read_info(log)
        meta = found.metadata
        if found.finished:
            _say(f"log       {log}")
        else:
            _say(f"log       {log}  (not finished: salvaged {sum(found.counts.values())} messages; {found.problem})")
        _say(
            f"written   by pushcli {meta.get('version', '?')}: {meta.get('command', '?')}, seed {meta.get('seed', '?')}"
        )
        _say(f"duration  {found.duration:.3f} s")
        for topic, count in sorted(found.counts.items()):
            rate = f"{(count - 1) / found.duration:8.1f} Hz" if found.duration > 0 and count > 1 else ""
            _say(f"  {topic:22s} {count:8d}  {rate}")
        _say("config:")
        for line in meta.get("config", "").splitlines():
            _say(f"  {line}")
        if json_out:
            seed = meta.get("seed", "")
            payload = {
                "command": "info",
                "log": str(log),
                "finished": found.finished,
                "version": meta.get("version"),
                "run_command": meta.get("command"),
                "seed": int(seed) if seed.isdigit() else None,
                "duration_s": found.duration,
                "topics": found.counts,
                "config": meta.get("config"),
            }
            print(json.dumps(payload, indent=2))


@app.command(rich_help_panel=PANEL_LOGS)
def analyze(
    log: Annotated[Path, typer.Argument(metavar="LOG", help="A pushcli log (.mcap, or an unfinished .mcap.part).")],
    json_out: JsonOption = False,
) -> None:
    """Recompute a run's metrics from its log alone (the same code that made its summary); for an
    exploration, its estimates, by feeding the recorded streams to the exploration program again."""
    with _errors():
        from pushcli.runner.offline import analyze_log

        found = analyze_log(log)
        if not found.data.complete:
            _say(f"warning: {log}: {found.data.problem}; analysed what could be read")
        _say(f"log      {log} ({found.command}, seed {found.data.metadata.get('seed', '?')})")
        for name, value in found.metrics.items():
            if isinstance(value, dict):  # an exploration's estimate
                text = f"{value['value']:.6g} +- {value['std']:.2g} (n = {value['n']})"
            else:
                text = "none" if value is None else f"{value:.6g}"
            _say(f"  {name:22s} {text}")
        if json_out:
            payload = {"command": "analyze", "log": str(log), "run_command": found.command}
            print(json.dumps({**payload, "complete": found.data.complete, "metrics": found.metrics}, indent=2))


@app.command(rich_help_panel=PANEL_LOGS)
def recover(
    log: Annotated[
        Path, typer.Argument(metavar="LOG", help="A log cut short by a crash (.mcap.part or damaged .mcap).")
    ],
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Finished file (default: LOG without .part).")] = None,
    json_out: JsonOption = False,
) -> None:
    """Write a finished, indexed log from one cut short; say how much was kept."""
    with _errors():
        from pushcli.log.reader import read_info
        from pushcli.log.recover import recover as run_recover

        read_info(log)  # refuses what is not a pushcli log
        kept = run_recover(log, out)
        _say(f"wrote    {kept.path}: {kept.messages} messages, {kept.span:.3f} s of log time")
        if kept.problem:
            _say(f"stopped  at the damage: {kept.problem}")
        if json_out:
            payload = {"command": "recover", "log": str(log), "out": str(kept.path), "messages": kept.messages}
            print(json.dumps({**payload, "span_s": kept.span, "problem": kept.problem}, indent=2))


@app.command(rich_help_panel=PANEL_LOGS)
def plot(
    log: Annotated[Path, typer.Argument(metavar="LOG", help="A pushcli log (.mcap, or an unfinished .mcap.part).")],
    out: Annotated[Path | None, typer.Option("--out", "-o", help="PNG to write (default: LOG with .png).")] = None,
    json_out: JsonOption = False,
) -> None:
    """Draw a run: object outlines, camera poses, prediction, goal and finger path; force and pose over time."""
    with _errors():
        from pushcli.runner.offline import plot_log

        target, data = plot_log(log, out)
        if not data.complete:
            _say(f"warning: {log}: {data.problem}; plotted what could be read")
        _say(f"wrote    {target}")
        if json_out:
            print(json.dumps({"command": "plot", "log": str(log), "png": str(target)}, indent=2))


@app.command(rich_help_panel=PANEL_LOGS)
def report(
    folder: Annotated[Path, typer.Argument(metavar="DIR", help="A sweep's folder (pushcli sweep -o DIR).")],
    out: Annotated[Path | None, typer.Option("--out", "-o", help="PNG to write (default DIR/report.png).")] = None,
    metric: Annotated[
        list[str] | None,
        typer.Option(
            "--metric", metavar="NAME", help="A results column to report (repeatable; default: the task's errors)."
        ),
    ] = None,
    by: Annotated[
        str | None, typer.Option("--by", metavar="KEY", help="Split every other key's groups by this grid/choice key.")
    ] = None,
    bins: Annotated[int, typer.Option("--bins", min=1, help="Bins of a value drawn from a range.")] = 5,
    json_out: JsonOption = False,
) -> None:
    """A sweep's success rate and error quantiles per varied value: a table here, a figure in a PNG.

    Grid, choice and cycle values are groups; values drawn from a range are binned. Success rates
    come with Wilson 95 % intervals, medians with distribution-free (order-statistic) 95 % intervals.
    """
    with _errors():
        from rich.console import Console

        from pushcli.runner.report import make_report, plot_report_file, report_json, report_table

        found = make_report(folder, metric or (), by, bins)
        table = report_table(found)
        console = Console(stderr=True)
        if not console.is_terminal:
            console.width = max(console.width, 200)  # a log file keeps the whole table
        console.print(table)
        png = plot_report_file(found, out)
        _say(f"wrote    {png}")
        if json_out:
            print(json.dumps(report_json(found, png), indent=2))


def _unwrap(doc: str | None) -> str | None:
    """A docstring's paragraphs as single lines: the help wraps them to the terminal (in rich markup
    mode a newline in the text would otherwise stay a line break)."""
    if doc is None:
        return None
    paragraphs = inspect.cleandoc(doc).split("\n\n")
    return "\n\n".join(" ".join(line.strip() for line in p.splitlines()) for p in paragraphs)


for _typer in (app, import_app):
    for _command in _typer.registered_commands:
        if _command.callback is not None:
            _command.callback.__doc__ = _unwrap(_command.callback.__doc__)


def main() -> None:
    """Entry point of the ``pushcli`` console script."""
    app()
